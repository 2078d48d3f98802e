"""Multi-harmonic balance with arclength continuation for models with cubic springs, its stability and its
time-domain check.

For base motion ``z = Z_0 cos(omega t)`` each DOF is sought as the Fourier
series ``x = Re sum_h X_h e^{i h omega t}`` over the odd harmonics
``h = 1, 3, .., H`` (cubic springs, harmonic forcing and no static load keep
the even ones at zero). The balance of harmonic ``h`` is

``(K - (h omega)^2 M + i h omega C) X_h + G_h(X) = delta_h1 Z_0 (k_b + i omega c_b - omega^2 m_b)``,

where ``G_h`` is harmonic ``h`` of the springs' force ``k_nl u(t)^3`` on the
relative motion ``u`` of their ends. ``G`` and its Jacobian come from the
alternating frequency-time scheme: ``u`` is sampled at ``N`` points of a period
(``N`` a power of two above ``4 H``, so that the harmonics up to ``3 H`` of the
cube do not alias onto ``1 .. H``), cubed, and projected back; the Jacobian is
the same projection of ``3 k_nl u^2``, exact and analytic. With ``H = 1`` it is
the classical ``(3/4) k_nl |U|^2 U``.

- :func:`continue_branch` follows ``(X, omega)`` with pseudo-arclength
  continuation (tangent predictor, Newton corrector on the augmented system,
  adaptive step) until the branch leaves the frequency range, so it is
  followed through folds, where the amplitude has several values at one
  frequency.
- :func:`balance_response` covers a whole range: it chooses ``H`` by a
  convergence check unless given, follows the branch up from the bottom of
  the range and down from its top, keeps both where they are different
  solutions (a fold outside the range), and marks each point stable or not.
- :func:`floquet_multipliers`: stability of a balanced solution from the
  monodromy matrix of the equations linearised about it (a product of matrix
  exponentials over the period); stable when every multiplier lies inside the
  unit circle.
- :func:`periodic_steady_state` integrates the full nonlinear equations
  (:func:`scipy.integrate.solve_ivp`, DOP853) from a balanced state and
  returns the harmonics of the settled response, measured over two
  consecutive windows so that a response still drifting is seen.

One module per method: :mod:`~avglove.solvers.balance.harmonics` (the balance and its residual),
:mod:`~avglove.solvers.balance.continuation`, :mod:`~avglove.solvers.balance.floquet`,
:mod:`~avglove.solvers.balance.response` (a range balanced), :mod:`~avglove.solvers.balance.periodic` (the
time-domain check), :mod:`~avglove.solvers.balance.forced` (force-driven models) and
:mod:`~avglove.solvers.balance.attractors` (every settled orbit from many starts, by time integration).
"""

from __future__ import annotations

from .attractors import Orbit, settled_orbits
from .continuation import HBBranch, continue_branch
from .floquet import floquet_multipliers
from .forced import MAX_FORCED_HARMONIC, ForcedBalance, forced_balance
from .harmonics import MAX_HARMONIC, hb_residual
from .periodic import PeriodicState, periodic_steady_state, time_steady_state
from .response import BalancedResponse, balance_response

__all__ = [
    "hb_residual",
    "MAX_HARMONIC",
    "floquet_multipliers",
    "HBBranch",
    "continue_branch",
    "BalancedResponse",
    "balance_response",
    "PeriodicState",
    "periodic_steady_state",
    "time_steady_state",
    "ForcedBalance",
    "forced_balance",
    "MAX_FORCED_HARMONIC",
    "Orbit",
    "settled_orbits",
]
