r"""The nonlinear Carvallo-Whipple bicycle, derived with Kane's method.

:func:`~bikelib.nonlinear.derivation.derive` builds the four rigid bodies of the benchmark bicycle with
:mod:`sympy.physics.mechanics` directly in the benchmark's parameterisation
(the symbols of :func:`bikelib.symbolic.parameter_symbols`): rear wheel R, rear
frame B, front frame H and front wheel F, two knife-edge wheels rolling without
slip, gravity, and the roll and steer torques :math:`T_\phi, T_\delta` as
inputs. The benchmark's axes are used: x forward, y right, z **down**.

Coordinates ``q = [x, y, psi, phi, theta, thetaR, delta, thetaF]``: the rear
contact point on the ground [m], yaw, roll, pitch of the rear frame (zero in
the benchmark's reference configuration), rear wheel rotation, steer and front
wheel rotation [rad]. The generalised speeds are the angle rates
``u = [psi', phi', theta', thetaR', delta', thetaF']`` [rad/s]; the rear
contact's motion follows from them (rolling of the rear wheel).

Constraints: the front wheel's contact point (a point of the wheel) has zero
velocity, three equations :math:`A(q) u = 0` whose vertical one is the time
derivative of the holonomic constraint that the front wheel touches the ground
(which fixes the pitch). Kane's method gives the equations of all six speeds,
:math:`M_u(q)\dot u = F_u(q, u, T)`; the constraints are imposed when the
equations are evaluated, by solving

.. math::

    \begin{bmatrix} M_u & A^T \\ A & 0 \end{bmatrix}
    \begin{bmatrix} \dot u \\ \Lambda \end{bmatrix} =
    \begin{bmatrix} F_u \\ -\dot A u \end{bmatrix},

which is Kane's projection onto the three independent speeds (roll rate, rear
wheel rate, steer rate) written as one linear solve, so that no large symbolic
matrix is ever inverted. The derivation runs once per process and is kept
between processes (:func:`~bikelib.nonlinear.derivation.derivation_cache_path`).

The linear model is extracted from the very right-hand side that is simulated,
by complex-step differentiation (exact to rounding, no step-size trade-off):
see :func:`~bikelib.nonlinear.numeric.linearised_matrices`.

States are arrays whose **last** axis holds the 11 entries of
:data:`~bikelib.nonlinear.derivation.STATE_NAMES`; a time series has time along the first axis, shape
``(n_times, 11)``, as every time series of :mod:`bikelib`. Index an entry by
name with :data:`~bikelib.nonlinear.derivation.STATE`, e.g. ``sim.x[:, STATE["phi"]]``.

The package has three modules, and this namespace exports them all:

- :mod:`bikelib.nonlinear.derivation`: the bodies, coordinates and symbolic
  equations (Kane's method), the state's layout, the derivation's cache;
- :mod:`bikelib.nonlinear.numeric`: the equations as batched NumPy functions,
  the pitch, speed and energy of a state, consistent initial states, the
  linearisation;
- :mod:`bikelib.nonlinear.simulation`: :func:`~bikelib.nonlinear.simulation.simulate`, watched so that it
  refuses rather than integrates through the model's limits.
"""

from .derivation import (
    CACHE_DIR_ENV,
    CACHE_ENV,
    COORDINATE_NAMES,
    SPEED_NAMES,
    STATE,
    STATE_NAMES,
    NonlinearWhipple,
    derivation_cache_path,
    derive,
    kane_derivation,
    upright_mass_matrix,
)
from .numeric import (
    NumericWhipple,
    energy,
    forward_speed,
    initial_state,
    linearised_matrices,
    numeric_model,
    pitch_angle,
    state_derivative,
)
from .simulation import MAX_SECONDS, MAX_STEPS, Simulation, simulate

__all__ = [
    "COORDINATE_NAMES",
    "SPEED_NAMES",
    "STATE_NAMES",
    "STATE",
    "NonlinearWhipple",
    "NumericWhipple",
    "Simulation",
    "derive",
    "derivation_cache_path",
    "kane_derivation",
    "numeric_model",
    "upright_mass_matrix",
    "pitch_angle",
    "initial_state",
    "forward_speed",
    "energy",
    "state_derivative",
    "linearised_matrices",
    "simulate",
    "MAX_STEPS",
    "MAX_SECONDS",
    "CACHE_ENV",
    "CACHE_DIR_ENV",
]
