"""Identify a glove's model from its measured transmissibility, then predict it on the steering wheel.

A glove maker measures the relative palm transmissibility ``T_p`` of their
glove (the ISO 10819 quantity: gloved over bare-hand palm response) in
one-third-octave bands or narrow band, sometimes the fingers' ``T_f`` too.
:func:`fit_glove` finds the glove parameters of the 6-DOF model that
reproduce it:

- **Weighted least squares on log transmissibility**, ``r = (log10 T_model -
  log10 T_measured) / sigma``, with ``sigma = std / (T ln 10)`` from the
  standard deviation columns where given (else 1, and the covariance is
  scaled by the residual variance). Stiffness and damping are fitted as
  ``log10`` of their value, masses as they are, within bounds (the Sec. 5.2
  design space by default), by :func:`scipy.optimize.least_squares`
  (trust-region reflective) with a central-difference Jacobian evaluated in
  one batched kernel call.
- **Multi-start**: a scrambled Sobol sample of the bounds (seeded) is screened
  with the batched kernel, thousands of candidates at once, and the best
  ``starts`` are refined; the best refinement is the fit.
- **Uncertainty**: each parameter's standard error and 95% interval from the
  Jacobian (``t`` quantile of ``n - p`` degrees of freedom where the noise is
  estimated), and with ``bootstrap = B`` from a seeded residual bootstrap (B
  refits to the fitted curve plus resampled residuals, percentile intervals).
- **Identifiability**, in words: a parameter is not identified where the data
  cannot see it (sweeping it across its bounds, the others at the fit, moves
  the model curve by less than the noise), where it sits at a bound, or where
  its profile does not rise above the chi-square threshold on both sides of
  the fit; its relative standard error and its largest correlation are said
  beside.
- **Prediction**: T_pw and T_fw per range and the ISO 10819 screening
  estimate of the fitted glove (both conventions), with 95% intervals from the
  bootstrap's parameter sets or, without it, from parameter sets drawn from
  the fit's covariance; the fitted relative curves over 1-1250 Hz with their band.

The package's rooms, as lmfit splits its parameters, minimizer and confidence:
:mod:`~avglove.studies.fit.measurement`, :mod:`~avglove.studies.fit.space`,
:mod:`~avglove.studies.fit.problem`, :mod:`~avglove.studies.fit.uncertainty`,
:mod:`~avglove.studies.fit.prediction`, :mod:`~avglove.studies.fit.diagnostics` (leverage, standardized
residuals, the runs test, goodness of fit), :mod:`~avglove.studies.fit.result` and
:mod:`~avglove.studies.fit.minimizer` (:func:`fit_glove`); :mod:`~avglove.studies.fit.hand` identifies a hand
from a measured driving-point impedance with the same machinery (:func:`fit_hand`).
"""

from __future__ import annotations

from ...limits import BOOTSTRAP_METHODS, HAND_BOUND_FACTOR, LOSSES
from .hand import IMPEDANCE_COLUMNS, HandFit, ImpedanceMeasurement, fit_hand, hand_fit_space
from .measurement import FIT_ALIASES, FIT_COLUMNS, MAX_FREQUENCY_HZ, Measurement, synthetic_measurement
from .minimizer import ALPHA, EXAMPLE_GLOVE, OUTLIER_THRESHOLD, fit_glove
from .prediction import CURVE_HZ
from .result import GloveFit
from .space import FitSpace, fit_space
from .uncertainty import AT_BOUND, CONFIDENCE, PROFILE_FRACTIONS

__all__ = [
    "FIT_COLUMNS",
    "FIT_ALIASES",
    "Measurement",
    "FitSpace",
    "fit_space",
    "GloveFit",
    "fit_glove",
    "synthetic_measurement",
    "HAND_BOUND_FACTOR",
    "MAX_FREQUENCY_HZ",
    "ALPHA",
    "OUTLIER_THRESHOLD",
    "AT_BOUND",
    "PROFILE_FRACTIONS",
    "CONFIDENCE",
    "CURVE_HZ",
    "LOSSES",
    "BOOTSTRAP_METHODS",
    "EXAMPLE_GLOVE",
    "IMPEDANCE_COLUMNS",
    "ImpedanceMeasurement",
    "hand_fit_space",
    "HandFit",
    "fit_hand",
]
