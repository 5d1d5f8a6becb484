// The explorer of chapter 8 on the site: sliders, the eigenvalues against speed, the exact
// self-stable range and the bicycle drawn to scale, computed in the reader's browser by
// window.bikelib (bikelib.js, on the formulas generated from bikelib.symbolic). Hand-written,
// without any library. It fills every element with the attribute data-bikelib-explorer.
(function () {
  "use strict";

  const SVG = "http://www.w3.org/2000/svg";
  const RE_RANGE = [-10, 10]; // [1/s]
  const IM_RANGE = [0, 10]; // [rad/s]

  /** m_B as HTML: m<sub>B</sub>. */
  const symbolHtml = (symbol) => symbol.replace(/_(\w+)/, "<sub>$1</sub>");

  /** The sliders of the library's table (bikelib.explorer.CONTROLS, through site_constants()):
   *  the value shown is scale * p[parameter]. */
  function controlsOf(constants) {
    return constants.controls.map((c) => ({
      key: c.key,
      label: c.label,
      sym: symbolHtml(c.symbol),
      unit: c.unit,
      min: c.minimum,
      max: c.maximum,
      step: c.step,
      spin: c.spin,
      get: (p) => c.scale * p[c.parameter],
      set: (p, x) => ({ ...p, [c.parameter]: x / c.scale }),
    }));
  }

  const fmt = (x, digits) => (Number.isFinite(x) ? x.toFixed(digits) : "∞");

  /** The explorer's words in the page's language: the library's catalogue for the edition being
   *  built (site_constants()["words"], bikelib.i18n), {name} filled in from values. */
  function t(text, values = {}) {
    const words = (window.bikelib && window.bikelib.constants.words) || {};
    return (words[text] || text).replace(/\{(\w+)\}/g, (_, name) => String(values[name]));
  }

  function el(tag, attrs, parent, ns) {
    const e = ns ? document.createElementNS(SVG, tag) : document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === "text") e.textContent = v;
      else if (k === "html") e.innerHTML = v;
      else e.setAttribute(k, v);
    }
    if (parent) parent.appendChild(e);
    return e;
  }
  const svgEl = (tag, attrs, parent) => el(tag, attrs, parent, true);

  /** Set an SVG text to [text, subscript, text, ...]. */
  function subscripted(text, parts) {
    text.textContent = "";
    parts.forEach((part, i) => {
      const span = svgEl("tspan", { text: part }, text);
      if (i % 2 === 1) {
        span.setAttribute("baseline-shift", "sub");
        span.setAttribute("font-size", "75%");
      }
    });
  }

  /** An x-y plot of speed against one part of the eigenvalues, with its static frame drawn once. */
  class Plot {
    constructor(parent, id, title, ylabel, yRange, colors, vMax) {
      this.W = 400;
      this.H = 280;
      this.m = { l: 50, r: 12, t: 30, b: 48 };
      this.vMax = vMax;
      this.yRange = yRange;
      const wrap = el("div", { class: `bx-plot bx-plot-${id}` }, parent);
      this.svg = svgEl("svg", { viewBox: `0 0 ${this.W} ${this.H}`, role: "img", "aria-labelledby": `${id}-title ${id}-desc`, id }, wrap);
      svgEl("title", { id: `${id}-title`, text: title }, this.svg);
      this.desc = svgEl("desc", { id: `${id}-desc` }, this.svg);
      const clip = svgEl("clipPath", { id: `${id}-clip` }, svgEl("defs", {}, this.svg));
      svgEl("rect", { x: this.m.l, y: this.m.t, width: this.W - this.m.l - this.m.r, height: this.H - this.m.t - this.m.b }, clip);
      this.band = svgEl("rect", { class: "bx-band", y: this.m.t, height: this.H - this.m.t - this.m.b, x: 0, width: 0 }, this.svg);
      const axes = svgEl("g", { class: "bx-axes", "aria-hidden": "true" }, this.svg);
      for (let v = 0; v <= vMax; v += 2) {
        const x = this.x(v);
        svgEl("line", { class: "bx-grid", x1: x, x2: x, y1: this.m.t, y2: this.H - this.m.b }, axes);
        svgEl("text", { class: "bx-tick", x, y: this.H - this.m.b + 18, "text-anchor": "middle", text: String(v) }, axes);
      }
      const [y0, y1] = yRange;
      const stepY = (y1 - y0) / 4 >= 5 ? 5 : 2.5;
      for (let y = y0; y <= y1 + 1e-9; y += stepY) {
        const yy = this.y(y);
        svgEl("line", { class: y === 0 ? "bx-zero" : "bx-grid", x1: this.m.l, x2: this.W - this.m.r, y1: yy, y2: yy }, axes);
        svgEl("text", { class: "bx-tick", x: this.m.l - 6, y: yy + 5, "text-anchor": "end", text: String(y) }, axes);
      }
      svgEl("rect", { class: "bx-frame", x: this.m.l, y: this.m.t, width: this.W - this.m.l - this.m.r, height: this.H - this.m.t - this.m.b }, axes);
      svgEl("text", { class: "bx-label", x: (this.m.l + this.W - this.m.r) / 2, y: this.H - 6, "text-anchor": "middle", text: t("speed v [m/s]") }, axes);
      svgEl("text", { class: "bx-label", x: this.m.l, y: 20, text: ylabel }, axes);
      const lines = svgEl("g", { "clip-path": `url(#${id}-clip)` }, this.svg);
      this.lines = {};
      for (const [name, style] of Object.entries(colors)) {
        this.lines[name] = svgEl("polyline", { class: `bx-line bx-${name.replace(/\d$/, "")}`, fill: "none", stroke: style.color, "stroke-dasharray": style.dash }, lines);
      }
    }
    x(v) {
      return this.m.l + (v / this.vMax) * (this.W - this.m.l - this.m.r);
    }
    y(value) {
      const [y0, y1] = this.yRange;
      const clamped = Math.max(y0 - 50, Math.min(y1 + 50, value));
      return this.H - this.m.b - ((clamped - y0) / (y1 - y0)) * (this.H - this.m.t - this.m.b);
    }
    draw(name, speeds, values) {
      let points = "";
      for (let i = 0; i < speeds.length; i++) points += `${this.x(speeds[i]).toFixed(2)},${this.y(values[i]).toFixed(2)} `;
      this.lines[name].setAttribute("points", points);
    }
    shade(range) {
      if (!range) {
        this.band.setAttribute("width", 0);
        return;
      }
      const x0 = this.x(Math.min(range[0], this.vMax));
      const x1 = this.x(Math.min(range[1], this.vMax));
      this.band.setAttribute("x", x0.toFixed(2));
      this.band.setAttribute("width", Math.max(0, x1 - x0).toFixed(2));
    }
  }

  /** The bicycle's side view, to scale (as bikelib.plotting.draw_bicycle draws it). Its labels
   *  keep off each other and off the drawing at every slider position (tests/browser/test_explorer.py
   *  checks the extremes of every slider): the dimensions sit below the ground, each on a row of
   *  its own, and the tilt's label above the front wheel. */
  class Side {
    constructor(parent, id) {
      this.k = 190; // px per m
      this.x0 = -0.45; // the left edge [m]
      this.h1 = 1.75; // the top [m]
      this.W = 2.45 * this.k;
      this.H = (this.h1 + 0.4) * this.k;
      const wrap = el("div", { class: "bx-side" }, parent);
      this.svg = svgEl("svg", { viewBox: `0 0 ${this.W} ${this.H}`, role: "img", "aria-labelledby": `${id}-title ${id}-desc`, id }, wrap);
      svgEl("title", { id: `${id}-title`, text: t("The bicycle to scale, seen from its right side") }, this.svg);
      this.desc = svgEl("desc", { id: `${id}-desc` }, this.svg);
      this.g = svgEl("g", {}, this.svg);
      const X = (x) => (x - this.x0) * this.k;
      const Y = (h) => (this.h1 - h) * this.k;
      this.X = X;
      this.Y = Y;
      svgEl("line", { class: "bx-ground", x1: X(-0.5), x2: X(2.0), y1: Y(0), y2: Y(0) }, this.g);
      const parts = {};
      parts.rear = svgEl("circle", { class: "bx-wheel" }, this.g);
      parts.front = svgEl("circle", { class: "bx-wheel" }, this.g);
      parts.axis = svgEl("line", { class: "bx-axis" }, this.g);
      parts.frame = svgEl("polyline", { class: "bx-rear-frame", fill: "none" }, this.g);
      parts.fork = svgEl("polyline", { class: "bx-fork", fill: "none" }, this.g);
      parts.height = svgEl("line", { class: "bx-dim-dotted" }, this.g);
      parts.heightText = svgEl("text", { class: "bx-dim-text bx-label-text", "data-label": "height" }, this.g);
      parts.w = svgEl("line", { class: "bx-dim", "marker-start": `url(#${id}-arrow)`, "marker-end": `url(#${id}-arrow)` }, this.g);
      parts.wText = svgEl("text", { class: "bx-dim-text bx-label-text", "text-anchor": "middle", "data-label": "w" }, this.g);
      parts.c = svgEl("line", { class: "bx-dim bx-dim-c" }, this.g);
      parts.cEnds = [svgEl("line", { class: "bx-dim" }, this.g), svgEl("line", { class: "bx-dim" }, this.g)];
      parts.cText = svgEl("text", { class: "bx-dim-text bx-label-text", "data-label": "c" }, this.g);
      parts.vertical = svgEl("line", { class: "bx-dim-dotted" }, this.g);
      parts.arc = svgEl("path", { class: "bx-dim", fill: "none" }, this.g);
      parts.lamText = svgEl("text", { class: "bx-dim-text bx-label-text", "data-label": "lam" }, this.g);
      const defs = svgEl("defs", {}, this.svg);
      const marker = svgEl("marker", { id: `${id}-arrow`, viewBox: "0 0 10 10", refX: 5, refY: 5, markerWidth: 6, markerHeight: 6, orient: "auto-start-reverse" }, defs);
      svgEl("path", { d: "M 0 0 L 10 5 L 0 10 z", class: "bx-arrow" }, marker);
      parts.comB = this.com("B", "bx-com-B");
      parts.comH = this.com("H", "bx-com-H");
      parts.comT = this.com("T", "bx-com-T");
      this.parts = parts;
    }
    com(label, cls) {
      const g = svgEl("g", { class: `bx-com ${cls}` }, this.g);
      const r = 0.04 * this.k;
      svgEl("circle", { r, class: "bx-com-disc" }, g);
      svgEl("path", { d: `M0 0 L${r} 0 A${r} ${r} 0 0 0 0 ${-r} Z M0 0 L${-r} 0 A${r} ${r} 0 0 0 0 ${r} Z`, class: "bx-com-fill" }, g);
      g.label = svgEl("text", { class: "bx-label-text", "data-label": label, text: label }, g);
      g.r = r;
      return g;
    }
    /** Where a centre of mass's letter may go, relative to the mark: [dx, dy, anchor]. */
    static spots(r) {
      const out = [];
      for (const d of [r + 4, r + 12, r + 24]) {
        for (let k = 0; k < 12; k++) {
          const a = (k * Math.PI) / 6; // 0 = to the right, counter-clockwise
          const [cx, cy] = [Math.cos(a), -Math.sin(a)];
          const anchor = cx > 0.3 ? "start" : cx < -0.3 ? "end" : "middle";
          out.push([d * cx, d * cy + 7 + 7 * cy, anchor]);
        }
      }
      return out;
    }
    /** Points along every drawn shape, in the drawing's coordinates (sampled each 3 px). */
    samples() {
      const points = [];
      for (const shape of this.g.querySelectorAll("line, polyline, circle, path")) {
        if (shape.closest("defs, marker")) continue;
        const n = shape.getTotalLength();
        if (!(n > 0)) continue;
        const group = shape.parentNode.transform && shape.parentNode.transform.baseVal.consolidate();
        const [tx, ty] = group ? [group.matrix.e, group.matrix.f] : [0, 0];
        for (let k = 0, m = Math.ceil(n / 3); k <= m; k++) {
          const q = shape.getPointAtLength((n * k) / m);
          points.push([q.x + tx, q.y + ty]);
        }
      }
      return points;
    }
    /** The text's box in the drawing's coordinates (its group's offset added), 2 px larger. */
    static box(text) {
      const b = text.getBBox();
      const group = text.parentNode.transform && text.parentNode.transform.baseVal.consolidate();
      const [tx, ty] = group ? [group.matrix.e, group.matrix.f] : [0, 0];
      return { l: b.x + tx - 2, r: b.x + b.width + tx + 2, t: b.y + ty - 2, b: b.y + b.height + ty + 2 };
    }
    /** Put ``text`` at the first of ``spots`` ([x, y, anchor]) where it touches no drawn shape and
     *  no label already placed, inside the drawing; if none is free, where it touches least. */
    settle(text, spots, points, placed) {
      const cost = (b) =>
        (b.l < 0 || b.r > this.W || b.t < 0 || b.b > this.H ? 1000 : 0) +
        points.filter(([x, y]) => x > b.l && x < b.r && y > b.t && y < b.b).length +
        100 * placed.filter((o) => o.l < b.r && b.l < o.r && o.t < b.b && b.t < o.b).length;
      let best = null;
      for (const [x, y, anchor] of spots) {
        text.setAttribute("x", x);
        text.setAttribute("y", y);
        text.setAttribute("text-anchor", anchor);
        const c = cost(Side.box(text));
        if (best === null || c < best.c) best = { c, x, y, anchor };
        if (c === 0) break;
      }
      text.setAttribute("x", best.x);
      text.setAttribute("y", best.y);
      text.setAttribute("text-anchor", best.anchor);
      placed.push(Side.box(text));
    }
    draw(p, geo) {
      const { X, Y, k, W } = this;
      const P = this.parts;
      const at = (e, pt) => e.setAttribute("transform", `translate(${X(pt[0]).toFixed(1)} ${Y(pt[1]).toFixed(1)})`);
      const line = (e, a, b) => {
        e.setAttribute("x1", X(a[0]));
        e.setAttribute("y1", Y(a[1]));
        e.setAttribute("x2", X(b[0]));
        e.setAttribute("y2", Y(b[1]));
      };
      const text = (e, x, y, anchor) => {
        e.setAttribute("x", x);
        e.setAttribute("y", y);
        e.setAttribute("text-anchor", anchor);
      };
      const poly = (e, pts) => e.setAttribute("points", pts.map((q) => `${X(q[0]).toFixed(1)},${Y(q[1]).toFixed(1)}`).join(" "));
      for (const [e, hub, r] of [[P.rear, geo.rear_hub, p.rR], [P.front, geo.front_hub, p.rF]]) {
        e.setAttribute("cx", X(hub[0]));
        e.setAttribute("cy", Y(hub[1]));
        e.setAttribute("r", Math.max(r * k, 0.5));
      }
      line(P.axis, geo.axis_ground, geo.axis_top);
      const u = geo.steer_dir;
      const along = (geo.front_hub[0] - geo.axis_ground[0]) * u[0] + (geo.front_hub[1] - geo.axis_ground[1]) * u[1];
      const on = (t) => [geo.axis_ground[0] + t * u[0], geo.axis_ground[1] + t * u[1]];
      poly(P.fork, [geo.front_hub, on(along), on(along + 0.45)]);
      poly(P.frame, [geo.rear_hub, on(along + 0.25), geo.com_B, geo.rear_hub]);
      at(P.comB, geo.com_B);
      at(P.comH, geo.com_H);
      at(P.comT, geo.com_T);
      // the trail: on its own row just below the ground, between the front contact and the steer
      // axis's ground point, with end ticks; its label beside it, on the side with room
      const contact = [p.w, 0];
      const ground = geo.axis_ground;
      const yc = -0.07;
      line(P.c, [contact[0], yc], [ground[0], yc]);
      line(P.cEnds[0], [contact[0], 0], [contact[0], yc - 0.03]);
      line(P.cEnds[1], [ground[0], 0], [ground[0], yc - 0.03]);
      P.cText.textContent = `c = ${p.c.toFixed(3)} m`;
      // the wheelbase: the lowest row, its label under the arrow
      const yw = -0.2;
      line(P.w, [0, yw], [p.w, yw]);
      text(P.wText, X(p.w / 2), Y(yw) + 24, "middle");
      P.wText.textContent = `w = ${p.w.toFixed(3)} m`;
      // the tilt: the vertical through the axis's ground point up to above the front wheel, the
      // arc from it to the axis, and the label at the vertical's top, on its right
      const top = Math.max(2 * p.rF, geo.front_hub[1] + p.rF) + 0.1;
      line(P.vertical, ground, [ground[0], top]);
      const R = 0.45;
      const end = [ground[0] - R * Math.sin(p.lam), R * Math.cos(p.lam)];
      P.arc.setAttribute("d", `M ${X(ground[0])} ${Y(R)} A ${R * k} ${R * k} 0 0 0 ${X(end[0])} ${Y(end[1])}`);
      P.lamText.textContent = `λ = ${((p.lam * 180) / Math.PI).toFixed(1)}°`;
      // the height of B: dotted down to the ground, the label above B
      line(P.height, [geo.com_B[0], 0], geo.com_B);
      subscripted(P.heightText, ["−z", "B", ` = ${geo.com_B[1].toFixed(3)} m`]);
      // the labels, each where it touches nothing drawn and no other label
      const points = this.samples();
      const placed = [];
      text(P.wText, X(p.w / 2), Y(yw) + 24, "middle");
      placed.push(Side.box(P.wText));
      const cLeft = X(Math.min(contact[0], ground[0])) - 8;
      const cRight = X(Math.max(contact[0], ground[0])) + 8;
      this.settle(P.cText, [[cRight, Y(yc) + 9, "start"], [cLeft, Y(yc) + 9, "end"]], points, placed);
      const vx = X(ground[0]);
      const vy = Y(top);
      const tilts = [];
      for (const dy of [6, -8, -30, -52]) tilts.push([vx + 8, vy + dy, "start"], [vx - 8, vy + dy, "end"], [vx, vy + dy - 8, "middle"]);
      tilts.push([this.W - 4, 24, "end"]); // the drawing's top right corner
      this.settle(P.lamText, tilts, points, placed);
      for (const g of [P.comB, P.comT, P.comH]) {
        this.settle(g.label, Side.spots(g.r), points, placed);
      }
      const bx = X(geo.com_B[0]);
      const by = Y(geo.com_B[1]);
      const heights = [];
      for (const dy of [-26, -44, -62, -90, -120]) heights.push([bx, by + dy, "middle"], [bx + 10, by + dy, "start"], [bx - 10, by + dy, "end"]);
      heights.push([8, 24, "start"], [8, 48, "start"]); // the drawing's top left corner, above the rear wheel
      this.settle(P.heightText, heights, points, placed);
      this.desc.textContent = t(
        "Wheelbase {w} m, trail {c} m, steer axis tilted {lam} degrees from the vertical, rear frame centre of mass {h} m high, {m} kg.",
        { w: p.w.toFixed(3), c: p.c.toFixed(3), lam: ((p.lam * 180) / Math.PI).toFixed(1), h: geo.com_B[1].toFixed(3), m: p.mB },
      );
    }
  }

  function setup(root) {
    const lib = window.bikelib;
    const C = lib.constants;
    const CONTROLS = controlsOf(C);
    const [vFirst, vLast, vCount] = C.speeds;
    const SPEEDS = Array.from({ length: vCount }, (_, i) => vFirst + (i * (vLast - vFirst)) / (vCount - 1));
    const V_MAX = vLast;
    const BENCHMARK = Object.freeze({ ...C.benchmark });
    const colors = C.mode_colors;
    let p = { ...BENCHMARK };
    let spinning = { IRyy: BENCHMARK.IRyy, IFyy: BENCHMARK.IFyy };
    // data-bikelib-explorer="compact": only the controls named in data-controls (default: trail and
    // steer-axis tilt) and the spin switch, no presets, and the real parts only
    const compact = root.dataset.bikelibExplorer === "compact";
    const shown = (root.dataset.controls || "c lam").split(/\s+/);
    root.textContent = "";
    root.classList.add("bx-ready");
    if (compact) root.classList.add("bx-compact");

    const controls = el("div", { class: "bx-controls", role: "group", "aria-label": t("Parameters of the bicycle") }, root);
    const inputs = {};
    for (const c of CONTROLS.filter((c) => !compact || shown.includes(c.key))) {
      const row = el("div", { class: "bx-row" + (c.spin ? " bx-spin-row" : "") }, controls);
      el("label", { for: `bx-${c.key}-number`, id: `bx-${c.key}-label`, html: `${c.label} ${c.sym} [${c.unit}]` }, row);
      const range = el("input", { type: "range", id: `bx-${c.key}`, min: c.min, max: c.max, step: c.step, "aria-labelledby": `bx-${c.key}-label`, "data-key": c.key }, row);
      const number = el("input", { type: "number", id: `bx-${c.key}-number`, step: c.step, "data-key": c.key, inputmode: "decimal" }, row);
      inputs[c.key] = { c, range, number };
    }
    const spinRow = el("div", { class: "bx-row bx-switch" }, controls);
    const spin = el("input", { type: "checkbox", id: "bx-spin", role: "switch", checked: "" }, spinRow);
    el("label", { for: "bx-spin", html: t("spinning wheels (off: I<sub>Ryy</sub> = I<sub>Fyy</sub> = 0, no gyroscopic effect)") }, spinRow);
    const buttons = el("div", { class: "bx-buttons", role: "group", "aria-label": t("Preset bicycles") }, controls);
    const reset = el("button", { type: "button", id: "bx-reset", text: t("Reset: benchmark") }, buttons);
    const presets = (compact ? [] : C.thesis_table_2).map(([mass, lo, hi]) =>
      el("button", { type: "button", class: "bx-preset", "data-mass": mass, text: `mB = ${mass} kg`, title: t("the benchmark with mB = {mass} kg (the thesis prints {lo} to {hi} m/s)", { mass, lo: lo.toFixed(2), hi: hi.toFixed(2) }) }, buttons),
    );

    // what the sliders change, together: on a phone it stays on screen above the sliders
    const view = el("div", { class: "bx-view" }, root);
    const result = el("p", { class: "bx-result", id: "bx-result", "aria-live": "polite" }, view);
    const error = el("p", { class: "bx-error", id: "bx-error", role: "alert", hidden: "" }, view);
    const figures = el("div", { class: "bx-figures" }, view);
    const styles = {
      weave0: { color: colors.weave, dash: "" },
      weave1: { color: colors.weave, dash: "" },
      capsize: { color: colors.capsize, dash: "7 4" },
      caster: { color: colors.caster, dash: "8 3 2 3" },
    };
    const re = new Plot(figures, "bx-real", t("Real parts of the eigenvalues against speed"), "Re(s) [1/s]", RE_RANGE, styles, V_MAX);
    const legend = el("p", { class: "bx-legend" }, view);
    const im = compact ? null : new Plot(root, "bx-imag", t("Imaginary parts of the eigenvalues against speed"), "Im(s) [rad/s]", IM_RANGE, styles, V_MAX);
    for (const [name, style, text] of [
      ["weave", styles.weave0, "weave"],
      ["capsize", styles.capsize, "capsize"],
      ["caster", styles.caster, "caster"],
    ]) {
      const item = el("span", { class: `bx-key bx-key-${name}` }, legend);
      const s = svgEl("svg", { width: 30, height: 10, "aria-hidden": "true" }, item);
      svgEl("line", { x1: 0, x2: 30, y1: 5, y2: 5, stroke: style.color, "stroke-width": 2.5, "stroke-dasharray": style.dash }, s);
      el("span", { text: ` ${text}` }, item);
    }
    el("span", { class: "bx-key bx-key-band", html: `<span class="bx-swatch" aria-hidden="true"></span> ${t("self-stable")}` }, legend);
    const side = new Side(root, "bx-bicycle");
    el("p", { class: "bx-caption", text: t("To scale: centres of mass of the rear frame and rider (B), the front frame (H) and the whole bicycle (T); the steer axis dash-dotted.") }, root);

    function show() {
      for (const { c, range, number } of Object.values(inputs)) {
        const value = c.get ? c.get(p) : p[c.key];
        range.value = value;
        number.value = +value.toFixed(6);
        if (c.spin) {
          range.disabled = !spin.checked;
          number.disabled = !spin.checked;
        }
      }
    }

    function update() {
      const t0 = performance.now();
      let modes;
      let stable;
      let geo;
      try {
        ({ modes, stable, geometry: geo } = lib.view(p, SPEEDS)); // the bicycle checked once
      } catch (e) {
        error.textContent = t("This bicycle is refused: {message}", { message: e.message });
        error.hidden = false;
        result.textContent = t("No stable range: the bicycle is refused (below); the figures show the last one accepted.");
        result.dataset.vWeave = result.dataset.vCapsize = "";
        root.classList.add("bx-refused");
        return;
      }
      error.hidden = true;
      root.classList.remove("bx-refused");
      re.draw("weave0", SPEEDS, modes.weave.map((pair) => pair[0][0]));
      re.draw("weave1", SPEEDS, modes.weave.map((pair) => pair[1][0]));
      re.draw("capsize", SPEEDS, modes.capsize.map((e) => e[0]));
      re.draw("caster", SPEEDS, modes.caster.map((e) => e[0]));
      re.shade(stable);
      if (im) {
        im.draw("weave0", SPEEDS, modes.weave.map((pair) => Math.abs(pair[0][1])));
        im.draw("weave1", SPEEDS, modes.weave.map((pair) => Math.abs(pair[1][1])));
        im.draw("capsize", SPEEDS, modes.capsize.map((e) => Math.abs(e[1])));
        im.draw("caster", SPEEDS, modes.caster.map((e) => Math.abs(e[1])));
        im.shade(stable);
      }
      const thesis = C.thesis_table_2.find(([mass]) => sameBicycle({ ...BENCHMARK, mB: mass }));
      const printed = thesis
        ? " " + t("The thesis' Table 2 prints {lo} to {hi} m/s for mB = {mass} kg.", { lo: thesis[1].toFixed(2), hi: thesis[2].toFixed(2), mass: thesis[0] })
        : "";
      let text;
      if (stable === null) text = t("Never self-stable: at every speed an eigenvalue has a positive real part.");
      else if (stable[1] === Infinity) text = t("Self-stable from v_weave = {v} m/s at every higher speed (v_capsize = ∞).", { v: fmt(stable[0], 4) });
      else text = t("Self-stable from v_weave = {v} m/s to v_capsize = {w} m/s.", { v: fmt(stable[0], 4), w: fmt(stable[1], 4) });
      const beyond = stable && stable[0] >= V_MAX ? " " + t("(beyond the {v} m/s drawn)", { v: V_MAX }) : "";
      result.textContent = text.replace(/\.$/, `${beyond}.`) + printed;
      result.dataset.vWeave = stable ? stable[0] : "";
      result.dataset.vCapsize = stable ? stable[1] : "";
      const band = stable
        ? "; " + t("shaded: self-stable from {v} to {w} m/s", { v: fmt(stable[0], 2), w: fmt(stable[1], 2) })
        : "; " + t("never self-stable");
      const w5 = modes.weave[Math.round((5 - vFirst) / ((vLast - vFirst) / (vCount - 1)))][0];
      re.desc.textContent = t(
        "Real parts of the weave (red, solid), capsize (blue, dashed) and caster (green, dash-dot) eigenvalues from 0 to 10 m/s{band}. At 5 m/s the weave's real part is {re} 1/s.",
        { band, re: w5[0].toFixed(3) },
      );
      if (im) {
        im.desc.textContent = t(
          "Imaginary parts: the weave's frequency (red); capsize and caster are real{band}. At 5 m/s the weave's frequency is {im} rad/s.",
          { band, im: Math.abs(w5[1]).toFixed(3) },
        );
      }
      side.draw(p, geo);
      root.dataset.updateMs = (performance.now() - t0).toFixed(3);
      root.dataset.updates = String(Number(root.dataset.updates || 0) + 1);
    }

    function sameBicycle(q) {
      return lib.PARAMETER_NAMES.every((n) => q[n] === p[n]);
    }

    function onValue(key, source) {
      const x = parseFloat(source.value);
      if (!Number.isFinite(x)) return;
      const { c, range, number } = inputs[key];
      p = c.set ? c.set(p, x) : { ...p, [key]: x };
      if (c.spin) spinning = { ...spinning, [key]: x };
      if (source === range) number.value = +x.toFixed(6);
      else range.value = x;
      update();
    }

    for (const { c, range, number } of Object.values(inputs)) {
      range.addEventListener("input", () => onValue(c.key, range));
      number.addEventListener("input", () => onValue(c.key, number));
    }
    spin.addEventListener("change", () => {
      p = spin.checked ? { ...p, ...spinning } : { ...p, IRyy: 0, IFyy: 0 };
      show();
      update();
    });
    reset.addEventListener("click", () => {
      p = { ...BENCHMARK };
      spinning = { IRyy: BENCHMARK.IRyy, IFyy: BENCHMARK.IFyy };
      spin.checked = true;
      show();
      update();
    });
    for (const b of presets) {
      b.addEventListener("click", () => {
        p = { ...BENCHMARK, mB: Number(b.dataset.mass) };
        spinning = { IRyy: BENCHMARK.IRyy, IFyy: BENCHMARK.IFyy };
        spin.checked = true;
        show();
        update();
      });
    }
    show();
    update();
    root.explorer = { get p() { return { ...p }; }, update };
  }

  function start() {
    if (!window.bikelib) return;
    document.querySelectorAll("[data-bikelib-explorer]").forEach(setup);
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
