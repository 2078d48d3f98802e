"""The light module of stated limits (:mod:`avglove.limits`) against the modules that use them.

The command line states these limits in its help without loading numpy; each is defined once, there,
and the numerical modules re-export the same objects. Where a limit is derived (the absorber's tuning
range, the hand-arm names), it is checked here against the numerical code's own derivation.
"""

from __future__ import annotations

import pytest

from avglove import limits


@pytest.mark.parametrize(
    ("module", "name", "alias"),
    [
        ("avglove.io", "MAX_INPUT_BYTES", None),
        ("avglove.core.checks", "MAX_FREQUENCY_HZ", None),
        ("avglove.core.absorber", "VARIANTS", None),
        ("avglove.core.parameters", "HAND_ARM_NAMES", None),
        ("avglove.metrics.weighting", "RANGES", None),
        ("avglove.metrics.transmissibility", "SITES", None),
        ("avglove.metrics.balanced", "RANDOM_STARTS", None),
        ("avglove.solvers.balance", "MAX_HARMONIC", None),
        ("avglove.solvers.balance", "MAX_FORCED_HARMONIC", None),
        ("avglove.metrics.exposure", "MIN_SIGNAL_RATE_HZ", None),
        ("avglove.metrics.power", "SPECTRA", None),
        ("avglove.excitation", "DEFAULT_PSD", None),
        ("avglove.studies.random_excitation", "DEFAULTS", "RANDOM_DEFAULTS"),
        ("avglove.studies.fit", "LOSSES", None),
        ("avglove.studies.sensitivity", "MAX_SAMPLES", None),
        ("avglove.studies.absorber", "ABSORBER_LIMITS", None),
        ("avglove", "RANGES", None),
        ("avglove.metrics.exposure", "ACTION_VALUE", "EU_ACTION_VALUE_M_S2"),
        ("avglove.metrics.exposure", "LIMIT_VALUE", "EU_LIMIT_VALUE_M_S2"),
        ("avglove.studies.absorber", "EU_ACTION_VALUE_M_S2", None),
    ],
)
def test_each_module_re_exports_the_same_object(module, name, alias):
    import importlib

    assert getattr(importlib.import_module(module), name) is getattr(limits, alias or name)


def test_the_hand_arm_names_are_the_parameters_outside_glove_and_wheel_in_their_order():
    from avglove.core.parameters import GLOVE_NAMES, PARAMETER_NAMES

    expected = tuple(n for n in PARAMETER_NAMES if n not in GLOVE_NAMES and n not in ("m_H", "k_s", "c_s"))
    assert limits.HAND_ARM_NAMES == expected and len(expected) == 15


def test_the_absorber_tuning_range_spans_half_the_first_band_to_twice_the_last():
    from avglove.metrics.weighting import RANGES, band_centre_hz

    first = min(lo for lo, _ in RANGES.values())
    last = max(hi for _, hi in RANGES.values())
    lo, hi = limits.ABSORBER_LIMITS["f_a_hz"]
    assert (first, last) == (6, 31) == limits.RANGES_SPAN
    assert lo == float(band_centre_hz(first)) / 2 and hi == float(band_centre_hz(last)) * 2
    assert lo == pytest.approx(1.990536, rel=1e-6) and hi == pytest.approx(2517.8508, rel=1e-7)


def test_the_objective_sets_are_the_optimization_problems():
    from avglove.optimize.problem import PROBLEMS, GloveProblem, VPAProblem

    assert PROBLEMS == {"weighted": GloveProblem, "vpa": VPAProblem}
    assert tuple(PROBLEMS) == limits.OBJECTIVE_SETS


def test_the_optimization_settings_refuse_what_they_did_with_numpy_types():
    import numpy as np

    from avglove.errors import AvgloveError
    from avglove.optimize.settings import OptimizationSettings

    assert OptimizationSettings(pop_size=np.int64(20), stop_tolerance=np.float32(1e-3)).pop_size == 20
    for bad in ({"pop_size": np.float64(20.0)}, {"pop_size": True}, {"stop_tolerance": float("nan")}):
        with pytest.raises(AvgloveError, match=next(iter(bad))):
            OptimizationSettings(**bad)
