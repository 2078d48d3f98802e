"""The comparison's status rule and the conventions of Eqs. 5.1-5.4 that Tables 5.1-5.3 follow."""

import numpy as np
import pytest

from avglove import GEL_GLOVE
from avglove.optimize.space import DesignSpace
from avglove.reproduce.comparison import (
    CONVENTIONS,
    Comparison,
    printed_precision,
    rounding_bound,
    weighted_conventions,
)
from avglove.thesis import table_set

SPACE = DesignSpace.thesis()
BOUNDS = {n: (float(lo), float(hi)) for n, lo, hi in zip(SPACE.names, SPACE.lower, SPACE.upper)}
PRINTED = printed_precision(0.0, decimals=4)  # Tables 5.1-5.3 print the objectives to four decimals


def _reproduced(range_name, set_name, convention):
    params, tabulated = table_set(range_name, set_name)
    T = weighted_conventions(GEL_GLOVE.replace(**params), range_name)[convention]
    return [abs(float(v) - tabulated[k]) <= PRINTED for k, v in zip(("T_pw", "T_fw"), T)]


@pytest.mark.parametrize("set_name", ["set1", "set2", "set3"])
def test_nominal_centres_and_table_a2_reproduce_the_high_range(set_name):
    assert _reproduced("high", set_name, "nominal centres, Table A.2") == [True, True]


def test_nominal_centres_and_table_a2_reproduce_medium_sets_2_and_3_but_not_avglove_s_convention():
    ours = "exact centres, W_h formula"
    assert next(iter(CONVENTIONS)) == ours
    assert _reproduced("medium", "set2", "nominal centres, Table A.2") == [False, True]
    assert _reproduced("medium", "set3", "nominal centres, Table A.2") == [True, True]
    assert not any(v for s in ("set1", "set2", "set3") for v in _reproduced("medium", s, ours))


@pytest.mark.parametrize("set_name", ["set1", "set2", "set3"])
def test_the_printed_rounding_does_not_explain_the_medium_range(set_name):
    params, tabulated = table_set("medium", set_name)
    design = GEL_GLOVE.replace(**params)
    T = weighted_conventions(design, "medium")["exact centres, W_h formula"]
    bound = rounding_bound(design, params, "medium", BOUNDS)
    assert abs(float(T[1]) - tabulated["T_fw"]) > PRINTED + bound[1], (T, bound)


def test_the_rounding_bound_is_a_first_order_bound():
    """Moving every printed parameter to an end of its rounding interval stays within the bound (to second order)."""
    params, _ = table_set("low", "set3")
    design = GEL_GLOVE.replace(**params)
    bound = rounding_bound(design, params, "low", BOUNDS)
    T0 = np.array(weighted_conventions(design, "low")["exact centres, W_h formula"], dtype=float)
    rng = np.random.default_rng(1)
    for _ in range(8):
        moved = {}
        for n, v in params.items():
            lo, hi = BOUNDS[n]
            if v in (lo, hi):
                moved[n] = v
                continue
            h = printed_precision(v)
            moved[n] = float(np.clip(v + rng.choice([-1.0, 1.0]) * h, lo, hi))
        T = np.array(
            weighted_conventions(GEL_GLOVE.replace(**moved), "low")["exact centres, W_h formula"], float
        )
        assert np.all(np.abs(T - T0) <= 1.05 * np.array(bound) + 1e-12)


@pytest.mark.parametrize(
    ("reference", "avglove", "kwargs", "status"),
    [
        (70.0, 70.4, {}, "agrees"),
        (70.0, 70.8, {}, "disagrees"),
        (70.0, 70.8, {"model_tolerance": 0.005}, "agrees"),
        (43.0, 43.88, {"alternatives": {"the peak": 43.15}}, "documented choice"),
        (0.0, 1e-4, {}, "agrees"),
        (1.0, 0.6, {}, "agrees"),
        (1.0, 0.6, {"exact": True, "insensitive": True}, "insensitive"),
        (0.9449, 0.9464, {"decimals": 4}, "disagrees"),
    ],
)
def test_status_rule(reference, avglove, kwargs, status):
    row = Comparison().add("s", "q", reference, avglove, **kwargs)
    assert row["status"] == status, row


def test_an_unknown_source_is_refused():
    with pytest.raises(ValueError, match="source = 'ISO 5349-1 Table A.2' is not allowed"):
        Comparison().add("s", "q", 1.0, 1.0, source="ISO 5349-1 Table A.2")
