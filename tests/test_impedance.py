"""Driving-point impedance of a hand, against hand-derived equations, limits, and the ISO 10068 range."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from avglove import GEL_GLOVE
from avglove.cli import main
from avglove.core.hands import hand_preset
from avglove.errors import FrequencyError
from avglove.metrics.impedance import ImpedanceCheck, ReferenceRange, driving_point, iso10068_range

SHARED_CSV = Path(__file__).resolve().parents[2] / "shared" / "data" / "iso10068-driving-point-impedance.csv"
CENTRES = [10, 12.5, 16, 20, 25, 31.5, 40, 50, 63, 80, 100, 125, 160, 200, 250, 315, 400, 500]


def thesis_impedance_by_hand(p, f_hz):
    """Z of the thesis's hand written out from its three equations of motion (Fig. 3.1a, handle prescribed).

    z_0: -w^2 m_0 X_0 + d_0 X_0 + d_w (X_0 - X_p) = 0
    z_p: -w^2 m_p X_p + d_w (X_p - X_0) + d_1 (X_p - X_f) + d_3 (X_p - 1) = 0
    z_f: -w^2 m_f X_f + d_1 (X_f - X_p) + d_2 (X_f - 1) = 0
    F = d_2 (1 - X_f) + d_3 (1 - X_p) - w^2 (m_tp + m_tf),  Z = F / (i w)
    """
    out = []
    for f in f_hz:
        w = 2 * np.pi * f
        d = {s: p[f"k_{s}"] + 1j * w * p[f"c_{s}"] for s in ("0", "w", "1", "2", "3")}
        a = np.array(
            [
                [d["0"] + d["w"] - w**2 * p["m_0"], -d["w"], 0],
                [-d["w"], d["w"] + d["1"] + d["3"] - w**2 * p["m_p"], -d["1"]],
                [0, -d["1"], d["1"] + d["2"] - w**2 * p["m_f"]],
            ]
        )
        x0, xp, xf = np.linalg.solve(a, np.array([0, d["3"], d["2"]]))
        force = d["2"] * (1 - xf) + d["3"] * (1 - xp) - w**2 * (p["m_tp"] + p["m_tf"])
        out.append(force / (1j * w))
    return np.array(out)


def test_the_thesis_hand_against_its_equations_written_out():
    f = np.geomspace(1.0, 2000.0, 60)
    z = driving_point("thesis", f).Z
    np.testing.assert_allclose(
        z, thesis_impedance_by_hand(GEL_GLOVE, f), rtol=1e-12, err_msg="Z of the thesis's hand"
    )


def test_a_changed_parameter_set_changes_the_thesis_hand():
    params = GEL_GLOVE.replace(k_3=2 * GEL_GLOVE.k_3)
    f = [20.0, 200.0]
    np.testing.assert_allclose(
        driving_point("thesis", f, params).Z, thesis_impedance_by_hand(params, f), rtol=1e-12
    )


def test_batched_designs_equal_one_by_one():
    m_p = np.array([0.5, 1.0, 2.0])
    batched = driving_point("thesis", CENTRES, GEL_GLOVE.replace(m_p=m_p))
    assert batched.Z.shape == (3, 18)
    for i, value in enumerate(m_p):
        one = driving_point("thesis", CENTRES, GEL_GLOVE.replace(m_p=float(value)))
        np.testing.assert_allclose(batched.Z[i], one.Z, rtol=1e-14)


@pytest.mark.parametrize("name", ["thesis", "dong2007-grip", "dong2007-grip-push", "dong2013-x"])
def test_limits_a_spring_at_low_frequency_the_skin_mass_at_high(name):
    hand = hand_preset(name)
    low = driving_point(hand, [1e-3])
    assert low.phase_deg[0] == pytest.approx(-90.0, abs=0.1), name
    values = hand.parameter_values(GEL_GLOVE)
    skin = sum(values[s] for s in hand.palm_skin + hand.finger_skin)
    high = driving_point(hand, [1e5])
    assert high.apparent_mass_kg[0] == pytest.approx(skin, rel=1e-3), name
    assert high.phase_deg[0] == pytest.approx(90.0, abs=1.0), name


def test_quantities_follow_from_z():
    r = driving_point("dong2013-x", [10.0, 100.0])
    w = 2 * np.pi * r.frequency_hz
    np.testing.assert_allclose(r.apparent_mass_kg, np.abs(r.Z) / w, rtol=1e-14)
    np.testing.assert_allclose(r.absorbed_power, r.Z.real / 2, rtol=1e-14)
    assert np.all(r.absorbed_power > 0)  # a damped hand absorbs power at every frequency
    columns = r.columns()
    assert list(columns)[:3] == ["frequency_hz", "modulus_N_s_per_m", "phase_deg"]


def test_power_absorbed_equals_the_power_its_dampers_dissipate():
    """An independent check of Re(Z): 0.5 sum c w^2 |dX|^2 over the hand's dampers, from the solved motion."""
    from avglove.solvers.harmonic import harmonic_response

    hand = hand_preset("dong2007-grip")
    f = np.array([15.0, 80.0, 300.0])
    values = hand.parameter_values()
    response = harmonic_response(hand.model.assemble(values), f)
    w = 2 * np.pi * f
    x = {name: response.dof(name) for name in hand.model.dof_names} | {
        "ground": 0.0,
        "palm_skin": 1.0,
        "finger_skin": 1.0,
    }
    dissipated = sum(
        0.5 * values[link.c[0]] * w**2 * np.abs(x[link.a] - x[link.b]) ** 2 for link in hand.links
    )
    # per unit displacement amplitude: |v|^2 = w^2
    np.testing.assert_allclose(driving_point(hand, f).absorbed_power * w**2, dissipated, rtol=1e-12)


def test_the_shipped_reference_is_the_shared_table():
    if not SHARED_CSV.exists():
        pytest.skip("shared/data is not beside this checkout")
    from importlib import resources

    shipped = resources.files("avglove").joinpath("data/iso10068_impedance.csv").read_text("utf-8")
    assert shipped == SHARED_CSV.read_text("utf-8")


@pytest.mark.parametrize("axis", ["x_h", "y_h", "z_h"])
def test_the_reference_range_is_well_formed(axis):
    r = iso10068_range(axis)
    assert r.frequency_hz.tolist() == CENTRES
    assert np.all(r.modulus_lower <= r.modulus_mean) and np.all(r.modulus_mean <= r.modulus_upper)
    assert np.all(r.phase_lower_deg <= r.phase_mean_deg) and np.all(r.phase_mean_deg <= r.phase_upper_deg)


def test_reference_values_as_tabulated():
    r = iso10068_range("z_h")
    assert (r.modulus_mean[0], r.modulus_lower[0], r.modulus_upper[0]) == (145, 120, 200)
    assert (r.phase_mean_deg[-1], r.phase_lower_deg[-1], r.phase_upper_deg[-1]) == (21, 7, 30)


def test_interpolation_returns_the_centres_and_lies_between():
    r = iso10068_range("x_h")
    again = r.at(r.frequency_hz)
    for name in ReferenceRange._FIELDS:
        np.testing.assert_array_equal(getattr(again, name), getattr(r, name), err_msg=name)
    mid = r.at([np.sqrt(10 * 12.5)])
    assert r.modulus_mean[0] < mid.modulus_mean[0] < r.modulus_mean[1]
    # log-log: the geometric mean of the two centres' moduli at the geometric mean frequency
    assert mid.modulus_mean[0] == pytest.approx(np.sqrt(r.modulus_mean[0] * r.modulus_mean[1]), rel=1e-12)
    with pytest.raises(FrequencyError, match=r"^--freq 9.5 Hz is outside the ISO 10068 reference range"):
        r.at([9.5, 20.0], "--freq")


def test_inside_and_the_excess_outside():
    r = iso10068_range("z_h").at([10.0, 20.0, 40.0])
    check = ImpedanceCheck("made up", r, np.array([100.0, 200.0, 716.0]), np.array([50.0, 30.0, -1.0]))
    assert check.modulus_inside.tolist() == [False, True, False]
    np.testing.assert_allclose(check.modulus_excess, [100 / 120 - 1, 0.0, 716 / 358 - 1])
    assert check.phase_inside.tolist() == [False, True, True]
    np.testing.assert_allclose(check.phase_excess_deg, [5.0, 0.0, 0.0])
    assert check.inside.tolist() == [False, True, False]


def test_impedance_json_per_frequency_and_per_centre(capsys):
    code = main(["impedance", "--hand", "thesis", "--axis", "z_h", "--json"])
    out, err = capsys.readouterr()
    assert code == 0 and err == ""
    data = json.loads(out)
    assert data["axis"] == "z_h" and len(data["frequencies"]) == 18
    first = data["frequencies"][0]
    for key in ("modulus", "phase_deg", "apparent_mass_kg", "inside"):
        assert key in first, key
    z = thesis_impedance_by_hand(GEL_GLOVE, CENTRES)
    np.testing.assert_allclose([row["modulus"] for row in data["frequencies"]], np.abs(z), rtol=1e-12)
    centres = data["iso"]["centres"]
    assert [c["frequency_hz"] for c in centres] == CENTRES
    for c in centres:
        assert c["modulus_inside"] == (c["modulus_lower"] <= c["modulus"] <= c["modulus_upper"])
        assert isinstance(c["inside"], bool)
    assert data["iso"]["modulus_inside"] == sum(c["modulus_inside"] for c in centres)
    assert "ISO 10068:2012" in data["iso"]["source"]


def test_impedance_writes_csv_figure_and_json(tmp_path, capsys):
    out = tmp_path / "z"
    code = main(["impedance", "--hand", "dong2013-x", "--freq", "20", "100", "--out", str(out), "--quiet"])
    capsys.readouterr()
    assert code == 0
    assert sorted(p.name for p in out.iterdir()) == ["impedance.csv", "impedance.json", "impedance.png"]
    rows = list(csv.DictReader((out / "impedance.csv").read_text().splitlines()))
    assert [float(r["frequency_hz"]) for r in rows] == [20.0, 100.0]
    data = json.loads((out / "impedance.json").read_text())
    assert data["axis"] == "x_h" and data["hand"]["name"] == "dong2013-x"


@pytest.mark.parametrize(
    "argv, message",
    [
        (
            ["--freq", "5"],
            "--freq 5 Hz is outside the ISO 10068 reference range: give frequencies from 10 to 500 Hz",
        ),
        (["--freq", "0"], "--freq"),
        (["--axis", "q_h"], "--axis 'q_h' is not allowed"),
    ],
)
def test_impedance_refuses_in_one_line(argv, message, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["impedance", *argv, "--out", str(out)])
    _, err = capsys.readouterr()
    assert code == 2 and len(err.strip().splitlines()) == 1 and message in err, err
    assert not out.exists()


def test_no_iso_allows_any_positive_frequency(capsys):
    code = main(["impedance", "--freq", "5", "2000", "--no-iso", "--json"])
    out, _ = capsys.readouterr()
    assert code == 0
    data = json.loads(out)
    assert [r["frequency_hz"] for r in data["frequencies"]] == [5.0, 2000.0] and "inside" not in data[
        "frequencies"
    ][0]
    assert len(data["iso"]["centres"]) == 18
