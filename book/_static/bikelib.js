// bikelib in the reader's browser: eigenvalues, the exact self-stable speed range, the modes.
//
// Hand-written; the model's formulas are NOT here. They are printed at build time from the
// SymPy expressions of bikelib.symbolic (bikelib/javascript.py, book/_ext/bikelib_js.py) into
// _static/bikelib_model.js, which defines window.bikelibModel and must be loaded first.
//
// The contract (tests/browser/test_explorer.py holds it to the Python library):
//   bikelib.eigenvalues(p, speeds)  -> per speed, the four eigenvalues [re, im] [1/s], sorted by
//                                      real part, then imaginary part (as bikelib.eigenvalues)
//   bikelib.stableSpeedRange(p)     -> [v_weave, v_capsize] [m/s] (v_capsize may be Infinity),
//                                      or null if never self-stable (bikelib.stable_speed_range)
//   bikelib.trackModes(p, speeds)   -> the eigenvalues followed across speed and named (track_modes)
//   bikelib.geometry(p)             -> the side view's points (bikelib.geometry.bicycle_geometry)
//   bikelib.view(p, speeds)         -> {modes, stable, geometry}: the three above, the bicycle
//                                      checked once (what the explorer draws)
// p has the 26 benchmark parameters by name (SI units, lam in rad). A bicycle that is not
// physical is refused, by the rules of bikelib.parameters.check_physical (their data generated
// from the library), with a BikelibError whose .parameter and .rule are those of the library's
// NotPhysicalError. An optional last argument {triangleTolerance: x} is the library's
// triangle_tolerance. The geometry is printed from the library too (bikelib_model.js).
(function (root) {
  "use strict";

  const model = root.bikelibModel;
  if (!model) {
    throw new Error("bikelib.js: load _static/bikelib_model.js (generated at build time) first");
  }
  const NAMES = model.PARAMETER_NAMES;

  // -- validation: the rules of bikelib.parameters.check_physical ---------------------------
  // The rules' data (which parameters, their units and meanings, the bodies, the limits) come
  // from the library at build time (bikelib.javascript.physical_rules_data); the comparisons are
  // here. A refusal is a BikelibError naming the parameter and the rule (a key of rules.names),
  // as bikelib.errors.NotPhysicalError does; tests/browser/test_explorer.py compares the two by
  // those, on hundreds of bicycles.
  const RULES = model.constants.rules;
  const MAX_SPEED = RULES.max_speed;
  const MAX_SPEEDS = RULES.max_speeds; // per call: the page's main thread computes them

  /** An Error that says which parameter broke which rule (bikelib.errors.NotPhysicalError). */
  class BikelibError extends Error {
    constructor(message, parameter, rule) {
      super(message);
      this.name = "BikelibError";
      this.parameter = parameter;
      this.rule = rule;
    }
  }

  /** A value for a message: a number as JavaScript writes it, anything else as JSON or a string. */
  function shown(x) {
    if (typeof x === "number") return String(x);
    if (typeof x === "bigint") return `${x}n`;
    try {
      const json = JSON.stringify(x);
      return json === undefined ? String(x) : json.length > 80 ? `${json.slice(0, 77)}...` : json;
    } catch (e) {
      return Object.prototype.toString.call(x);
    }
  }

  function refuse(name, value, rule, text) {
    throw new BikelibError(`${name} = ${shown(value)} [${RULES.units[name] || "kg m^2"}]: ${text}`, name, rule);
  }

  function inertia(p, body) {
    if (body === "R" || body === "F") {
      const ixx = p[`I${body}xx`];
      return [ixx, p[`I${body}yy`], ixx, 0.0];
    }
    return ["xx", "yy", "zz", "xz"].map((k) => p[`I${body}${k}`]);
  }

  /** Principal moments of inertia of one body, ascending [kg m^2]. */
  function principalMoments(p, body) {
    const [ixx, iyy, izz, ixz] = inertia(p, body);
    const mean = 0.5 * (ixx + izz);
    const radius = Math.hypot(0.5 * (ixx - izz), ixz);
    return [mean - radius, iyy, mean + radius].sort((a, b) => a - b);
  }

  /**
   * The 26 parameters as a plain object of numbers, read once; a BikelibError, naming the
   * parameter and the rule, if the bicycle is not physical (bikelib.parameters.check_physical).
   * @param {object} p the parameters by name
   * @param {{triangleTolerance?: number}} [options] triangleTolerance: as triangle_tolerance (Infinity accepts any excess)
   */
  function checkBicycle(p, options) {
    const opts = options || {};
    if (p === null || typeof p !== "object" || Array.isArray(p)) {
      throw new TypeError(`p = ${shown(p)}: must be an object of the 26 parameters by name`);
    }
    const keys = Object.keys(p);
    const lower = new Map(NAMES.map((n) => [n.toLowerCase(), n]));
    const unknown = keys
      .filter((k) => !NAMES.includes(k))
      .map((k) => (lower.has(k.toLowerCase()) ? `'${k}' (did you mean '${lower.get(k.toLowerCase())}'?)` : `'${k}'`));
    const missing = NAMES.filter((n) => !Object.prototype.hasOwnProperty.call(p, n)).map((n) => `'${n}'`);
    const problems = [];
    if (unknown.length) problems.push("unknown parameter(s) " + unknown.join(", "));
    if (missing.length) problems.push("missing parameter(s) " + missing.join(", "));
    if (problems.length) throw new Error(problems.join("; "));
    const bike = {};
    for (const name of NAMES) {
      const value = p[name]; // read once: what is checked is what is computed with
      if (typeof value !== "number") {
        const kind = value === null ? "None" : typeof value === "boolean" ? "bool" : typeof value;
        throw new TypeError(`${name} = ${shown(value)}: must be a real number, not ${kind}`);
      }
      bike[name] = value;
    }
    const tol = opts.triangleTolerance === undefined ? 0.0 : opts.triangleTolerance;
    if (typeof tol !== "number" || !(tol >= 0)) {
      throw new Error(`triangle_tolerance = ${shown(tol)}: must be >= 0 (Infinity accepts any excess)`);
    }
    for (const name of NAMES) {
      if (!Number.isFinite(bike[name])) throw new BikelibError(`${name} = ${shown(bike[name])}: must be finite`, name, "finite");
    }
    for (const [name, [, description]] of Object.entries(RULES.positive)) {
      if (bike[name] <= 0) refuse(name, bike[name], "positive", `${description} must be positive`);
    }
    for (const [name, [, description, zero]] of Object.entries(RULES.nonnegative)) {
      if (bike[name] < 0) refuse(name, bike[name], "nonnegative", `${description} must be positive or zero (zero: ${zero})`);
    }
    if (Math.abs(bike.lam) >= Math.PI / 2) refuse("lam", bike.lam, "steer_tilt", `breaks the rule that ${RULES.names.steer_tilt}`);
    for (const name of ["zB", "zH"]) {
      if (bike[name] >= 0) refuse(name, bike[name], "above_ground", `breaks the rule that ${RULES.names.above_ground} (z points down, so ${name} < 0)`);
    }
    for (const body of ["R", "F"]) {
      const [spin, diameter] = [bike[`I${body}yy`], bike[`I${body}xx`]];
      if (bike[`r${body}`] === 0 && spin !== 0) {
        refuse(`r${body}`, bike[`r${body}`], "skate", `breaks the rule that ${RULES.names.skate}; I${body}yy = ${spin}`);
      }
      if (bike[`m${body}`] === 0 && (spin !== 0 || diameter !== 0)) {
        refuse(`m${body}`, bike[`m${body}`], "massless", `breaks the rule that ${RULES.names.massless}; I${body}xx = ${diameter}, I${body}yy = ${spin}`);
      }
    }
    for (const [body, bodyName] of Object.entries(RULES.bodies)) {
      const [ixx, iyy, izz, ixz] = inertia(bike, body);
      const text = `breaks the rule that ${RULES.names.semidefinite} (here the ${bodyName}'s)`;
      for (const [key, value] of [["xx", ixx], ["yy", iyy], ["zz", izz]]) {
        const param = `I${body}${key}`;
        if (value < 0) refuse(param in bike ? param : `I${body}xx`, value, "semidefinite", text);
      }
      // I_xx I_zz >= I_xz^2, up to round-off; a zero moment is named first, as the cause
      if ((body === "B" || body === "H") && ixx * izz - ixz * ixz < -1e-12 * ixz * ixz) {
        for (const zero of [`I${body}xx`, `I${body}zz`]) {
          if (bike[zero] === 0) refuse(zero, 0.0, "semidefinite", `${text}: a zero moment needs I${body}xz = 0`);
        }
        refuse(`I${body}xz`, ixz, "semidefinite", `${text}: I${body}xz^2 <= I${body}xx I${body}zz`);
      }
      if (tol === Infinity) continue; // accepted knowingly, whatever the excess
      const [small, middle, large] = principalMoments(bike, body);
      const rest = Math.max(small + middle, 0.0);
      if (large - rest > tol * rest + 1e-12 * large) {
        const excess = small + middle > 0 ? ` by ${(100 * (large / (small + middle) - 1)).toPrecision(3)} %` : "";
        throw new BikelibError(
          `${bodyName} (${body}): principal moments (${[small, middle, large].map((x) => x.toPrecision(6)).join(", ")}) ` +
            `kg m^2 break the rule that ${RULES.names.triangle}${excess}`,
          body,
          "triangle",
        );
      }
    }
    return bike;
  }

  /** Refuse a physical bicycle whose model's numbers leave floating point (bikelib.validation.check_model_range). */
  function checkModelRange(bike, ok, problem) {
    if (ok) return;
    const orders = NAMES.filter((k) => bike[k] !== 0).map((k) => [k, Math.abs(Math.log10(Math.abs(bike[k])))]);
    const top = Math.max(0, ...orders.map(([, o]) => o));
    const extreme = orders
      .filter(([, o]) => o >= top / 2)
      .sort((x, y) => y[1] - x[1])
      .slice(0, 3)
      .map(([k]) => `${k} = ${bike[k].toPrecision(6)}`);
    throw new BikelibError(
      `p: ${problem} for this bicycle, whose most extreme parameters are ${extreme.join(", ")} (SI units); ` +
        "check the values and their units",
      "p",
      "model_range",
    );
  }

  /** {M, C1, K0, K2} of a checked bicycle, refused where round-off would swamp them (canonical_matrices). */
  function checkedMatrices(bike) {
    const m = model.matrices(bike);
    const finite = ["M", "C1", "K0", "K2"].every((k) => m[k].every((row) => row.every(Number.isFinite)));
    checkModelRange(bike, finite, "the model's matrices overflow the floating-point range");
    const relativeDet = 1.0 - (m.M[0][1] / m.M[0][0]) * (m.M[1][0] / m.M[1][1]);
    checkModelRange(
      bike,
      m.M[0][0] > 0 && m.M[1][1] > 0 && relativeDet > RULES.min_relative_det,
      `the model's mass matrix M is singular to working precision (det M / (M[0, 0] M[1, 1]) <= ${RULES.min_relative_det})`,
    );
    return m;
  }

  function checkSpeeds(speeds) {
    const list = typeof speeds === "number" ? [speeds] : speeds;
    if (!Array.isArray(list) && !ArrayBuffer.isView(list)) {
      throw new TypeError(`speeds = ${shown(speeds)}: must be an array of speeds [m/s]`);
    }
    if (list.length > MAX_SPEEDS) {
      throw new BikelibError(
        `speeds has ${list.length} speeds: at most ${MAX_SPEEDS} in the browser, whose main thread they ` +
          `would block; the library (bikelib.eigenvalues in Python) takes up to ${RULES.max_batch}`,
        "speeds",
        "max_speeds",
      );
    }
    for (let i = 0; i < list.length; i++) {
      const v = list[i];
      if (typeof v !== "number") {
        throw new TypeError(`speeds[${i}] = ${shown(v)}: must be a real number [m/s], not ${typeof v}`);
      }
      if (!Number.isFinite(v)) throw new Error(`speeds[${i}] = ${shown(v)}: must be finite`);
      if (Math.abs(v) > MAX_SPEED) {
        throw new Error(
          `speeds[${i}] = ${shown(v)}: speeds must lie within +-${MAX_SPEED} m/s ` +
            "(beyond it round-off swamps the model's smallest eigenvalue)",
        );
      }
    }
    return list;
  }

  // -- the eigenvalue problem: balancing, Hessenberg form and the shifted QR algorithm ---------

  /** The state matrix A = [0 I; -M^-1 (g K0 + v^2 K2), -v M^-1 C1] as a 1-based 5x5 array. */
  function stateMatrix(m, g, v) {
    const [[m00, m01], [m10, m11]] = m.M;
    const det = m00 * m11 - m01 * m10;
    const inv = [
      [m11 / det, -m01 / det],
      [-m10 / det, m00 / det],
    ];
    const K = [0, 1].map((i) => [0, 1].map((j) => g * m.K0[i][j] + v * v * m.K2[i][j]));
    const C = [0, 1].map((i) => [0, 1].map((j) => v * m.C1[i][j]));
    const a = [0, 1, 2, 3, 4].map(() => new Float64Array(5));
    a[1][3] = 1.0;
    a[2][4] = 1.0;
    for (let i = 0; i < 2; i++) {
      for (let j = 0; j < 2; j++) {
        a[3 + i][1 + j] = -(inv[i][0] * K[0][j] + inv[i][1] * K[1][j]);
        a[3 + i][3 + j] = -(inv[i][0] * C[0][j] + inv[i][1] * C[1][j]);
      }
    }
    return a;
  }

  /** Balance a (1-based, n x n) in place by powers of two (the eigenvalues do not change). */
  function balance(a, n) {
    const RADIX = 2;
    const SQRDX = RADIX * RADIX;
    let done = false;
    while (!done) {
      done = true;
      for (let i = 1; i <= n; i++) {
        let r = 0;
        let c = 0;
        for (let j = 1; j <= n; j++) {
          if (j !== i) {
            c += Math.abs(a[j][i]);
            r += Math.abs(a[i][j]);
          }
        }
        if (c !== 0 && r !== 0) {
          let g = r / RADIX;
          let f = 1;
          const s = c + r;
          while (c < g) {
            f *= RADIX;
            c *= SQRDX;
          }
          g = r * RADIX;
          while (c > g) {
            f /= RADIX;
            c /= SQRDX;
          }
          if ((c + r) / f < 0.95 * s) {
            done = false;
            for (let j = 1; j <= n; j++) a[i][j] /= f;
            for (let j = 1; j <= n; j++) a[j][i] *= f;
          }
        }
      }
    }
  }

  /** Reduce a (1-based) to upper Hessenberg form in place by Householder reflections. */
  function hessenberg(a, n) {
    for (let k = 1; k <= n - 2; k++) {
      let scale = 0;
      for (let i = k + 1; i <= n; i++) scale += Math.abs(a[i][k]);
      if (scale === 0) continue;
      const u = new Float64Array(n + 1);
      let h = 0;
      for (let i = k + 1; i <= n; i++) {
        u[i] = a[i][k] / scale;
        h += u[i] * u[i];
      }
      const alpha = u[k + 1] >= 0 ? -Math.sqrt(h) : Math.sqrt(h);
      h -= u[k + 1] * alpha;
      u[k + 1] -= alpha;
      // a <- (I - u u^T / h) a (I - u u^T / h)
      for (let j = 1; j <= n; j++) {
        let f = 0;
        for (let i = k + 1; i <= n; i++) f += u[i] * a[i][j];
        f /= h;
        for (let i = k + 1; i <= n; i++) a[i][j] -= f * u[i];
      }
      for (let i = 1; i <= n; i++) {
        let f = 0;
        for (let j = k + 1; j <= n; j++) f += u[j] * a[i][j];
        f /= h;
        for (let j = k + 1; j <= n; j++) a[i][j] -= f * u[j];
      }
      a[k + 1][k] = scale * alpha;
      for (let i = k + 2; i <= n; i++) a[i][k] = 0;
    }
  }

  /**
   * Eigenvalues of an upper Hessenberg matrix (1-based, destroyed): Francis' double-shift QR
   * algorithm (EISPACK's hqr). Conjugate pairs come out exactly conjugate.
   */
  function hqr(a, n) {
    const wr = new Float64Array(n + 1);
    const wi = new Float64Array(n + 1);
    let anorm = 0;
    for (let i = 1; i <= n; i++) for (let j = Math.max(i - 1, 1); j <= n; j++) anorm += Math.abs(a[i][j]);
    let nn = n;
    let t = 0;
    let p = 0;
    let q = 0;
    let r = 0;
    let s = 0;
    let w = 0;
    let x = 0;
    let y = 0;
    let z = 0;
    while (nn >= 1) {
      let its = 0;
      let l;
      do {
        for (l = nn; l >= 2; l--) {
          s = Math.abs(a[l - 1][l - 1]) + Math.abs(a[l][l]);
          if (s === 0) s = anorm;
          if (Math.abs(a[l][l - 1]) + s === s) {
            a[l][l - 1] = 0;
            break;
          }
        }
        x = a[nn][nn];
        if (l === nn) {
          wr[nn] = x + t;
          wi[nn] = 0;
          nn -= 1;
        } else {
          y = a[nn - 1][nn - 1];
          w = a[nn][nn - 1] * a[nn - 1][nn];
          if (l === nn - 1) {
            p = 0.5 * (y - x);
            q = p * p + w;
            z = Math.sqrt(Math.abs(q));
            x += t;
            if (q >= 0) {
              z = p + (p >= 0 ? Math.abs(z) : -Math.abs(z));
              wr[nn - 1] = wr[nn] = x + z;
              if (z !== 0) wr[nn] = x - w / z;
              wi[nn - 1] = wi[nn] = 0;
            } else {
              wr[nn - 1] = wr[nn] = x + p;
              wi[nn - 1] = -z;
              wi[nn] = z;
            }
            nn -= 2;
          } else {
            if (its === 60) throw new Error("bikelib.js: the QR iteration did not converge");
            if (its === 10 || its === 20) {
              // exceptional shift
              t += x;
              for (let i = 1; i <= nn; i++) a[i][i] -= x;
              s = Math.abs(a[nn][nn - 1]) + Math.abs(a[nn - 1][nn - 2]);
              y = x = 0.75 * s;
              w = -0.4375 * s * s;
            }
            ++its;
            let m;
            for (m = nn - 2; m >= l; m--) {
              z = a[m][m];
              r = x - z;
              s = y - z;
              p = (r * s - w) / a[m + 1][m] + a[m][m + 1];
              q = a[m + 1][m + 1] - z - r - s;
              r = a[m + 2][m + 1];
              s = Math.abs(p) + Math.abs(q) + Math.abs(r);
              p /= s;
              q /= s;
              r /= s;
              if (m === l) break;
              const u = Math.abs(a[m][m - 1]) * (Math.abs(q) + Math.abs(r));
              const v = Math.abs(p) * (Math.abs(a[m - 1][m - 1]) + Math.abs(z) + Math.abs(a[m + 1][m + 1]));
              if (u + v === v) break;
            }
            for (let i = m + 2; i <= nn; i++) {
              a[i][i - 2] = 0;
              if (i !== m + 2) a[i][i - 3] = 0;
            }
            for (let k = m; k <= nn - 1; k++) {
              if (k !== m) {
                p = a[k][k - 1];
                q = a[k + 1][k - 1];
                r = 0;
                if (k !== nn - 1) r = a[k + 2][k - 1];
                x = Math.abs(p) + Math.abs(q) + Math.abs(r);
                if (x !== 0) {
                  p /= x;
                  q /= x;
                  r /= x;
                }
              }
              const norm = Math.sqrt(p * p + q * q + r * r);
              s = p >= 0 ? norm : -norm;
              if (s !== 0) {
                if (k === m) {
                  if (l !== m) a[k][k - 1] = -a[k][k - 1];
                } else {
                  a[k][k - 1] = -s * x;
                }
                p += s;
                x = p / s;
                y = q / s;
                z = r / s;
                q /= p;
                r /= p;
                for (let j = k; j <= nn; j++) {
                  p = a[k][j] + q * a[k + 1][j];
                  if (k !== nn - 1) {
                    p += r * a[k + 2][j];
                    a[k + 2][j] -= p * z;
                  }
                  a[k + 1][j] -= p * y;
                  a[k][j] -= p * x;
                }
                const mmin = nn < k + 3 ? nn : k + 3;
                for (let i = l; i <= mmin; i++) {
                  p = x * a[i][k] + y * a[i][k + 1];
                  if (k !== nn - 1) {
                    p += z * a[i][k + 2];
                    a[i][k + 2] -= p * r;
                  }
                  a[i][k + 1] -= p * q;
                  a[i][k] -= p;
                }
              }
            }
          }
        }
      } while (l < nn - 1);
    }
    const out = [];
    for (let i = 1; i <= n; i++) out.push([wr[i], wi[i]]);
    return out;
  }

  /** The four eigenvalues [re, im] of the state matrix at speed v, in the QR algorithm's order. */
  function eigenvaluesAt(m, g, v) {
    const a = stateMatrix(m, g, v);
    balance(a, 4);
    hessenberg(a, 4);
    return hqr(a, 4);
  }

  function byRealThenImag(e, f) {
    return e[0] - f[0] || e[1] - f[1];
  }

  /**
   * Eigenvalues of the uncontrolled bicycle against speed (bikelib.eigenvalues).
   * @param {object} p the 26 parameters by name
   * @param {number[]} speeds forward speeds [m/s]
   * @returns {number[][][]} per speed, four [re, im] pairs [1/s], sorted by real part, then imaginary
   */
  function eigenvalues(p, speeds, options) {
    const bike = checkBicycle(p, options);
    const list = checkSpeeds(speeds);
    const m = checkedMatrices(bike);
    return Array.from(list, (v) => eigenvaluesAt(m, bike.g, v).sort(byRealThenImag));
  }

  // -- the exact self-stable speed range: roots of the Routh-Hurwitz polynomials in u = v^2 --------

  /** Positive real roots u of c0 + c1 u + c2 u^2 (NaN where none): no cancellation, two Newton steps. */
  function quadraticRoots(c0, c1, c2) {
    const disc = c1 * c1 - 4 * c2 * c0;
    const root = disc >= 0 ? Math.sqrt(disc) : NaN;
    const q = -0.5 * (c1 + (c1 >= 0 ? root : -root));
    let u = [c2 !== 0 ? q / c2 : NaN, c0 / q].map((x) => (Number.isFinite(x) && x > 0 ? x : NaN));
    for (let it = 0; it < 2; it++) {
      u = u.map((x) => {
        const slope = c1 + 2 * c2 * x;
        const step = (c0 + (c1 + c2 * x) * x) / slope;
        return Number.isFinite(step) && slope !== 0 ? x - step : x;
      });
    }
    return u;
  }

  /**
   * The coefficients a[k][j] of the characteristic polynomial (bikelib.characteristic_polynomial),
   * refused where they leave floating point.
   */
  function polynomialOf(bike) {
    const a = model.polynomial(checkedMatrices(bike), bike.g);
    checkModelRange(
      bike,
      a.every((row) => row.every(Number.isFinite)) && a[4][0] > 0,
      "the model's characteristic polynomial overflows (or underflows) the floating-point range",
    );
    return a;
  }

  /** a scaled by a power of two, exactly, its largest coefficient into [0.5, 1) (no overflow in H3). */
  function normalised(a) {
    const largest = Math.max(...a.map((row) => Math.max(...row.map(Math.abs))));
    if (!(largest > 0)) return a;
    let e = Math.floor(Math.log2(largest)) + 1;
    if (largest * Math.pow(2, -e) >= 1) e += 1;
    if (largest * Math.pow(2, -e) < 0.5) e -= 1;
    const scale = Math.pow(2, -e);
    return a.map((row) => row.map((x) => x * scale));
  }

  /** The rows of bikelib.stable_speeds.hurwitz_polynomials (of the normalised coefficients). */
  function hurwitzRows(bike) {
    return model.hurwitz(normalised(polynomialOf(bike)));
  }

  /** All stable intervals [[lower, upper], ...] [m/s] (bikelib.stable_speed_intervals). */
  function intervalsOfRows(h) {
    const roots = [];
    for (let k = 1; k <= 4; k++) roots.push(...quadraticRoots(h[k][0], h[k][1], h[k][2]));
    // as the library: a root above MAX_SPEED is no edge (the model is not trusted there)
    const lower = [0, ...roots.map((u) => (Number.isNaN(u) || u > MAX_SPEED ** 2 ? Infinity : Math.sqrt(u)))].sort(
      (a, b) => a - b,
    );
    const upper = [...lower.slice(1), Infinity];
    const intervals = [];
    for (let i = 0; i < lower.length; i++) {
      const lo = lower[i];
      const hi = upper[i];
      const last = lo < MAX_SPEED ? 0.5 * (lo + MAX_SPEED) : 2 * lo + 1.0; // within the model's range
      const probe = hi === Infinity ? last : 0.5 * (lo + hi);
      const u = Number.isFinite(probe) ? probe * probe : 0;
      const stable = Number.isFinite(lo) && hi > lo && h.every((row) => row[0] + row[1] * u + row[2] * u * u > 0);
      if (!stable) continue;
      if (intervals.length && intervals[intervals.length - 1][1] === lo) intervals[intervals.length - 1][1] = hi;
      else intervals.push([lo, hi]);
    }
    return intervals;
  }

  /** All intervals of positive speed in which the bicycle is self-stable, exactly. */
  function stableSpeedIntervals(p, options) {
    return intervalsOfRows(hurwitzRows(checkBicycle(p, options)));
  }

  /** The first stable interval of a checked bicycle, or null. */
  function stableRangeOf(bike) {
    const intervals = intervalsOfRows(hurwitzRows(bike));
    return intervals.length ? intervals[0] : null;
  }

  /**
   * The self-stable speed range [v_weave, v_capsize] [m/s] (bikelib.stable_speed_range), exact.
   * @returns {number[] | null} v_capsize is Infinity if stable at every higher speed; null if never stable
   */
  function stableSpeedRange(p, options) {
    return stableRangeOf(checkBicycle(p, options));
  }

  // -- modes: the eigenvalues followed across speed and named (bikelib.modes.track_modes) ----------

  const PERMUTATIONS = (() => {
    const out = [];
    const walk = (prefix, rest) => {
      if (!rest.length) out.push(prefix);
      rest.forEach((x, i) => walk([...prefix, x], [...rest.slice(0, i), ...rest.slice(i + 1)]));
    };
    walk([], [0, 1, 2, 3]);
    return out;
  })();

  /**
   * The four eigenvalues against increasing speeds, followed continuously and named by what they
   * do: the complex pair is the weave, of the other two the one with the smaller real part at the
   * highest speed the caster, the other the capsize (as bikelib.modes.track_modes).
   * @returns {{speeds: number[], weave: number[][][], capsize: number[][], caster: number[][]}}
   *   weave: per speed the pair [[re, im], [re, im]], positive imaginary part first
   */
  function trackModes(p, speeds, options) {
    return modesOf(checkBicycle(p, options), speeds);
  }

  /** trackModes of a checked bicycle. */
  function modesOf(bike, speeds) {
    const list = Array.from(checkSpeeds(speeds));
    if (list.length < 2) throw new Error("speeds: need at least two speeds");
    for (let i = 1; i < list.length; i++) {
      if (!(list[i] > list[i - 1])) throw new Error(`speeds[${i}] = ${shown(list[i])}: speeds must be strictly increasing`);
    }
    const m = checkedMatrices(bike);
    const tracks = [eigenvaluesAt(m, bike.g, list[0])];
    for (let k = 1; k < list.length; k++) {
      const prev = tracks[k - 1];
      const raw = eigenvaluesAt(m, bike.g, list[k]);
      let best = null;
      let bestCost = Infinity;
      for (const perm of PERMUTATIONS) {
        let cost = 0;
        for (let i = 0; i < 4; i++) {
          const dr = raw[perm[i]][0] - prev[i][0];
          const di = raw[perm[i]][1] - prev[i][1];
          cost += dr * dr + di * di;
        }
        if (cost < bestCost) {
          bestCost = cost;
          best = perm;
        }
      }
      tracks.push(best.map((j) => raw[j]));
    }
    const oscillation = [0, 1, 2, 3].map((i) => tracks.reduce((sum, row) => sum + Math.abs(row[i][1]), 0));
    const byOscillation = [0, 1, 2, 3].sort((i, j) => oscillation[i] - oscillation[j]);
    let weave;
    if (Math.max(...oscillation) > 0) weave = byOscillation.slice(2);
    else weave = [0, 1, 2, 3].sort((i, j) => tracks[0][i][0] - tracks[0][j][0]).slice(2);
    const rest = [0, 1, 2, 3].filter((i) => !weave.includes(i));
    const last = tracks[tracks.length - 1];
    const [caster, capsize] = rest.sort((i, j) => last[i][0] - last[j][0]);
    return {
      speeds: list,
      weave: tracks.map((row) => {
        const [w0, w1] = [row[weave[0]], row[weave[1]]];
        const swap = w0[1] < w1[1] || (w0[1] === w1[1] && w0[0] < w1[0]);
        return swap ? [w1, w0] : [w0, w1];
      }),
      capsize: tracks.map((row) => row[capsize]),
      caster: tracks.map((row) => row[caster]),
    };
  }

  /** Side-view points [x, height] [m] of the upright bicycle (bikelib.geometry.bicycle_geometry),
   * printed from the library's formulas (bikelib.geometry.side_view_points). */
  function geometry(p, options) {
    return model.geometry(checkBicycle(p, options));
  }

  /**
   * What an explorer draws of a bicycle, the bicycle checked once: its tracked modes over
   * `speeds`, its self-stable range and its side view (trackModes, stableSpeedRange, geometry).
   * @returns {{modes: object, stable: number[] | null, geometry: object}}
   */
  function view(p, speeds, options) {
    const bike = checkBicycle(p, options);
    return { modes: modesOf(bike, speeds), stable: stableRangeOf(bike), geometry: model.geometry(bike) };
  }

  root.bikelib = Object.freeze({
    PARAMETER_NAMES: NAMES,
    BikelibError,
    constants: model.constants,
    checkBicycle,
    eigenvalues,
    stableSpeedRange,
    stableSpeedIntervals,
    trackModes,
    geometry,
    view,
    principalMoments: (p, body, options) => principalMoments(checkBicycle(p, options), body),
    matrices: (p, options) => checkedMatrices(checkBicycle(p, options)),
    characteristicPolynomial: (p, options) => polynomialOf(checkBicycle(p, options)),
  });
})(typeof window !== "undefined" ? window : globalThis);
