r"""Modes of the uncontrolled bicycle and its motion: eigenvalues named, speeds, shapes.

Everything here builds on :mod:`bikelib.model` (the model's formulas exist
only there) and is batched over speeds.

- :func:`track_modes` labels the four eigenvalues *weave*, *capsize* and
  *caster* by following them continuously across speed, not by sort order.
- :func:`characteristic_speeds` gives, exactly, the speed where the two real
  eigenvalues meet and become the weave oscillation, the weave speed with the
  weave frequency there, and the capsize speed.
- :func:`mode_shapes` gives the eigenvectors (steer/roll amplitude ratio and
  phase), :func:`free_response` the motion after a push.

The self-stable speed range itself is :mod:`bikelib.stable_speeds`.
"""

from __future__ import annotations

import itertools
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from . import model
from .errors import ArgumentError
from .model import (
    characteristic_polynomial,
    eigenvalues,
    eigenvalues_in_chunks,
    speed_matrices,
    state_matrices,
)
from .parameters import BenchmarkParameters
from .stable_speeds import hopf_speeds, normalised_polynomial, stable_speed_range
from .validation import MAX_SAMPLES, MAX_SPEED, as_real_array, as_speeds, short_repr

__all__ = [
    "MODE_LABELS",
    "TrackedModes",
    "track_modes",
    "CharacteristicSpeeds",
    "characteristic_speeds",
    "ModeShapes",
    "mode_shapes",
    "free_response",
]

#: Mode of each column of :attr:`TrackedModes.eigenvalues`.
MODE_LABELS = ("weave", "weave", "capsize", "caster")

_PERMUTATIONS = np.array(list(itertools.permutations(range(4))))  # (24, 4)


class TrackedModes(NamedTuple):
    """Eigenvalues against speed, labelled by mode (see :func:`track_modes`).

    Examples
    --------
    >>> from bikelib import benchmark
    >>> tm = track_modes(benchmark(), np.linspace(0.0, 10.0, 201))
    >>> tm.speeds.shape, tm.eigenvalues.shape
    ((201,), (201, 4))
    >>> MODE_LABELS, tm.eigenvalues[-1].real.round(4)  # at 10 m/s
    (('weave', 'weave', 'capsize', 'caster'), array([ -3.7202,  -3.7202,   0.1611, -24.6246]))
    """

    speeds: np.ndarray
    """The speeds [m/s], shape ``(n,)``."""
    eigenvalues: np.ndarray
    """Complex, shape ``(n, 4)`` [1/s]; columns labelled by :data:`MODE_LABELS`."""

    def mode(self, label: str) -> np.ndarray:
        """The column(s) of one mode: ``(n, 2)`` for weave, ``(n,)`` otherwise.

        Parameters
        ----------
        label
            The mode: ``"weave"``, ``"capsize"`` or ``"caster"`` (:data:`MODE_LABELS`).

        Returns
        -------
        numpy.ndarray
            The mode's eigenvalues [1/s], complex: the weave's pair ``(n, 2)``
            (the oscillatory root with the positive imaginary part first), the
            capsize's or the caster's ``(n,)``.

        Raises
        ------
        ValueError
            If ``label`` is not one of the three modes.

        Examples
        --------
        >>> from bikelib import benchmark
        >>> tm = track_modes(benchmark(), np.linspace(0.0, 10.0, 201))
        >>> tm.mode("weave").shape, tm.mode("caster").shape
        ((201, 2), (201,))
        >>> tm.mode("caster")[-1].real.round(4)  # at 10 m/s
        np.float64(-24.6246)
        >>> tm.mode("wobble")
        Traceback (most recent call last):
        ...
        bikelib.errors.ArgumentError: label = 'wobble': must be one of 'weave', 'capsize', 'caster'
        """
        if label not in MODE_LABELS:
            raise ArgumentError(f"label = {label!r}: must be one of 'weave', 'capsize', 'caster'")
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


def track_modes(p: BenchmarkParameters, speeds: ArrayLike) -> TrackedModes:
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
        memory: about 250 bytes per speed (the result is 64), whatever the
        number of speeds, since the matching runs in chunks of
        :data:`bikelib.model.CHUNK` speeds;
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
    v = as_speeds(speeds, "speeds")
    if v.ndim != 1 or len(v) < 2:
        raise ArgumentError(f"speeds = {speeds!r}: need a 1-D array of at least two speeds")
    if np.any(np.diff(v) <= 0):
        raise ArgumentError(f"speeds = {speeds!r}: speeds must be strictly increasing")
    raw = eigenvalues_in_chunks(p, v, sort=False)  # (n, 4), in LAPACK's arbitrary order
    steps = np.empty((len(v), 4), dtype=np.int8)  # 4 bytes per speed
    steps[0] = np.arange(4)
    for start in range(0, len(v) - 1, model.CHUNK):  # bounded memory: the costs of one chunk
        k = slice(start, min(start + model.CHUNK, len(v) - 1))
        # cost of each permutation between row k and row k+1: (chunk, 24)
        moved = raw[k.start + 1 : k.stop + 1][:, _PERMUTATIONS]  # moved[k, j, i] = raw[k + 1, perm_j[i]]
        cost = np.sum(np.abs(moved - raw[k, None, :]) ** 2, axis=-1)
        steps[k.start + 1 : k.stop + 1] = _PERMUTATIONS[
            np.argmin(cost, axis=-1)
        ]  # slot at k+1 of each slot at k
    slots = _compose_prefix(steps)  # slots[k, i]: raw slot of track i at speed k
    tracks = np.take_along_axis(raw, slots, axis=-1)
    # name the tracks by their behaviour
    oscillation = np.sum(np.abs(tracks.imag), axis=0)
    if np.max(oscillation) > 0:
        weave = np.argsort(oscillation)[-2:]
    else:
        weave = np.argsort(tracks[0].real)[-2:]
    rest = [i for i in range(4) if i not in weave]
    last = tracks[-1].real
    caster, capsize = sorted(rest, key=lambda i: last[i])
    ordered = tracks[:, [weave[0], weave[1], capsize, caster]]
    del tracks
    # within the weave pair: positive imaginary part (or larger real) first
    w0, w1 = ordered[:, 0], ordered[:, 1]
    swap = (w0.imag < w1.imag) | ((w0.imag == w1.imag) & (w0.real < w1.real))
    ordered[swap, :2] = ordered[swap, 1::-1]
    return TrackedModes(v, ordered)


class CharacteristicSpeeds(NamedTuple):
    """The characteristic speeds of a bicycle (see :func:`characteristic_speeds`).

    Examples
    --------
    >>> from bikelib import benchmark
    >>> CharacteristicSpeeds._fields
    ('v_d', 's_d', 'v_weave', 'omega_weave', 'v_capsize')
    >>> cs = characteristic_speeds(benchmark())
    >>> round(cs.s_d, 4), round(cs.v_capsize - cs.v_weave, 4)  # width of the stable range [m/s]
    (3.7829, 1.7319)
    """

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
    (256, (3, 0, 0, 0, 3)),
    (-192, (2, 1, 0, 1, 2)),
    (-128, (2, 0, 2, 0, 2)),
    (144, (2, 0, 1, 2, 1)),
    (-27, (2, 0, 0, 4, 0)),
    (144, (1, 2, 1, 0, 2)),
    (-6, (1, 2, 0, 2, 1)),
    (-80, (1, 1, 2, 1, 1)),
    (18, (1, 1, 1, 3, 0)),
    (16, (1, 0, 4, 0, 1)),
    (-4, (1, 0, 3, 2, 0)),
    (-27, (0, 4, 0, 0, 2)),
    (18, (0, 3, 1, 1, 1)),
    (-4, (0, 3, 0, 3, 0)),
    (-4, (0, 2, 3, 0, 1)),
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
        sk, vj = s**k, v**j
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

    - ``v_d``: the lowest positive speed, up to
      :data:`~bikelib.validation.MAX_SPEED`, where two real eigenvalues meet
      and leave the real axis as the weave oscillation: a root of the
      discriminant of :math:`\det(M s^2 + v C_1 s + g K_0 + v^2 K_2)` as a
      polynomial in v, refined by Newton's method on the pair of equations
      :math:`f(s, v) = 0, \partial f/\partial s = 0`.
    - ``v_weave`` and ``v_capsize`` from
      :func:`bikelib.stable_speeds.stable_speed_range` (Routh-Hurwitz).
    - ``omega_weave``: where the weave becomes stable at the weave speed (a
      Hopf bifurcation, the Hurwitz determinant H3 vanishes), the roots
      :math:`\pm i\omega` of the quartic satisfy :math:`\omega^2 = a_1 / a_3`.
      Where instead the stable range begins with a real root crossing zero
      (the coefficient a0 vanishes), no pair is on the imaginary axis and
      ``omega_weave`` is ``nan``.

    Values that do not exist for the bicycle (or only beyond ``MAX_SPEED``,
    for ``v_d``) are ``nan``.

    Parameters
    ----------
    p
        The bicycle.

    Returns
    -------
    CharacteristicSpeeds
        ``v_d, s_d, v_weave, omega_weave, v_capsize`` as floats [m/s, 1/s,
        m/s, rad/s, m/s], ``nan`` where one does not exist.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> cs = characteristic_speeds(benchmark())
    >>> round(cs.v_d, 6), round(cs.v_weave, 6), round(cs.omega_weave, 6), round(cs.v_capsize, 6)
    (0.684283, 4.292383, 3.435034, 6.024262)
    """
    # scaled by a power of two (exactly: the same roots) so that the discriminant, of degree 6
    # in the coefficients, cannot overflow
    a = normalised_polynomial(characteristic_polynomial(p))
    disc = _discriminant_in_v(a)
    roots = np.polynomial.polynomial.polyroots(np.trim_zeros(disc, "b"))
    real_roots = (np.abs(roots.imag) < 1e-6 * (1 + np.abs(roots))) & (roots.real > 0)
    candidates = np.sort(roots.real[real_roots & (roots.real <= MAX_SPEED)])  # the model's speeds only
    v_d = s_d = np.nan
    candidate_eigenvalues = eigenvalues(p, candidates)  # (n_candidates, 4), one batched call
    for v0, ev in zip(candidates, candidate_eigenvalues):
        real = np.sort(ev.real)
        gaps = np.diff(real)
        i = int(np.argmin(gaps))
        s_new, v_new = _double_root(a, 0.5 * (real[i] + real[i + 1]), float(v0))
        if not (np.isfinite(s_new) and 0 < v_new and v_new * (1 + 1e-6) <= MAX_SPEED):
            continue  # Newton's method left the model's speeds
        before, after = eigenvalues(p, [v_new * (1 - 1e-6), v_new * (1 + 1e-6)])
        n_complex = [int(np.sum(np.abs(e.imag) > 1e-9)) for e in (before, after)]
        if n_complex[1] > n_complex[0]:
            v_d, s_d = v_new, s_new
            break
    rng = stable_speed_range(p)
    v_weave, v_capsize = (rng.v_weave, rng.v_capsize) if rng is not None else (np.nan, np.nan)
    omega = np.nan
    if np.isfinite(v_weave) and np.any(hopf_speeds(a) == v_weave):  # the weave pair is on the axis
        a1 = a[1, 1] * v_weave + a[1, 3] * v_weave**3
        a3 = a[3, 1] * v_weave
        if a1 / a3 > 0:
            omega = float(np.sqrt(a1 / a3))
    return CharacteristicSpeeds(float(v_d), float(s_d), float(v_weave), omega, float(v_capsize))


class ModeShapes(NamedTuple):
    """Eigenvectors of the tracked modes (see :func:`mode_shapes`).

    Examples
    --------
    >>> from bikelib import benchmark
    >>> ms = mode_shapes(benchmark(), np.linspace(0.0, 10.0, 201))
    >>> ms.vectors.shape
    (201, 4, 4)
    >>> ms.vectors[100, :, 0].round(3)  # the weave at 5 m/s
    array([ 1.   +0.j   ,  1.278-0.225j, -0.775+4.465j,  0.016+5.881j])
    """

    modes: TrackedModes
    """The tracked eigenvalues the vectors belong to."""
    vectors: np.ndarray
    """Complex, shape ``(n, 4, 4)``: ``vectors[k, :, i]`` is the eigenvector
    ``(phi, delta, phi_dot, delta_dot)`` of mode column ``i`` at speed ``k``,
    scaled so that its roll component is 1."""

    @property
    def steer_roll_ratio(self) -> np.ndarray:
        """``delta / phi`` of each mode [-], complex, shape ``(n, 4)``.

        Examples
        --------
        >>> from bikelib import benchmark
        >>> ms = mode_shapes(benchmark(), np.linspace(0.0, 10.0, 201))
        >>> ms.steer_roll_ratio[100, :3].round(3)  # weave, weave, capsize at 5 m/s
        array([1.278-0.225j, 1.278+0.225j, 0.428-0.j   ])
        """
        return self.vectors[:, 1, :]

    @property
    def amplitude_ratio(self) -> np.ndarray:
        """``|delta| / |phi|`` of each mode [-], shape ``(n, 4)``.

        Examples
        --------
        >>> from bikelib import benchmark
        >>> ms = mode_shapes(benchmark(), np.linspace(0.0, 10.0, 201))
        >>> ms.amplitude_ratio[100].round(3).tolist()  # weave, weave, capsize, caster at 5 m/s
        [1.298, 1.298, 0.428, 437.717]
        """
        return np.abs(self.steer_roll_ratio)

    @property
    def phase_deg(self) -> np.ndarray:
        """Phase of the steer relative to the roll [deg], in (-180, 180].

        Shape ``(n, 4)``. For an oscillation (the weave's pair) it is positive
        where the steer leads the roll in the column with the positive
        imaginary part; its conjugate column has the opposite sign.

        Examples
        --------
        >>> from bikelib import benchmark
        >>> ms = mode_shapes(benchmark(), np.linspace(0.0, 10.0, 201))
        >>> ms.phase_deg[100, :2].round(1)  # the weave at 5 m/s; first column: steer lags by 10 deg
        array([-10.,  10.])
        """
        return np.degrees(np.angle(self.steer_roll_ratio))


def mode_shapes(p: BenchmarkParameters, speeds: ArrayLike) -> ModeShapes:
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

    Returns
    -------
    ModeShapes
        The tracked modes and their eigenvectors, roll component 1.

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


#: How many times :func:`free_response` exponentiates at once (about 20 MB of work arrays).
_TIMES_AT_ONCE = 50_000
#: Block length of the recurrence on an even grid: x[j B + i] = E^i (E^B)^j x0.
_BLOCK = 1024


def _propagate(A: np.ndarray, x0: np.ndarray, times: np.ndarray) -> np.ndarray:
    """``expm(A t) x0`` at each time, in bounded memory.

    On an even grid from 0 (``np.linspace(0, T, n)``, the usual case) one exponential
    ``E = expm(A dt)`` is raised to powers in blocks, ``x[j B + i] = E^i (E^B)^j x0``: a
    million times take well under a second. Any other grid is exponentiated time by time, in
    chunks.
    """
    from scipy.linalg import expm

    n = times.size
    step = np.diff(times)
    if n > _BLOCK and times[0] == 0.0 and np.ptp(step) <= 64 * np.finfo(float).eps * abs(times[-1]):
        dt = (times[-1] - times[0]) / (n - 1)
        powers = np.empty((_BLOCK, 4, 4))
        powers[0] = np.eye(4)
        E = expm(A * dt)
        for i in range(1, _BLOCK):
            powers[i] = powers[i - 1] @ E
        jump = powers[-1] @ E  # E^B
        bases = np.empty((-(-n // _BLOCK), 4))
        bases[0] = x0
        for j in range(1, bases.shape[0]):
            bases[j] = jump @ bases[j - 1]
        return np.einsum("bik,jk->jbi", powers, bases).reshape(-1, 4)[:n]
    x = np.empty((n, 4))
    for start in range(0, n, _TIMES_AT_ONCE):
        chunk = times[start : start + _TIMES_AT_ONCE]
        x[start : start + chunk.size] = expm(A * chunk[:, None, None]) @ x0
    return x


def free_response(p: BenchmarkParameters, v: float, x0: ArrayLike, t: ArrayLike) -> np.ndarray:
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
        Times [s], 1-D, finite, at most :data:`bikelib.validation.MAX_SAMPLES`. An even grid
        from 0 of more than 1024 times (``np.linspace(0, T, n)``) is computed from one
        exponential raised to powers: a million times in a fraction of a second, equal to the
        exponential at each time to about 1e-10 relative.

    Returns
    -------
    numpy.ndarray
        States, shape ``(len(t), 4)``, from one batched matrix exponential.

    Raises
    ------
    ValueError
        If an argument is not finite or has the wrong shape, or the motion
        overflows the floating-point range (an unstable mode over a long
        time): the message names ``t`` and the first time that overflows.
    TypeError
        If an argument is not real numbers.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> x = free_response(benchmark(), 5.0, [0, 0, 0.5, 0], [0.0, 10.0])
    >>> x[0].tolist(), bool(np.abs(x[-1]).max() < 0.05)
    ([0.0, 0.0, 0.5, 0.0], True)
    """

    speed = as_speeds(v, "v")
    if speed.ndim != 0:
        raise ArgumentError(f"v = {short_repr(v)}: free_response takes one speed (a scalar) [m/s]")
    state = as_real_array(x0, "x0", finite=False)
    if state.shape != (4,) or not np.all(np.isfinite(state)):
        raise ArgumentError(
            f"x0 = {short_repr(x0)}: must be 4 finite numbers (phi, delta, phi_dot, delta_dot)"
        )
    times = as_real_array(t, "t")
    if times.ndim != 1:
        raise ArgumentError(f"t has shape {times.shape}: times must be a finite 1-D array [s]")
    if times.size > MAX_SAMPLES:
        raise ArgumentError(f"t has {times.size} times: at most MAX_SAMPLES = {MAX_SAMPLES} per response")
    A, _ = state_matrices(p, speed)
    with np.errstate(over="ignore", invalid="ignore"):  # refused below, by name
        x = _propagate(A, state, times)
    bad = ~np.all(np.isfinite(x), axis=-1)
    if np.any(bad):
        k = int(np.argmax(bad))
        rate = float(np.max(np.abs(np.linalg.eigvals(A))))
        raise ArgumentError(
            f"t = {short_repr(t)}: the free response overflows the floating-point range at t = {times[k]:g} s "
            f"(e^(A t) with |A t| up to {rate * abs(times[k]):.3g}: the bicycle's eigenvalues reach "
            f"{rate:.3g} 1/s in modulus); take shorter times"
        )
    return x
