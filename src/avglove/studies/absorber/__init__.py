"""Designing vibration absorbers on the steering wheel, alone and jointly with the glove.

- :func:`den_hartog` and :func:`h_inf_optimum`: the classical optimum of a
  tuned absorber on an undamped 1-DOF primary, in either damping convention
  (:data:`CONVENTIONS`). Den Hartog's tuning ``f_a / f_p = 1 / (1 + mu)`` and
  damping ``sqrt(3 mu / (8 (1 + mu)^3))`` relative to the primary's frequency
  (``sqrt(3 mu / (8 (1 + mu)))`` relative to the absorber's) come from his
  fixed-point construction; the exact minimum of the peak (H-infinity) is
  Nishihara and Asami's closed form (2002). In the same convention Den
  Hartog's damping is 0.45% below the exact one at ``mu = 0.1`` and 3.3% at
  ``mu = 1``, his tuning 0.2% above at ``mu = 1`` (tested).
- :class:`PeakProblem`: pymoo problem minimising the peak response of a
  primary DOF over (tuning ratio, damping ratio); NSGA-II recovers the
  closed forms (tested).
- :class:`AbsorberProblem`: the hand-arm problem, ``(T_pw, T_fw)`` over a
  band range with an absorber on the handle. Absorber variables are the mass
  ratio ``mu = m_a / m_H`` (bounded by ``max_mass_ratio``, default 10%, the
  constraint), the tuning frequency ``f_a`` (Hz), the damping ratio
  ``zeta_a`` and, with an inerter, the inertance ratio ``b_a / m_H``. With
  ``joint=True`` the nine glove variables of Sec. 5.2 join them. The
  reference stays the bare hand on the bare wheel, so ``T`` counts the
  benefit of glove and absorber together.
- :func:`absorber_benefit`: per range, the fronts of the glove alone, the
  absorber alone (gel glove) and both, and what the absorber adds beyond the
  optimized glove.
- What a designer needs to build one: :func:`absorber_stroke`, the relative
  displacement amplitude per band for a stated handle acceleration (by
  default each band alone at the EU exposure action value), and
  :func:`static_deflection` under the absorber's weight. The damping ratio
  an elastomer or a fluid damper reaches is bounded below
  (:data:`MIN_DAMPING_RATIO`, the optimizer's default lower bound).

The package's rooms: :mod:`~avglove.studies.absorber.tuning` (the classical optimum),
:mod:`~avglove.studies.absorber.design` (NSGA-II with the glove), :mod:`~avglove.studies.absorber.stroke`
and :mod:`~avglove.studies.absorber.evaluation` (one absorber evaluated, as values, for the command line and
the report alike).
"""

from __future__ import annotations

from ...limits import ABSORBER_LIMITS, EU_ACTION_VALUE_M_S2, MIN_DAMPING_RATIO
from .design import (
    MAX_MASS_RATIO,
    AbsorberBenefit,
    AbsorberProblem,
    RigidMassProblem,
    absorber_benefit,
    absorber_space,
)
from .stroke import GRAVITY_M_S2, AbsorberStroke, absorber_stroke, static_deflection
from .tuning import CONVENTIONS, PeakProblem, den_hartog, h_inf_optimum, optimize_peak

__all__ = [
    "den_hartog",
    "h_inf_optimum",
    "CONVENTIONS",
    "PeakProblem",
    "optimize_peak",
    "AbsorberProblem",
    "RigidMassProblem",
    "absorber_space",
    "AbsorberBenefit",
    "absorber_benefit",
    "ABSORBER_LIMITS",
    "MIN_DAMPING_RATIO",
    "MAX_MASS_RATIO",
    "EU_ACTION_VALUE_M_S2",
    "AbsorberStroke",
    "absorber_stroke",
    "static_deflection",
    "GRAVITY_M_S2",
]
