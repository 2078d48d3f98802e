import dataclasses
import json

import numpy as np
import pytest

from avglove import (
    GEL_GLOVE,
    PARAMETER_NAMES,
    TIES,
    ParameterError,
    Parameters,
    parameter_kind,
)
from avglove.core.parameters import GLOVE_NAMES, HAND_ARM_NAMES


def test_symbols_are_the_thesis_symbols():
    expected = (
        ["m_0", "m_p", "m_f", "m_tp", "m_tf"]
        + [f"m_g{i}" for i in range(1, 7)]
        + ["m_H"]
        + ["k_0", "k_w"]
        + [f"k_{i}" for i in range(1, 8)]
        + ["k_s"]
        + ["c_0", "c_w"]
        + [f"c_{i}" for i in range(1, 8)]
        + ["c_s"]
    )
    assert list(PARAMETER_NAMES) == expected
    assert set(GLOVE_NAMES) | set(HAND_ARM_NAMES) | {"m_H", "k_s", "c_s"} == set(PARAMETER_NAMES)
    assert not set(GLOVE_NAMES) & set(HAND_ARM_NAMES)


def test_gel_glove_preset_is_table_4_1_with_explicit_ties(thesis):
    table = thesis["table_4_1_gel_glove"]
    for name, value in table.items():
        assert GEL_GLOVE[name] == pytest.approx(value, rel=0, abs=0), name
    assert dict(TIES) == {"m_g1": "m_g2", "m_g3": "m_g4", "m_g5": "m_g6", "k_6": "k_7", "c_6": "c_7"}
    for source, tied in TIES.items():
        assert GEL_GLOVE[tied] == table[source]
    assert GEL_GLOVE.batch_shape == ()


def test_packaged_thesis_values_equal_shared_copy(thesis, shared_values_path):
    if not shared_values_path.exists():
        pytest.skip("shared/thesis-values.json is not beside this checkout")
    assert json.loads(shared_values_path.read_text()) == thesis


def test_parameters_are_immutable():
    with pytest.raises(dataclasses.FrozenInstanceError):
        GEL_GLOVE.k_6 = 1.0
    batch = GEL_GLOVE.replace(k_6=[1e5, 2e5])
    with pytest.raises(ValueError):
        batch.k_6[0] = 3.0


@pytest.mark.parametrize("name", PARAMETER_NAMES)
def test_replace_changes_that_parameter_alone(name):
    new = GEL_GLOVE[name] * 1.5 + 0.01
    changed = GEL_GLOVE.replace(**{name: new})
    for other in PARAMETER_NAMES:
        expected = new if other == name else GEL_GLOVE[other]
        assert changed[other] == expected, other


def test_replace_tied_moves_partner_both_ways():
    p = GEL_GLOVE.replace_tied(m_g3=0.1)
    assert (p.m_g3, p.m_g4) == (0.1, 0.1)
    q = GEL_GLOVE.replace_tied(c_7=50.0)
    assert (q.c_6, q.c_7) == (50.0, 50.0)
    r = GEL_GLOVE.replace_tied(k_6=1e5, k_7=2e5)
    assert (r.k_6, r.k_7) == (1e5, 2e5)
    s = GEL_GLOVE.replace_tied(k_4=1000.0)
    assert s.k_4 == 1000.0 and s == GEL_GLOVE.replace(k_4=1000.0)


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"m_g3": 0.0}, "m_g3 = 0.0 is outside its physical range: a mass must be > 0 and <= 10000 kg"),
        ({"m_0": -1.0}, "m_0 = -1.0 is outside its physical range: a mass must be > 0 and <= 10000 kg"),
        (
            {"k_4": -1.0},
            "k_4 = -1.0 is outside its physical range: a stiffness must be >= 0 and <= 1e+15 N/m",
        ),
        (
            {"c_s": -0.5},
            "c_s = -0.5 is outside its physical range: a damping must be >= 0 and <= 1e+12 N s/m",
        ),
        ({"k_6": float("nan")}, "k_6 = nan is not finite"),
        ({"c_6": float("inf")}, "c_6 = inf is not finite"),
        ({"k_4": "stiff"}, "k_4 = 'stiff' is not a number"),
        ({"k_44": 1.0}, "unknown parameter 'k_44'; did you mean k_4"),
        ({"mg3": 1.0}, "unknown parameter 'mg3'"),
    ],
)
def test_invalid_values_raise_parameter_error(changes, message):
    with pytest.raises(ParameterError) as info:
        GEL_GLOVE.replace(**changes)
    assert message in str(info.value)
    assert "\n" not in str(info.value)
    assert isinstance(info.value, ValueError)


def test_zero_stiffness_and_damping_allowed():
    p = GEL_GLOVE.replace(k_5=0.0, c_5=0.0, c_4=0.0)
    assert p.k_5 == 0.0


def test_batch_shape_broadcasts_and_rejects_mismatch():
    p = GEL_GLOVE.replace(k_6=np.ones((3, 1)) * 1e5, c_6=np.full(4, 50.0))
    assert p.batch_shape == (3, 4)
    with pytest.raises(ParameterError, match="do not broadcast"):
        GEL_GLOVE.replace(k_6=np.ones(3), c_6=np.ones(4))
    with pytest.raises(ParameterError, match="a mass must be > 0"):
        GEL_GLOVE.replace(m_g3=[0.1, -0.1])


def test_equality_and_kinds():
    assert GEL_GLOVE == Parameters.gel_glove()
    assert GEL_GLOVE != GEL_GLOVE.replace(k_4=1000.0)
    assert parameter_kind("m_H") == "mass" and parameter_kind("k_s") == "stiffness"
    with pytest.raises(ParameterError, match="unknown parameter 'x_1'"):
        parameter_kind("x_1")
    with pytest.raises(ParameterError):
        GEL_GLOVE["nope"]
