"""Robust glove design across hand-arm variability, in process or scaled out on Dask.

- **Subjects** (:func:`lognormal_subjects`, :func:`subjects_from_csv`): each
  hand-arm parameter (``m_0 ... c_3``; not the glove, not the wheel) drawn
  lognormal with median the nominal value and a coefficient of variation
  (default 20%), optionally correlated (one coefficient between all
  log-parameters, or a full matrix), from a seeded ``numpy.random.Generator``;
  or user samples from a CSV (missing columns keep their nominal value).
- **A design over a population** (:func:`evaluate_population`): ``T_pw``
  and ``T_fw`` of every design for every subject, their mean, P5, P50 and P95
  per range, and the share of subjects for whom the screening estimate
  passes (``T_pw`` <= 0.90 over the medium range and <= 0.60 over the high).
- **Robust optimization** (:class:`RobustProblem`): NSGA-II on a statistic of
  ``(T_pw, T_fw)`` over the population (``"mean"`` or a percentile such as
  ``"p95"``).
- **Scale-out** (:mod:`avglove.parallel.cluster`): the subjects x designs
  rows are cut into chunks sized to the cluster's worker threads, each one
  kernel call; in process they run in a loop, with a Dask client as tasks on
  its workers (in process where the work is too small to pay for the tasks).
  Every row is computed alone, so the numbers are identical whatever the
  cut and wherever it runs (tested on a real ``LocalCluster``).
"""

from __future__ import annotations

from .population import PopulationResult, evaluate_population, evaluate_rows, evaluate_statistic, statistic
from .problem import RobustProblem, robust_comparison
from .subjects import Subjects, check_subjects, lognormal_subjects, subjects_from_csv

__all__ = [
    "Subjects",
    "lognormal_subjects",
    "subjects_from_csv",
    "check_subjects",
    "PopulationResult",
    "evaluate_rows",
    "evaluate_statistic",
    "evaluate_population",
    "statistic",
    "RobustProblem",
    "robust_comparison",
]
