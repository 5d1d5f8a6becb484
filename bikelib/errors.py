"""The library's own exceptions: what a caller can catch, and what the message names.

Every refusal of bikelib is one of these. Each subclasses the built-in
exception a caller would already catch (:class:`ValueError` for a value that
breaks a rule, :class:`TypeError` for the wrong kind of object), as
python-control's ``ControlArgument`` and ``ControlDimension`` do, so
``except ValueError`` still works, and ``except bikelib.errors.BikelibError``
catches the library's refusals and nothing else.

>>> import bikelib
>>> from bikelib.errors import BikelibError, NotPhysicalError
>>> try:
...     bikelib.benchmark().replace(mB=-1.0)
... except NotPhysicalError as error:
...     error.parameter, error.rule, isinstance(error, (BikelibError, ValueError))
('mB', 'positive', True)
"""

from __future__ import annotations

import copy

__all__ = [
    "BikelibError",
    "ArgumentError",
    "ArgumentTypeError",
    "NotPhysicalError",
    "ModelRangeError",
    "BudgetError",
]


class BikelibError(Exception):
    """The base of every exception that bikelib raises on purpose.

    Examples
    --------
    >>> import bikelib
    >>> try:
    ...     bikelib.eigenvalues(bikelib.benchmark(), "fast")
    ... except BikelibError as error:
    ...     type(error).__name__, isinstance(error, TypeError)
    ('ArgumentTypeError', True)
    """

    def prefixed(self, where: str) -> BikelibError:
        """The same refusal (class and attributes), its message led by ``where``.

        Parameters
        ----------
        where
            What the message is about, e.g. the file it came from.

        Returns
        -------
        BikelibError
            A copy of this exception whose message is ``"<where>: <message>"``.

        Examples
        --------
        >>> error = NotPhysicalError("mB = -1.0 [kg]: must be positive", "mB", "positive")
        >>> copy = error.prefixed("bike.yml")
        >>> str(copy), copy.parameter, copy.rule
        ('bike.yml: mB = -1.0 [kg]: must be positive', 'mB', 'positive')
        """
        new = copy.copy(self)
        new.args = (f"{where}: {self}",)
        return new


class ArgumentError(BikelibError, ValueError):
    """An argument's value breaks a rule: the message names the argument, its value and the rule.

    Examples
    --------
    >>> from bikelib.validation import as_speeds
    >>> try:
    ...     as_speeds(2000.0)
    ... except ArgumentError as error:
    ...     str(error).split(":")[0]
    'v = 2000.0'
    """


class ArgumentTypeError(BikelibError, TypeError):
    """An argument is the wrong kind of object (a string for a number, a bool, None, ...).

    Examples
    --------
    >>> from bikelib.validation import as_real_scalar
    >>> try:
    ...     as_real_scalar("5", "t_end")
    ... except ArgumentTypeError as error:
    ...     str(error)
    "t_end = '5': must be real numbers, not str"
    """


class NotPhysicalError(ArgumentError):
    """A bicycle that breaks one of the physical rules of :func:`bikelib.parameters.check_physical`.

    Parameters
    ----------
    message
        The whole message (the parameter, its value and the rule, in words).
    parameter
        The parameter named first (``"mB"``), or the body (``"B"``) for the
        triangle inequality of its principal moments.
    rule
        The rule's name, one of :data:`bikelib.parameters.PHYSICAL_RULES`
        (``"positive"``, ``"triangle"``, ...): what the site's JavaScript
        reports too, so that the two are compared by what they refuse.

    Attributes
    ----------
    parameter : str
        As given.
    rule : str
        As given.

    Examples
    --------
    >>> import bikelib
    >>> try:
    ...     bikelib.benchmark().replace(lam=2.0)
    ... except NotPhysicalError as error:
    ...     error.parameter, error.rule, str(error)
    ('lam', 'steer_tilt', 'lam = 2.0 [rad]: steer axis tilt must lie in (-pi/2, pi/2)')
    """

    def __init__(self, message: str, parameter: str, rule: str) -> None:
        super().__init__(message)
        self.parameter = parameter
        self.rule = rule

    def __reduce__(self) -> tuple[type, tuple[str, str, str]]:
        """Copied and pickled with its parameter and rule."""
        return type(self), (str(self), self.parameter, self.rule)


class ModelRangeError(ArgumentError):
    """A physical bicycle whose model's numbers leave floating point (overflow, a singular mass matrix).

    Examples
    --------
    >>> import bikelib
    >>> try:
    ...     bikelib.stable_speed_range(bikelib.benchmark().replace(mB=1e200))
    ... except ModelRangeError as error:
    ...     str(error).split(" (")[0]
    "p: the model's mass matrix M is singular to working precision"
    """

    #: Where in a batch the refused bicycle is, for a batch (``None`` otherwise), as the
    #: argument's name, the bicycle's index and the length of the message's ``name[index]``
    #: prefix (see :func:`bikelib.validation.in_whole_batch`).
    batch_index: tuple[str, tuple[int, ...], int] | None = None


class BudgetError(ArgumentError):
    """A long computation stopped at its budget (of steps or seconds), with what it had done so far.

    Parameters
    ----------
    message
        The whole message: the budget, how far the work got, what to change.
    budget
        The argument that set the budget (``"max_steps"``, ``"max_seconds"``).
    reached
        How far the work got, in its own unit (for a simulation, the time
        reached [s]).
    partial
        The result so far (for a simulation, its
        :class:`~bikelib.nonlinear.simulation.Simulation` up to ``reached``).

    Attributes
    ----------
    budget : str
        As given.
    reached : float
        As given.
    partial : object
        As given.

    Examples
    --------
    >>> error = BudgetError("max_steps = 5: ...", "max_steps", 0.25, None)
    >>> isinstance(error, ValueError), error.budget, error.reached
    (True, 'max_steps', 0.25)
    """

    def __init__(self, message: str, budget: str, reached: float, partial: object) -> None:
        super().__init__(message)
        self.budget = budget
        self.reached = reached
        self.partial = partial

    def __reduce__(self) -> tuple[type, tuple[str, str, float, object]]:
        """Copied and pickled with its budget, how far it got and its partial result."""
        return type(self), (str(self), self.budget, self.reached, self.partial)
