"""Validators of the arguments that enter bikelib's public functions.

A bad value is refused where it enters, with a :class:`ValueError` (or a
:class:`TypeError` for a wrong kind of object) that names the argument, its
value and the rule. Modules call these instead of checking by themselves,
so each rule is written once. The physical rules of a bicycle live with the
parameters (:func:`bikelib.parameters.check_physical`).
"""

from __future__ import annotations

import math
import reprlib
from collections.abc import Mapping
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike

from .errors import ArgumentError, ArgumentTypeError, ModelRangeError

__all__ = [
    "MAX_SPEED",
    "MAX_SAMPLES",
    "MAX_BATCH",
    "as_speeds",
    "check_batch_size",
    "as_real_array",
    "as_real_scalar",
    "as_times",
    "check_speed_range",
    "check_model_range",
    "in_whole_batch",
    "HasParameters",
    "short_repr",
]

#: The largest forward speed [m/s] the functions accept. The linear model's
#: matrices grow like v^2; past this speed round-off in the largest entries
#: swamps the smallest eigenvalue (the capsize mode), so results would be
#: wrong without warning. No bicycle comes near it.
MAX_SPEED = 1000.0

#: The largest number of times [-] a simulation returns. A time series of
#: the nonlinear model takes 88 bytes a time, so at most 88 MB; a longer
#: (or finer) run would fill the memory before it could answer.
MAX_SAMPLES = 1_000_000

#: The largest batch [-] that a batched function computes in one call, in
#: bicycles times speeds. Computed in chunks, such a batch needs its result (64 bytes
#: an element for the eigenvalues, so at most 640 MB) and about 60 MB more,
#: and takes about a minute on one core; a larger one is refused up front.
MAX_BATCH = 10_000_000


def as_real_array(value: object, name: str, *, finite: bool = True) -> np.ndarray:
    """``value`` as a float array, refused unless it holds finite real numbers.

    Booleans are not numbers here (``True`` is refused, alone or in a list),
    nor are strings, complex numbers, ``None`` or ragged nestings.

    Parameters
    ----------
    value
        A number or an array-like of numbers.
    name
        The argument's name, for the message.
    finite
        Keyword only: refuse ``nan`` and ``inf`` (the default); ``False``
        leaves them to a caller that words its own rule.

    Returns
    -------
    numpy.ndarray
        The values as floats, of the shape of ``value`` (a float array is
        returned as it is, not copied).

    Raises
    ------
    TypeError
        If ``value`` holds anything but real numbers (a bool, a string, ...).
    ValueError
        If ``value`` is a ragged nesting, or (with ``finite``) holds ``nan``
        or ``inf``.

    Examples
    --------
    >>> as_real_array([1, 2.5], "t").tolist()
    [1.0, 2.5]
    >>> as_real_array("5", "v")
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentTypeError: v = '5': must be real numbers, not str
    >>> as_real_array([0.0, float("nan")], "v")
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: v = [0.0, nan]: must be finite
    >>> as_real_array([1.02, True], "w")
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentTypeError: w = [1.02, True]: must be real numbers, not bool
    """
    try:
        raw = np.asarray(value)
    except ValueError:  # a ragged nesting of sequences
        raise ArgumentError(
            f"{name} = {short_repr(value)}: must be a number or a rectangular array of numbers"
        ) from None
    kind = raw.dtype.kind
    if kind == "b" or _holds_bool(value):
        raise ArgumentTypeError(f"{name} = {short_repr(value)}: must be real numbers, not bool")
    if kind not in "iuf":
        raise ArgumentTypeError(
            f"{name} = {short_repr(value)}: must be real numbers, not {type(value).__name__}"
        )
    arr = raw.astype(float, copy=False)  # a list is read once
    if finite and not np.all(np.isfinite(arr)):
        raise ArgumentError(f"{name} = {short_repr(value)}: must be finite")
    return arr


def as_speeds(v: ArrayLike, name: str = "v") -> np.ndarray:
    """Forward speeds [m/s]: a finite real scalar or 1-D array, each within ``MAX_SPEED``.

    Parameters
    ----------
    v
        The speed or speeds [m/s].
    name
        The argument's name, for the message.

    Returns
    -------
    numpy.ndarray
        The speeds as floats, shape ``()`` or ``(n,)`` [m/s].

    Raises
    ------
    TypeError
        If ``v`` holds anything but real numbers.
    ValueError
        If a speed is not finite or exceeds :data:`MAX_SPEED` in magnitude,
        or ``v`` has more than one dimension.

    Examples
    --------
    >>> as_speeds(5).tolist(), as_speeds([0, 1]).tolist()
    (5.0, [0.0, 1.0])
    >>> as_speeds([[1.0]])
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: v has shape (1, 1): must be a scalar or a 1-D array of speeds [m/s]
    """
    arr = as_real_array(v, name)
    if arr.ndim > 1:
        raise ArgumentError(f"{name} has shape {arr.shape}: must be a scalar or a 1-D array of speeds [m/s]")
    check_batch_size(arr.shape, name, "speeds")
    if arr.size and np.max(np.abs(arr)) > MAX_SPEED:
        raise ArgumentError(
            f"{name} = {short_repr(v)}: speeds must lie within +-{MAX_SPEED:g} m/s "
            "(beyond it round-off swamps the model's smallest eigenvalue)"
        )
    return arr


def check_batch_size(shape: tuple[int, ...], name: str, what: str = "bicycles and speeds") -> int:
    """The number of elements of a batch of ``shape``, refused above :data:`MAX_BATCH`.

    Parameters
    ----------
    shape
        The batch's shape (for bicycles and speeds, their broadcast shape).
    name
        The argument (or arguments) that set it, for the message.
    what
        What the elements are, for the message.

    Returns
    -------
    int
        The number of elements.

    Raises
    ------
    ValueError
        If there are more than :data:`MAX_BATCH`, before anything is computed.

    Examples
    --------
    >>> check_batch_size((1000, 50), "speeds")
    50000
    >>> check_batch_size((10**5, 10**3), "p, speeds")
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: p, speeds: a batch of shape (100000, 1000), 100,000,000 bicycles and speeds: at most MAX_BATCH = 10,000,000 in one call (the largest takes about a minute and 700 MB); split it
    """
    size = math.prod(shape)
    if size > MAX_BATCH:
        raise ArgumentError(
            f"{name}: a batch of shape {shape}, {size:,} {what}: at most MAX_BATCH = {MAX_BATCH:,} in one "
            "call (the largest takes about a minute and 700 MB); split it"
        )
    return size


def check_speed_range(v_range: object, name: str = "v_range") -> tuple[float, float]:
    """``(v_min, v_max)`` [m/s]: two finite speeds with ``-MAX_SPEED <= v_min < v_max <= MAX_SPEED``.

    Parameters
    ----------
    v_range
        A pair of speeds ``(v_min, v_max)`` [m/s].
    name
        The argument's name, for the message.

    Returns
    -------
    tuple of float
        ``(v_min, v_max)`` as floats [m/s].

    Raises
    ------
    TypeError
        If ``v_range`` is not a pair of numbers.
    ValueError
        If the speeds are not finite, not increasing or beyond
        :data:`MAX_SPEED`.

    Examples
    --------
    >>> check_speed_range((0, 10))
    (0.0, 10.0)
    >>> check_speed_range((5.0, 1.0))
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: v_range = (5.0, 1.0): need -1000 <= v_min < v_max <= 1000 m/s
    """
    try:
        lo, hi = (float(x) for x in v_range)  # type: ignore[attr-defined]  # any object is tried
    except (TypeError, ValueError):
        raise ArgumentTypeError(
            f"{name} = {v_range!r}: must be a pair of speeds (v_min, v_max) [m/s]"
        ) from None
    if not (np.isfinite(lo) and np.isfinite(hi) and -MAX_SPEED <= lo < hi <= MAX_SPEED):
        raise ArgumentError(
            f"{name} = {v_range!r}: need -{MAX_SPEED:g} <= v_min < v_max <= {MAX_SPEED:g} m/s"
        )
    return lo, hi


def as_real_scalar(value: object, name: str, *, positive: bool = False) -> float:
    """``value`` as a float, refused unless it is one finite real number (positive if asked).

    Parameters
    ----------
    value
        The number.
    name
        The argument's name, for the message.
    positive
        Keyword only: refuse zero and negative numbers too.

    Returns
    -------
    float
        ``value`` as a Python float.

    Raises
    ------
    TypeError
        If ``value`` is not a real number (a bool, a string, ...).
    ValueError
        If ``value`` is not finite, not a scalar, or (with ``positive``) not
        positive.

    Examples
    --------
    >>> as_real_scalar(2, "dt")
    2.0
    >>> as_real_scalar(0.0, "dt", positive=True)
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: dt = 0.0: must be positive
    >>> as_real_scalar([1.0, 2.0], "width")
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: width = [1.0, 2.0]: must be one number (a scalar)
    """
    arr = as_real_array(value, name)
    if arr.ndim != 0:
        raise ArgumentError(f"{name} = {short_repr(value)}: must be one number (a scalar)")
    if positive and not arr > 0:
        raise ArgumentError(f"{name} = {short_repr(value)}: must be positive")
    return float(arr)


def as_times(t: ArrayLike, name: str = "t", *, from_zero: bool = False, even: bool = False) -> np.ndarray:
    """Times [s]: a 1-D array of at least two finite, strictly increasing numbers.

    At most :data:`MAX_SAMPLES` of them; ``from_zero`` asks the first to be 0,
    ``even`` asks them to be evenly spaced (to a relative ``1e-6`` of the step).

    Parameters
    ----------
    t
        The times [s].
    name
        The argument's name, for the message.
    from_zero
        Keyword only: the first time must be 0.
    even
        Keyword only: the times must be evenly spaced.

    Returns
    -------
    numpy.ndarray
        The times as floats, shape ``(n,)`` with ``2 <= n <= MAX_SAMPLES`` [s].

    Raises
    ------
    TypeError
        If ``t`` holds anything but real numbers.
    ValueError
        If a rule above is broken.

    Examples
    --------
    >>> as_times([0, 0.5, 1.0], from_zero=True).tolist()
    [0.0, 0.5, 1.0]
    >>> as_times([0.0, float("inf")])
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: t = [0.0, inf]: must be finite
    >>> as_times([0.0, 1.0, 1.0])
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: t = [0.0, 1.0, 1.0]: times must increase strictly (at least two, a 1-D array) [s]
    """
    times = as_real_array(t, name)
    if times.ndim != 1 or times.size < 2 or np.any(np.diff(times) <= 0):
        raise ArgumentError(
            f"{name} = {short_repr(t)}: times must increase strictly (at least two, a 1-D array) [s]"
        )
    if times.size > MAX_SAMPLES:
        raise ArgumentError(f"{name} has {times.size} times: at most MAX_SAMPLES = {MAX_SAMPLES} per run")
    if from_zero and times[0] != 0.0:
        raise ArgumentError(f"{name} = {short_repr(t)}: the times must start at 0 [s]")
    if even:
        step = np.diff(times)
        if np.ptp(step) > 1e-6 * np.max(step):
            raise ArgumentError(f"{name} = {short_repr(t)}: the times must be evenly spaced [s]")
    return times


class HasParameters(Protocol):
    """A bicycle or a batch of bicycles: anything with the parameters by name (``to_dict``).

    A type for the hints only: :class:`bikelib.parameters.BenchmarkParameters`
    and :class:`bikelib.parameters.ParameterBatch` are such objects (this
    module imports neither).

    Examples
    --------
    >>> from bikelib import benchmark
    >>> def total_mass(p: HasParameters) -> float:
    ...     d = p.to_dict()
    ...     return float(d["mR"] + d["mB"] + d["mH"] + d["mF"])
    >>> total_mass(benchmark())
    94.0
    """

    def to_dict(self) -> Mapping[str, ArrayLike]:
        """The parameters by name.

        Returns
        -------
        collections.abc.Mapping
            Parameter name to a number or an array of numbers [SI units].

        Examples
        --------
        >>> from bikelib import benchmark
        >>> benchmark().vary(mB=[50.0, 85.0]).to_dict()["mB"].tolist()
        [50.0, 85.0]
        """
        ...


def check_model_range(p: HasParameters, ok: ArrayLike, problem: str, name: str = "p") -> None:
    """Refuse a bicycle whose model's numbers left the range (or the precision) of floating point.

    The physical rules (:func:`bikelib.parameters.check_physical`) do not bound
    the size of a parameter, so a bicycle can be physical and yet so heavy
    (or so small) that the products of its parameters in the model's
    matrices overflow to ``inf`` (or underflow to 0), or one body so heavy
    that the others are lost to round-off, which would give ``nan`` or wrong
    results without warning.

    Parameters
    ----------
    p
        The bicycle, or a batch of bicycles (whose shape broadcasts to
        ``ok``'s).
    ok
        Where the model's numbers are usable, a bool or an array of them.
    problem
        What went wrong where ``ok`` is false, for the message.
    name
        The argument's name, for the message.

    Raises
    ------
    bikelib.errors.ModelRangeError
        Naming the argument (with the index of the first bad bicycle of a
        batch) and the parameters that are most orders of magnitude from 1
        (in SI units).

    Examples
    --------
    >>> from bikelib import benchmark
    >>> check_model_range(benchmark(), True, "the model's matrices overflow")
    >>> check_model_range(benchmark().replace(mB=1e300), False, "the model's matrices overflow")
    Traceback (most recent call last):
    ...
    bikelib.errors.ModelRangeError: p: the model's matrices overflow for this bicycle, whose most extreme parameter is mB = 1e+300 (SI units); check the values and their units
    """
    ok = np.asarray(ok, dtype=bool)
    if ok.all():
        return
    values = p.to_dict()
    index = tuple(int(i) for i in np.unravel_index(int(np.argmin(ok)), ok.shape))
    shown = {
        k: float(np.broadcast_to(np.asarray(v, dtype=float), ok.shape)[index]) for k, v in values.items()
    }
    orders = {k: abs(math.log10(abs(x))) for k, x in shown.items() if x != 0 and math.isfinite(x)}
    top = max(orders.values(), default=0.0)
    extreme = sorted((k for k in orders if orders[k] >= top / 2), key=orders.__getitem__, reverse=True)[:3]
    listed = ", ".join(f"{k} = {shown[k]:.6g}" for k in extreme)
    which = "parameters are" if len(extreme) > 1 else "parameter is"
    where = f"[{', '.join(map(str, index))}]" if ok.ndim else ""
    error = ModelRangeError(
        f"{name}{where}: {problem} for this bicycle, whose most extreme {which} {listed} (SI units); "
        "check the values and their units"
    )
    error.batch_index = (name, index, len(f"{name}{where}"))
    raise error


def in_whole_batch(error: ModelRangeError, start: int, shape: tuple[int, ...]) -> ModelRangeError:
    """A refusal of a 1-D chunk of a batch, that begins at flat element ``start``, about the whole batch.

    Parameters
    ----------
    error
        Raised by :func:`check_model_range` for the chunk.
    start
        The chunk's first element in the flattened batch.
    shape
        The whole batch's shape.

    Returns
    -------
    ModelRangeError
        The same refusal, naming the bicycle's index in the whole batch.

    Examples
    --------
    >>> error = ModelRangeError("p[1]: overflow")
    >>> error.batch_index = ("p", (1,), 4)
    >>> str(in_whole_batch(error, 9, (5, 4)))
    'p[2, 2]: overflow'
    """
    if error.batch_index is None or len(error.batch_index[1]) != 1:
        return error
    name, index, prefix = error.batch_index
    whole = tuple(int(i) for i in np.unravel_index(start + index[0], shape))
    where = f"{name}[{', '.join(map(str, whole))}]"
    new = ModelRangeError(f"{where}{str(error)[prefix:]}")
    new.batch_index = (name, whole, len(where))
    return new


def _holds_bool(value: object) -> bool:
    """Whether ``value`` is a bool or a (nested) list or tuple holding one (numpy reads them as 0 and 1)."""
    if isinstance(value, (bool, np.bool_)):
        return True
    if not isinstance(value, (list, tuple)):
        return False
    kinds = set(map(type, value))  # at C speed: a list of a million floats takes milliseconds
    if bool in kinds or np.bool_ in kinds:
        return True
    return bool(kinds & {list, tuple}) and any(_holds_bool(x) for x in value if isinstance(x, (list, tuple)))


def short_repr(value: object) -> str:
    """``repr`` of a value, shortened for an error message (an array on one line, summarised).

    Every error message of the library shows the refused value this way.

    Parameters
    ----------
    value
        Anything.

    Returns
    -------
    str
        At most 80 characters: a small array as a list, a large one as its
        shape and first and last entries.

    Examples
    --------
    >>> short_repr(np.array([0.0, float("nan"), 2.0]))
    '[0.0, nan, 2.0]'
    >>> short_repr(np.arange(100.0))
    'array of shape (100,) [0, 1, ..., 98, 99]'
    >>> short_repr(list(range(10**6)))  # bounded, whatever the size or depth
    '[0, 1, 2, 3, 4, 5, ...]'
    >>> short_repr(10**400)
    '<an integer of about 401 digits>'
    """
    if isinstance(value, np.ndarray):
        if value.size <= 6:
            text = repr(value.tolist())
        else:
            body = np.array2string(
                value, separator=", ", threshold=6, edgeitems=2, formatter={"float_kind": "{:.6g}".format}
            )
            text = f"array of shape {value.shape} " + " ".join(body.split())
    else:
        text = _SHORT.repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


class _ShortRepr(reprlib.Repr):
    """``reprlib``'s bounded ``repr``: at most 6 items of a container, 3 levels deep, strings and
    other objects cut to about 70 characters, so that a huge or self-similar value (a YAML alias
    bomb) costs microseconds to show; an integer too long to print is shown by its size."""

    def __init__(self) -> None:
        super().__init__()
        self.maxlevel = 3
        self.maxtuple = self.maxlist = self.maxarray = self.maxdict = 6
        self.maxset = self.maxfrozenset = self.maxdeque = 6
        self.maxstring = self.maxother = 70
        self.maxlong = 70

    def repr_int(self, x: int, level: int) -> str:
        if x.bit_length() > 1000:  # past about 300 digits, printing it would take long (or be refused)
            return f"<an integer of about {int(x.bit_length() * 0.30103) + 1} digits>"
        return super().repr_int(x, level)


_SHORT = _ShortRepr()
