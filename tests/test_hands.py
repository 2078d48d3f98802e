"""Hands as data: the presets against their sources, the models built from them, hand files and their errors."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from avglove import GEL_GLOVE
from avglove.cli import main
from avglove.config import hand_parameters_from
from avglove.core.handarm import GLOVED, UNGLOVED
from avglove.core.hands import Hand, HandError, get_hand, hand_preset, load_hand
from avglove.errors import AvgloveError, ParameterError
from avglove.limits import HANDS
from avglove.metrics.transmissibility import transmissibility, weighted_transmissibility

SHARED = Path(__file__).resolve().parents[2] / "shared" / "data"

PAPER_FREQUENCIES_HZ = {
    # Dong et al. (2013), J. Sound Vib. 332(4), text: the model with the handle fixed, undamped.
    "dong2013-x": ([26.7, 90.9, 188.5], 0.005),
    # hand-models.md: "about 28 and 239 Hz (grip) and 35 and 257 Hz (grip + push)", computed from Table 1.
    "dong2007-grip": ([28.0, 239.0], 0.01),
    "dong2007-grip-push": ([35.0, 257.0], 0.01),
}


def test_the_presets_are_the_four_published_hands():
    assert HANDS == ("thesis", "dong2007-grip", "dong2007-grip-push", "dong2013-x")
    for name in HANDS:
        hand = hand_preset(name)
        assert hand.name == name and hand.citation and hand.provenance, name
    assert [hand_preset(n).axis for n in HANDS] == ["z_h", "z_h", "z_h", "x_h"]


@pytest.mark.parametrize("name", sorted(PAPER_FREQUENCIES_HZ))
def test_natural_frequencies_with_the_handle_fixed_match_the_source(name):
    expected, tolerance = PAPER_FREQUENCIES_HZ[name]
    hand = hand_preset(name)
    np.testing.assert_allclose(hand.natural_frequencies(), expected, rtol=tolerance, err_msg=name)
    # the preset's own check block states the same numbers and tolerance
    assert list(hand.natural_frequencies_hz) == expected and hand.tolerance <= 2 * tolerance


def test_dong2013_values_are_table_2():
    values = hand_preset("dong2013-x").values
    assert [values[f"M{i}"] for i in range(5)] == [0.344, 0.178, 0.081, 0.015, 0.016]
    assert [values[f"K{i}"] for i in range(5)] == [1611, 9988, 3991, 43205, 109271]
    assert [values[f"C{i}"] for i in range(5)] == [12.8, 36.0, 56.2, 57.0, 65.8]


@pytest.mark.parametrize("name", ["dong2007-grip", "dong2007-grip-push"])
def test_dong2007_values_are_table_1_as_the_shared_notes_give_it(name):
    notes = (SHARED / "hand-models.md").read_text() if SHARED.exists() else None
    if notes is None:
        pytest.skip("shared/data/hand-models.md is not beside this checkout")
    values = hand_preset(name).values
    row = "grip 50 N + push 50 N" if name.endswith("push") else "grip 50 N"
    line = next(line for line in notes.splitlines() if line.startswith(f"| {row} |"))
    cells = [c.strip() for c in line.strip("|").split("|")][1:]
    expected = [float(v) for cell in cells for v in cell.split(",")]
    got = [values[f"{p}{i}"] for p in ("M", "k", "c") for i in range(1, 5)]
    assert got == expected


def test_the_thesis_hand_builds_the_thesis_models_exactly():
    hand = hand_preset("thesis")
    assert hand.ungloved is UNGLOVED and hand.gloved is GLOVED
    assert hand.takes_parameter_set and hand.values_for(GEL_GLOVE) is GEL_GLOVE
    # a copy of the thesis's hand read from its file builds equal models (not by identity)
    copy = load_hand_text(hand_preset("thesis").to_toml().replace('name = "thesis"', 'name = "copy"'))
    assert copy.gloved.dofs == GLOVED.dofs and copy.gloved.links == GLOVED.links
    assert copy.ungloved.dofs == UNGLOVED.dofs and copy.ungloved.links == UNGLOVED.links


def load_hand_text(text: str, tmp: Path | None = None) -> Hand:
    import tempfile

    folder = Path(tempfile.mkdtemp()) if tmp is None else tmp
    path = folder / "hand.toml"
    path.write_text(text)
    return load_hand(path)


def test_the_glove_sits_between_another_hands_skin_and_the_handle():
    hand = hand_preset("dong2007-grip")
    g = hand.gloved
    assert g.dof_names == ("z_1", "z_2", "z_tp", "z_tf", "z_H")
    masses = {d.name: d.mass for d in g.dofs}
    assert masses == {
        "z_1": ("M1", "m_g2"),
        "z_2": ("M2", "m_g1"),
        "z_tp": ("M3", "m_g4"),
        "z_tf": ("M4", "m_g3"),
        "z_H": ("m_g5", "m_g6", "m_H"),
    }
    ends = {(link.a, link.b): link.k for link in g.links}
    assert ends[("z_2", "z_1")] == ("k2", "k_4")  # the glove's k_4 beside the hand's palm-finger link
    assert ends[("z_1", "z_tp")] == ("k3",) and ends[("z_2", "z_tf")] == ("k4",)
    assert ends[("z_tf", "z_H")] == ("k_6",) and ends[("z_tp", "z_H")] == ("k_7",)
    assert g.outputs == {"palm": "z_1", "finger": "z_2"}
    u = hand.ungloved
    assert {d.name: d.mass for d in u.dofs}["z_H"] == ("M4", "M3", "m_H")


def test_a_glove_of_zero_mass_and_rigid_layers_gives_the_bare_hand():
    """A glove of rigid, massless layers (k_5 = 0, k_6, k_7 huge, masses tiny) transmits as no glove does."""
    hand = hand_preset("dong2013-x")
    glove = GEL_GLOVE.replace(
        m_g1=1e-9, m_g2=1e-9, m_g3=1e-9, m_g4=1e-9, m_g5=1e-9, m_g6=1e-9, k_4=0.0, c_4=0.0, k_5=0.0, c_5=0.0
    ).replace(k_6=1e12, k_7=1e12, c_6=0.0, c_7=0.0)
    t = transmissibility(
        hand.values_for(glove), [10.0, 50.0, 200.0], reference=hand.ungloved, model=hand.gloved
    )
    np.testing.assert_allclose(t.palm.relative, 1.0, rtol=1e-6, err_msg="palm")
    np.testing.assert_allclose(t.finger.relative, 1.0, rtol=1e-6, err_msg="finger")


def test_hand_values_override_and_the_set_changes_the_right_one():
    hand, params = hand_parameters_from(hand_preset("dong2013-x"), ["K0=2000", "k_6=1e6"])
    assert hand.values["K0"] == 2000.0 and params.k_6 == 1e6 and params.k_0 == GEL_GLOVE.k_0
    with pytest.raises(ParameterError, match=r"^--set m_p=1: hand 'dong2013-x' does not use 'm_p'"):
        hand_parameters_from(hand_preset("dong2013-x"), ["m_p=1"])
    with pytest.raises(ParameterError, match=r"^--set K0=-1: K0 = -1.0 is outside its physical range"):
        hand_parameters_from(hand_preset("dong2013-x"), ["K0=-1"])
    thesis, same = hand_parameters_from(hand_preset("thesis"), ["m_p=1"])
    assert thesis is hand_preset("thesis") and same.m_p == 1.0
    with pytest.raises(HandError, match="takes its values from the parameter set"):
        hand_preset("thesis").replace(m_p=1.0)


def test_weighted_on_another_hand_differs_from_the_thesis_hand():
    """The hand matters: the same glove gives other T_pw on Dong (2007)'s hand (a wrong wiring would not)."""
    hand = hand_preset("dong2007-grip")
    other = weighted_transmissibility(
        hand.values_for(GEL_GLOVE), "medium", reference=hand.ungloved, model=hand.gloved
    )
    thesis = weighted_transmissibility(GEL_GLOVE, "medium")
    assert abs(other.T_pw - thesis.T_pw) > 1e-3


def test_to_toml_round_trips(tmp_path):
    for name in HANDS[1:]:
        hand = hand_preset(name)
        again = load_hand_text(hand.to_toml(), tmp_path)
        assert again.model == hand.model and dict(again.values) == dict(hand.values), name
        assert again.citation == hand.citation


GOOD = hand_preset("dong2007-grip").to_toml()

BROKEN = {
    "missing link": (
        GOOD.replace('[[links]]\na = "z_2"\nb = "finger_skin"\nk = ["k4"]\nc = ["c4"]\n', ""),
        "no link reaches finger_skin",
    ),
    "negative mass": (
        GOOD.replace("M1 = 1.4329", "M1 = -1.4329"),
        "M1 = -1.4329 is outside its physical range",
    ),
    "missing value": (GOOD.replace("k3 = 29906.0\n", ""), "no value for 'k3'"),
    "unused value": (
        GOOD.replace("k3 = 29906.0\n", "k3 = 29906.0\nk9 = 1.0\n"),
        "values name 'k9', which no mass or link uses",
    ),
    "unknown end": (GOOD.replace('b = "palm_skin"', 'b = "handle"'), "names 'handle', which is not a DOF"),
    "bad axis": (
        GOOD.replace('axis = "z_h"', 'axis = "z"'),
        "axis = 'z' is not allowed; allowed: x_h, y_h, z_h",
    ),
    "palm not a DOF": (GOOD.replace('palm = "z_1"', 'palm = "z_9"'), "palm = 'z_9' is not one of its DOFs"),
    "glove symbol": (
        GOOD.replace('"k1"', '"k_5"').replace("k1 = 3377.0", "k_5 = 3377.0"),
        "symbol 'k_5' is the glove's",
    ),
    "text value": (GOOD.replace("M1 = 1.4329", 'M1 = "heavy"'), "values: M1 = 'heavy' is not a number"),
    "unknown key": (GOOD + "colour = 1\n", "unknown key 'colour'"),
    "no dofs": (
        "\n".join(line for line in GOOD.splitlines() if not line.startswith("[[dofs")) + "\n",
        "is not valid TOML|give at least one",
    ),
    "reserved name": (GOOD.replace('"z_1"', '"z_H"'), "'z_H' is reserved"),
    "not TOML": ("name = = 1\n", "is not valid TOML"),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_a_malformed_hand_file_gets_one_line_naming_it(case, tmp_path, capsys):
    text, message = BROKEN[case]
    path = tmp_path / "hand.toml"
    path.write_text(text)
    out = tmp_path / "out"
    code = main(["impedance", "--hand", str(path), "--out", str(out)])
    _, err = capsys.readouterr()
    assert code == 2, case
    lines = err.strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0], (case, err)
    import re

    assert re.search(message, lines[0]), (case, lines[0])
    assert not out.exists(), case


def test_an_unknown_hand_name_is_refused(capsys):
    code = main(["weighted", "--hand", "dong2099"])
    _, err = capsys.readouterr()
    assert code == 2
    assert err.strip() == (
        "avglove weighted: error: --hand 'dong2099' is not a preset (thesis, dong2007-grip, dong2007-grip-push, "
        "dong2013-x) nor a hand file (a path ending .toml)"
    )


@settings(max_examples=40, deadline=None)
@given(
    st.dictionaries(
        st.sampled_from(["M1", "k2", "c3", "M4", "k4"]),
        st.one_of(
            st.floats(allow_nan=True, allow_infinity=True),
            st.integers(-(10**30), 10**30),
            st.text(max_size=3),
        ),
        min_size=1,
        max_size=3,
    )
)
def test_any_value_in_a_hand_file_is_accepted_or_refused_in_one_error(values):
    import tempfile

    text = GOOD
    for symbol, value in values.items():
        line = next(line for line in text.splitlines() if line.startswith(f"{symbol} = "))
        literal = (
            json.dumps(value)
            if not isinstance(value, float) or np.isfinite(value)
            else {float("inf"): "inf", float("-inf"): "-inf"}.get(value, "nan")
        )
        text = text.replace(line, f"{symbol} = {literal}")
    path = Path(tempfile.mkdtemp()) / "hand.toml"
    path.write_text(text)
    try:
        hand = load_hand(path)
    except AvgloveError as error:
        assert "\n" not in str(error) and str(path) in str(error)
        return
    for symbol, value in values.items():
        assert hand.values[symbol] == float(value)
        assert np.isfinite(hand.values[symbol])


def test_get_hand_takes_names_files_and_hands(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text(GOOD.replace('name = "dong2007-grip"', 'name = "mine"'))
    assert get_hand(str(path)).name == "mine"
    assert get_hand(hand_preset("thesis")) is hand_preset("thesis")
    assert tomllib.loads(hand_preset("thesis").to_toml())["values"]["m_p"] == GEL_GLOVE.m_p
