r"""Self-stability of the uncontrolled bicycle: modes, characteristic speeds, sweeps.

Everything here builds on :mod:`bikelib.model` (the model's formulas exist
only there) and is batched: over speeds, and over bicycles whose parameters
are NumPy arrays (see :func:`vary`).

- :func:`track_modes` labels the four eigenvalues *weave*, *capsize* and
  *caster* by following them continuously across speed, not by sort order.
- :func:`characteristic_speeds` gives, exactly, the speed where the two real
  eigenvalues meet and become the weave oscillation, the weave speed with the
  weave frequency there, and the capsize speed.
- :func:`mode_shapes` gives the eigenvectors (steer/roll amplitude ratio and
  phase), :func:`free_response` the motion after a push.
- :func:`stable_range_batch`, :func:`stable_range_sweep` and
  :func:`stability_map` show how the self-stable range moves with design.
"""

from __future__ import annotations

import itertools
import types
from typing import Any, NamedTuple

import numpy as np

from .model import (
    _speeds,
    characteristic_polynomial,
    eigenvalues,
    hurwitz_polynomials,
    speed_matrices,
    stable_speed_range,
    state_matrices,
)
from .parameters import PARAMETER_NAMES, BenchmarkParameters

__all__ = [
    "MODE_LABELS",
    "vary",
    "TrackedModes",
    "track_modes",
    "CharacteristicSpeeds",
    "characteristic_speeds",
    "ModeShapes",
    "mode_shapes",
    "free_response",
    "stable_range_batch",
    "stable_range_sweep",
    "stability_map",
    "explorer_state",
]

#: Mode of each column of :attr:`TrackedModes.eigenvalues`.
MODE_LABELS = ("weave", "weave", "capsize", "caster")

_PERMUTATIONS = np.array(list(itertools.permutations(range(4))))  # (24, 4)


def vary(p: BenchmarkParameters, **values: Any) -> types.SimpleNamespace:
    """A batch of bicycles: ``p`` with some parameters replaced by arrays.

    The result has the 26 parameter attributes and can be passed to every
    batched function (:func:`bikelib.model.canonical_matrices`,
    :func:`bikelib.model.state_matrices`, :func:`stable_range_batch`, ...).
    The arrays must broadcast together; they are not validated physically
    element by element, only for being finite parameters of the model.

    Parameters
    ----------
    p
        The bicycle the others are variations of.
    **values
        Parameter name to array of values, in the parameter's unit
        (e.g. ``mB`` [kg], ``c`` [m], ``lam`` [rad]).

    Examples
    --------
    >>> from bikelib import benchmark
    >>> batch = vary(benchmark(), mB=[50.0, 85.0, 180.0])
    >>> batch.mB.tolist(), batch.w
    ([50.0, 85.0, 180.0], 1.02)
    >>> vary(benchmark(), mb=[1.0])
    Traceback (most recent call last):
    ...
    ValueError: mb: not a benchmark parameter; expected one of w, c, lam, g, rR, mR, IRxx, IRyy, xB, zB, mB, IBxx, IByy, IBzz, IBxz, xH, zH, mH, IHxx, IHyy, IHzz, IHxz, rF, mF, IFxx, IFyy
    """
    fields = p.to_dict()
    for name, value in values.items():
        if name not in fields:
            raise ValueError(
                f"{name}: not a benchmark parameter; expected one of {', '.join(PARAMETER_NAMES)}"
            )
        arr = np.asarray(value, dtype=float)
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} = {value!r}: parameter values must be finite")
        if name == "g":
            raise ValueError("g: gravity cannot be varied in a batch (it must stay a scalar)")
        fields[name] = arr
    return types.SimpleNamespace(**fields)


class TrackedModes(NamedTuple):
    """Eigenvalues against speed, labelled by mode (see :func:`track_modes`)."""

    speeds: np.ndarray
    """The speeds [m/s], shape ``(n,)``."""
    eigenvalues: np.ndarray
    """Complex, shape ``(n, 4)`` [1/s]; columns labelled by :data:`MODE_LABELS`."""

    def mode(self, label: str) -> np.ndarray:
        """The column(s) of one mode: ``(n, 2)`` for weave, ``(n,)`` otherwise."""
        if label not in MODE_LABELS:
            raise ValueError(f"label = {label!r}: must be one of 'weave', 'capsize', 'caster'")
        cols = [i for i, name in enumerate(MODE_LABELS) if name == label]
        return self.eigenvalues[:, cols[0]] if len(cols) == 1 else self.eigenvalues[:, cols]


def _compose_prefix(steps: np.ndarray) -> np.ndarray:
    """Cumulative composition of permutations, C[k] = S[k] o ... o S[0].

    A Hillis-Steele scan: log2(n) batched steps, no loop over the n rows.
    """
    out = steps.copy()
    shift = 1
    while shift < len(out):
        out[shift:] = np.take_along_axis(out[shift:], out[:-shift], axis=-1)
        shift *= 2
    return out


def track_modes(p: Any, speeds: Any) -> TrackedModes:
    """The four eigenvalues against speed, each followed continuously and named.

    Between consecutive speeds the eigenvalues are matched by the permutation
    (of the 24) that moves them least; the permutations are composed into
    tracks. The tracks are then named by what the modes *do*, not by their
    order: the two tracks that form a complex pair (the oscillation) are the
    **weave**; of the other two, the one with the smaller real part at the
    highest speed (it goes to minus infinity with speed) is the **caster**,
    the other the **capsize**. If no pair is ever complex (only very low
    speeds), the weave is the pair with the largest real parts at the lowest
    speed (at rest the weave's two real roots are the positive ones).

    Parameters
    ----------
    p
        The bicycle.
    speeds
        Strictly increasing speeds [m/s], 1-D, at least two, fine enough that
        an eigenvalue moves less between neighbours than the distance to the
        other modes (0.05 m/s is ample for the bicycles of the book).

    Returns
    -------
    TrackedModes
        Columns ``weave, weave, capsize, caster`` (:data:`MODE_LABELS`);
        where the weave is oscillatory its first column has the positive
        imaginary part.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> tm = track_modes(benchmark(), np.linspace(0.0, 10.0, 201))
    >>> tm.eigenvalues[0].real.round(4)
    array([ 5.5309,  3.1316, -3.1316, -5.5309])
    >>> tm.mode("capsize")[::100].real.round(4)
    array([-3.1316, -0.3229,  0.1611])
    >>> tm.mode("weave")[100].round(4)
    array([-0.7753+4.4649j, -0.7753-4.4649j])
    """
    v = _speeds(speeds)
    if v.ndim != 1 or len(v) < 2:
        raise ValueError(f"speeds = {speeds!r}: need a 1-D array of at least two speeds")
    if np.any(np.diff(v) <= 0):
        raise ValueError(f"speeds = {speeds!r}: speeds must be strictly increasing")
    A, _ = state_matrices(p, v)
    raw = np.linalg.eigvals(A)  # (n, 4), in LAPACK's arbitrary order
    # cost of each permutation between row k and row k+1: (n-1, 24)
    moved = raw[1:][:, _PERMUTATIONS]  # moved[k, j, i] = raw[k + 1, perm_j[i]]
    cost = np.sum(np.abs(moved - raw[:-1, None, :]) ** 2, axis=-1)
    best = _PERMUTATIONS[np.argmin(cost, axis=-1)]  # slot at k+1 of each slot at k
    steps = np.vstack([np.arange(4), best])
    slots = _compose_prefix(steps)  # slots[k, i]: raw slot of track i at speed k
    tracks = np.take_along_axis(raw, slots, axis=-1)
    # name the tracks by their behaviour
    oscillation = np.sum(np.abs(tracks.imag), axis=0)
    if np.max(oscillation) > 0:
        weave = np.argsort(oscillation)[-2:]
    else:
        weave = np.argsort(tracks[0].real)[-2:]
    rest = [i for i in range(4) if i not in weave]
    caster, capsize = sorted(rest, key=lambda i: tracks[-1, i].real)
    w = tracks[:, weave]
    # within the weave pair: positive imaginary part (or larger real) first
    swap = (w[:, 0].imag < w[:, 1].imag) | ((w[:, 0].imag == w[:, 1].imag) & (w[:, 0].real < w[:, 1].real))
    w = np.where(swap[:, None], w[:, ::-1], w)
    ordered = np.column_stack([w, tracks[:, capsize], tracks[:, caster]])
    return TrackedModes(v, ordered)


class CharacteristicSpeeds(NamedTuple):
    """The characteristic speeds of a bicycle (see :func:`characteristic_speeds`)."""

    v_d: float
    """Speed [m/s] where the two real eigenvalues meet and become the weave oscillation."""
    s_d: float
    """The double eigenvalue [1/s] at ``v_d``."""
    v_weave: float
    """Weave speed [m/s], where the weave becomes stable (a Hopf bifurcation)."""
    omega_weave: float
    """Weave angular frequency [rad/s] at the weave speed."""
    v_capsize: float
    """Capsize speed [m/s], where the capsize mode becomes unstable."""


# The discriminant of a4 s^4 + a3 s^3 + a2 s^2 + a1 s + a0 as a sum of
# monomials: (coefficient, (power of a4, a3, a2, a1, a0)).
_DISCRIMINANT_TERMS = (
    (256, (3, 0, 0, 0, 3)), (-192, (2, 1, 0, 1, 2)), (-128, (2, 0, 2, 0, 2)),
    (144, (2, 0, 1, 2, 1)), (-27, (2, 0, 0, 4, 0)), (144, (1, 2, 1, 0, 2)),
    (-6, (1, 2, 0, 2, 1)), (-80, (1, 1, 2, 1, 1)), (18, (1, 1, 1, 3, 0)),
    (16, (1, 0, 4, 0, 1)), (-4, (1, 0, 3, 2, 0)), (-27, (0, 4, 0, 0, 2)),
    (18, (0, 3, 1, 1, 1)), (-4, (0, 3, 0, 3, 0)), (-4, (0, 2, 3, 0, 1)),
    (1, (0, 2, 2, 2, 0)),
)


def _discriminant_in_v(a: np.ndarray) -> np.ndarray:
    """Ascending coefficients in v of the discriminant of the quartic in s."""
    from numpy.polynomial import polynomial as P

    coeffs = [a[4], a[3], a[2], a[1], a[0]]  # each: ascending polynomial in v
    total = np.zeros(1)
    for factor, powers in _DISCRIMINANT_TERMS:
        term = np.array([float(factor)])
        for c, k in zip(coeffs, powers):
            for _ in range(k):
                term = P.polymul(term, c)
        total = P.polyadd(total, term)
    return total


def _double_root(a: np.ndarray, s: float, v: float) -> tuple[float, float]:
    """Newton on f = 0, df/ds = 0 in (s, v): a double root to machine precision."""
    k = np.arange(5)[:, None]
    j = np.arange(5)[None, :]
    for _ in range(30):
        sk, vj = s ** k, v ** j
        sk1 = np.where(k >= 1, s ** np.maximum(k - 1, 0), 0.0)
        sk2 = np.where(k >= 2, s ** np.maximum(k - 2, 0), 0.0)
        vj1 = np.where(j >= 1, v ** np.maximum(j - 1, 0), 0.0)
        f = np.sum(a * sk * vj)
        fs = np.sum(a * k * sk1 * vj)
        fv = np.sum(a * j * sk * vj1)
        fss = np.sum(a * k * (k - 1) * sk2 * vj)
        fsv = np.sum(a * k * j * sk1 * vj1)
        det = fs * fsv - fv * fss
        if det == 0:
            break
        ds = (f * fsv - fv * fs) / det
        dv = (fs * fs - f * fss) / det
        s, v = s - ds, v - dv
        if abs(ds) <= 4e-16 * max(1.0, abs(s)) and abs(dv) <= 4e-16 * max(1.0, abs(v)):
            break
    return float(s), float(v)


def characteristic_speeds(p: BenchmarkParameters) -> CharacteristicSpeeds:
    r"""The characteristic speeds, each exact (roots refined, never read off a grid).

    - ``v_d``: the lowest positive speed where two real eigenvalues meet and
      leave the real axis as the weave oscillation: a root of the
      discriminant of :math:`\det(M s^2 + v C_1 s + g K_0 + v^2 K_2)` as a
      polynomial in v, refined by Newton's method on the pair of equations
      :math:`f(s, v) = 0, \partial f/\partial s = 0`.
    - ``v_weave`` and ``v_capsize`` from
      :func:`bikelib.model.stable_speed_range` (Routh-Hurwitz).
    - ``omega_weave``: at the weave speed the roots :math:`\pm i\omega` of the
      quartic satisfy :math:`\omega^2 = a_1 / a_3`.

    Values that do not exist for the bicycle are ``nan``.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> cs = characteristic_speeds(benchmark())
    >>> round(cs.v_d, 6), round(cs.v_weave, 6), round(cs.omega_weave, 6), round(cs.v_capsize, 6)
    (0.684283, 4.292383, 3.435034, 6.024262)
    """
    a = characteristic_polynomial(p)
    disc = _discriminant_in_v(a)
    roots = np.polynomial.polynomial.polyroots(np.trim_zeros(disc, "b"))
    candidates = np.sort(roots.real[(np.abs(roots.imag) < 1e-6 * (1 + np.abs(roots))) & (roots.real > 0)])
    v_d = s_d = np.nan
    candidate_eigenvalues = eigenvalues(p, candidates)  # (n_candidates, 4), one batched call
    for v0, ev in zip(candidates, candidate_eigenvalues):
        real = np.sort(ev.real)
        gaps = np.diff(real)
        i = int(np.argmin(gaps))
        s_new, v_new = _double_root(a, 0.5 * (real[i] + real[i + 1]), float(v0))
        before, after = eigenvalues(p, [v_new * (1 - 1e-6), v_new * (1 + 1e-6)])
        n_complex = [int(np.sum(np.abs(e.imag) > 1e-9)) for e in (before, after)]
        if n_complex[1] > n_complex[0]:
            v_d, s_d = v_new, s_new
            break
    rng = stable_speed_range(p)
    v_weave, v_capsize = (rng.v_weave, rng.v_capsize) if rng is not None else (np.nan, np.nan)
    omega = np.nan
    if np.isfinite(v_weave):
        a1 = a[1, 1] * v_weave + a[1, 3] * v_weave**3
        a3 = a[3, 1] * v_weave
        omega = float(np.sqrt(a1 / a3))
    return CharacteristicSpeeds(float(v_d), float(s_d), float(v_weave), omega, float(v_capsize))


class ModeShapes(NamedTuple):
    """Eigenvectors of the tracked modes (see :func:`mode_shapes`)."""

    modes: TrackedModes
    """The tracked eigenvalues the vectors belong to."""
    vectors: np.ndarray
    """Complex, shape ``(n, 4, 4)``: ``vectors[k, :, i]`` is the eigenvector
    ``(phi, delta, phi_dot, delta_dot)`` of mode column ``i`` at speed ``k``,
    scaled so that its roll component is 1."""

    @property
    def steer_roll_ratio(self) -> np.ndarray:
        """``delta / phi`` of each mode [-], complex, shape ``(n, 4)``."""
        return self.vectors[:, 1, :]

    @property
    def amplitude_ratio(self) -> np.ndarray:
        """``|delta| / |phi|`` of each mode [-], shape ``(n, 4)``."""
        return np.abs(self.steer_roll_ratio)

    @property
    def phase_deg(self) -> np.ndarray:
        """Phase of the steer relative to the roll [deg], in (-180, 180]."""
        return np.degrees(np.angle(self.steer_roll_ratio))


def mode_shapes(p: BenchmarkParameters, speeds: Any) -> ModeShapes:
    r"""Eigenvectors of weave, capsize and caster against speed, in closed form.

    For an eigenvalue s the amplitudes solve
    :math:`(M s^2 + v C_1 s + g K_0 + v^2 K_2)(\phi, \delta)^T = 0`, so with
    :math:`\phi = 1` the steer is :math:`\delta = -R_{\phi\phi}/R_{\phi\delta}`
    from the row of the 2x2 matrix :math:`R` with the larger pivot; the rates
    are :math:`s\phi, s\delta`. The ratio's modulus is the steer/roll
    amplitude ratio, its argument the phase by which the steer leads the roll.

    Parameters
    ----------
    p
        The bicycle.
    speeds
        Strictly increasing speeds [m/s] (as for :func:`track_modes`).

    Examples
    --------
    >>> from bikelib import benchmark
    >>> ms = mode_shapes(benchmark(), np.linspace(0.0, 10.0, 201))
    >>> float(ms.modes.speeds[100])
    5.0
    >>> ms.amplitude_ratio[100, [0, 2]].round(3), round(float(ms.phase_deg[100, 0]), 1)
    (array([1.298, 0.428]), -10.0)
    """
    tm = track_modes(p, speeds)
    s = tm.eigenvalues  # (n, 4)
    M, C, K = speed_matrices(p, tm.speeds)  # C, K: (n, 2, 2)
    ss = s[..., None, None]
    R = M * ss**2 + C[:, None] * ss + K[:, None]
    # R: (n, 4, 2, 2); pick per mode the row with the larger |R[row, 1]|
    use_row1 = np.abs(R[..., 1, 1]) > np.abs(R[..., 0, 1])
    num = np.where(use_row1, R[..., 1, 0], R[..., 0, 0])
    den = np.where(use_row1, R[..., 1, 1], R[..., 0, 1])
    delta = -num / den
    vectors = np.stack([np.ones_like(delta), delta, s, s * delta], axis=1)
    return ModeShapes(tm, vectors)


def free_response(p: BenchmarkParameters, v: float, x0: Any, t: Any) -> np.ndarray:
    r"""The motion of the uncontrolled bicycle from an initial state: :math:`x(t) = e^{At} x_0`.

    Parameters
    ----------
    p
        The bicycle.
    v
        Forward speed [m/s], one scalar.
    x0
        Initial state ``(phi, delta, phi_dot, delta_dot)`` [rad, rad, rad/s,
        rad/s]; a small lateral push is an initial roll rate.
    t
        Times [s], 1-D, finite.

    Returns
    -------
    numpy.ndarray
        States, shape ``(len(t), 4)``, from one batched matrix exponential.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> x = free_response(benchmark(), 5.0, [0, 0, 0.5, 0], [0.0, 10.0])
    >>> x[0].tolist(), bool(np.abs(x[-1]).max() < 0.05)
    ([0.0, 0.0, 0.5, 0.0], True)
    """
    from scipy.linalg import expm

    if np.ndim(v) != 0 or not np.isfinite(v):
        raise ValueError(f"v = {v!r}: free_response takes one finite speed")
    x0 = np.asarray(x0, dtype=float)
    if x0.shape != (4,) or not np.all(np.isfinite(x0)):
        raise ValueError(f"x0 = {x0!r}: must be 4 finite numbers (phi, delta, phi_dot, delta_dot)")
    times = np.asarray(t, dtype=float)
    if times.ndim != 1 or not np.all(np.isfinite(times)):
        raise ValueError(f"t = {t!r}: times must be a finite 1-D array")
    A, _ = state_matrices(p, v)
    return expm(A * times[:, None, None]) @ x0


def _quadratic_roots(c0: np.ndarray, c1: np.ndarray, c2: np.ndarray) -> np.ndarray:
    """Real roots of c0 + c1 u + c2 u^2 (elementwise), nan where none; shape (..., 2).

    Uses the cancellation-free form; a zero c2 gives the linear root.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = c1**2 - 4 * c2 * c0
        root = np.sqrt(np.where(disc >= 0, disc, np.nan))
        q = -0.5 * (c1 + np.where(c1 >= 0, root, -root))
        r1 = np.where(c2 != 0, q / c2, np.nan)
        r2 = c0 / q
    return np.stack([r1, r2], axis=-1)


def stable_range_batch(pb: Any) -> tuple[np.ndarray, np.ndarray]:
    """The lowest self-stable speed range of many bicycles at once [m/s].

    The same exact Routh-Hurwitz criterion as
    :func:`bikelib.model.stable_speed_range`, batched: with u = v^2 the
    conditions are at most quadratic in u, so their roots are computed in
    closed form for every bicycle at once.

    Parameters
    ----------
    pb
        A bicycle or a batch of bicycles (:func:`vary`) of shape ``S``.

    Returns
    -------
    v_weave, v_capsize : numpy.ndarray
        Arrays of shape ``S``; ``nan`` where the bicycle is never
        self-stable, ``v_capsize = inf`` where it stays stable.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> vw, vc = stable_range_batch(vary(benchmark(), mB=[50.0, 85.0, 180.0]))
    >>> vw.round(4), vc.round(4)
    (array([3.7196, 4.2924, 5.5384]), array([5.0611, 6.0243, 8.0905]))
    """
    h = hurwitz_polynomials(pb)  # rows b3, a2, b1, a0, H3/v^2 in u = v^2
    b3 = h[..., 0, 0]
    polys = [tuple(np.moveaxis(h[..., k, :], -1, 0)) for k in range(1, 5)]
    roots = np.concatenate([_quadratic_roots(*c) for c in polys], axis=-1)  # (..., 8) in u
    v_roots = np.sqrt(np.where(roots > 0, roots, np.nan))
    edges = np.sort(np.concatenate([np.zeros(b3.shape + (1,)), v_roots], axis=-1), axis=-1)
    edges = np.where(np.isnan(edges), np.inf, edges)  # nan sorts last: unused edges
    upper = np.concatenate([edges[..., 1:], np.full(b3.shape + (1,), np.inf)], axis=-1)
    probe = np.where(np.isinf(upper), 2 * edges + 1.0, 0.5 * (edges + upper))
    u = np.where(np.isfinite(probe), probe, 0.0) ** 2
    stable = np.isfinite(edges) & (upper > edges) & (b3[..., None] > 0)  # a4 = det M > 0
    for c0, c1, c2 in polys:
        stable &= (c0[..., None] + c1[..., None] * u + c2[..., None] * u**2) > 0
    first = np.argmax(stable, axis=-1)
    has = np.any(stable, axis=-1)
    v_weave = np.take_along_axis(edges, first[..., None], axis=-1)[..., 0]
    # the range ends at the first unstable interval after the first stable one
    index = np.arange(edges.shape[-1])
    ends = ~stable & (index > first[..., None])
    last = np.where(np.any(ends, axis=-1), np.argmax(ends, axis=-1), edges.shape[-1])
    end_edges = np.concatenate([edges, np.full(b3.shape + (1,), np.inf)], axis=-1)
    v_capsize = np.take_along_axis(end_edges, last[..., None], axis=-1)[..., 0]
    return np.where(has, v_weave, np.nan), np.where(has, v_capsize, np.nan)


def stable_range_sweep(p: BenchmarkParameters, name: str, values: Any) -> tuple[np.ndarray, np.ndarray]:
    """The self-stable range as a function of one parameter, in one batched call.

    Parameters
    ----------
    p
        The bicycle whose parameter ``name`` is varied.
    name
        A parameter name, e.g. ``"mB"``, ``"c"``, ``"lam"``, ``"w"``.
    values
        The values of the parameter, in its unit, 1-D.

    Returns
    -------
    v_weave, v_capsize : numpy.ndarray
        Bounds [m/s] for each value (``nan`` where never stable).

    Examples
    --------
    >>> from bikelib import benchmark
    >>> vw, vc = stable_range_sweep(benchmark(), "c", [0.06, 0.08, 0.1])
    >>> vc.round(4)
    array([5.4243, 6.0243, 6.5842])
    """
    values = np.asarray(values, dtype=float)
    if values.ndim != 1:
        raise ValueError(f"values has shape {values.shape}: must be 1-D")
    return stable_range_batch(vary(p, **{name: values}))


def stability_map(p: BenchmarkParameters, speeds: Any, name: str, values: Any) -> np.ndarray:
    """The largest real part of the eigenvalues over speed times one parameter [1/s].

    Negative means self-stable. One batched eigenvalue computation of
    ``len(values) * len(speeds)`` state matrices.

    Returns
    -------
    numpy.ndarray
        Shape ``(len(values), len(speeds))``.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> m = stability_map(benchmark(), [3.0, 5.0, 7.0], "mB", [85.0])
    >>> (m < 0).tolist()
    [[False, True, False]]
    """
    values = np.asarray(values, dtype=float)
    if values.ndim != 1:
        raise ValueError(f"values has shape {values.shape}: must be 1-D")
    A, _ = state_matrices(vary(p, **{name: values[:, None]}), speeds)
    return np.linalg.eigvals(A).real.max(axis=-1)


def explorer_state(p: BenchmarkParameters, speeds: Any) -> tuple[TrackedModes, Any]:
    """What the interactive explorer shows for one bicycle: tracked modes and stable range.

    Returns
    -------
    (TrackedModes, StableSpeedRange or None)

    Examples
    --------
    >>> from bikelib import benchmark
    >>> tm, rng = explorer_state(benchmark().replace(mB=50.0), np.linspace(0, 10, 201))
    >>> round(rng.v_weave, 4), tm.eigenvalues.shape
    (3.7196, (201, 4))
    """
    return track_modes(p, speeds), stable_speed_range(p)
