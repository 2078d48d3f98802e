"""A hand identified from a measured driving-point impedance: fitted back, against ISO 10068, and refused input."""

from __future__ import annotations

import json

import numpy as np
import pytest

from avglove.cli import main
from avglove.core.hands import get_hand, load_hand
from avglove.errors import AvgloveError
from avglove.metrics.impedance import driving_point, iso10068_range
from avglove.studies.fit import ImpedanceMeasurement, fit_hand, hand_fit_space
from avglove.studies.samples import sample_path


def test_a_hand_is_fitted_back_from_its_own_impedance():
    truth = get_hand("dong2007-grip").replace(k1=4000.0, c2=30.0, k3=35000.0, M2=0.1)
    z = driving_point(truth, np.geomspace(10, 500, 25))
    data = ImpedanceMeasurement(z.frequency_hz, z.modulus, z.phase_deg)
    fit = fit_hand(data, "dong2007-grip", params=["k1", "c2", "k3", "M2"], starts=3, candidates=512)
    np.testing.assert_allclose(fit.values, [4000.0, 30.0, 35000.0, 0.1], rtol=1e-6, err_msg="fitted back")
    assert fit.residual_rms_log10 < 1e-8
    # the fitted hand's file carries every value: the fitted ones and the rest of the preset's
    assert fit.hand.values["k1"] == pytest.approx(4000.0, rel=1e-6) and fit.hand.values["k4"] == 190041.0


def test_noise_gives_intervals_that_hold_the_truth_and_weights_are_read():
    truth = get_hand("dong2013-x")
    z = driving_point(truth)
    rng = np.random.default_rng(3)
    modulus = z.modulus * 10 ** (0.01 * rng.standard_normal(z.modulus.size))
    phase = z.phase_deg + 1.0 * rng.standard_normal(z.modulus.size)
    data = ImpedanceMeasurement(
        z.frequency_hz, modulus, phase, modulus_std=0.01 * np.log(10) * modulus, phase_std_deg=np.ones(18)
    )
    fit = fit_hand(data, truth, params=["K2", "C2", "K4"], starts=3, candidates=512)
    assert fit.goodness.weighted and fit.goodness.model_adequate
    for name, (lo, hi) in zip(fit.names, fit.ci95):
        assert lo <= truth.values[name] <= hi, name


def test_the_iso_mean_gives_a_thesis_topology_hand_inside_the_range(tmp_path, capsys):
    """The acceptance: fit-hand on the ISO z_h mean writes a hand whose |Z| lies inside the range at all 18."""
    out = tmp_path / "fitted"
    code = main(
        ["fit-hand", "--measured", str(sample_path("impedance-z")), "--out", str(out), "--quiet", "--json"]
    )
    stdout, err = capsys.readouterr()
    assert code == 0, err
    data = json.loads(stdout)
    assert data["iso"]["axis"] == "z_h" and data["iso"]["modulus_inside"] == 18
    assert sorted(p.name for p in out.iterdir()) == [
        "fit-hand.csv",
        "fit-hand.json",
        "fit-hand.png",
        "hand.toml",
    ]
    hand = load_hand(out / "hand.toml")
    check = driving_point(hand).check()
    assert bool(np.all(check.modulus_inside))
    reference = iso10068_range("z_h")
    # close to the mean it was fitted to (a few per cent), not merely inside
    np.testing.assert_allclose(check.modulus, reference.modulus_mean, rtol=0.06)
    # the written hand is a hand every command reads
    code = main(["weighted", "--hand", str(out / "hand.toml"), "--range", "medium", "--json"])
    stdout, _ = capsys.readouterr()
    assert code == 0 and json.loads(stdout)["medium"]["hand"] == "thesis-fitted"


def test_the_space_of_a_hand():
    hand = get_hand("dong2013-x")
    space = hand_fit_space(hand)
    assert space.names == hand.symbols
    np.testing.assert_allclose(space.lower * 3, [hand.values[n] for n in space.names])
    with pytest.raises(AvgloveError, match="has no parameter 'k_6'"):
        hand_fit_space(hand, ["k_6"])
    with pytest.raises(AvgloveError, match="bounds 5 to 1 are not allowed"):
        hand_fit_space(hand, ["K0"], {"K0": (5.0, 1.0)})


@pytest.mark.parametrize(
    "text, argv, message",
    [
        ("frequency_hz,modulus\n10,100\n20,120\n", [], "phase_deg"),
        ("frequency_hz,modulus,phase_deg\n10,100,30\n5,120,20\n", [], "frequency_hz must increase"),
        (
            "frequency_hz,modulus,phase_deg\n10,-100,30\n20,120,20\n",
            [],
            "modulus -100 (row 1) is not allowed",
        ),
        (
            "frequency_hz,modulus,phase_deg\n10,100,300\n20,120,20\n",
            [],
            "phase_deg 300 (row 1) is not allowed",
        ),
        (
            "frequency_hz,modulus,phase_deg\n10,100,30\n20,120,20\n",
            [],
            "4 measured values for 15 fitted parameters",
        ),
        (None, ["--params", "k_9"], "--params k_9: params: hand 'thesis' has no parameter 'k_9'"),
        (None, ["--params", "k_0", "--bounds", "k_0=5,1"], "--bounds 'k_0=5,1' is not allowed"),
        (None, ["--bounds", "k_0"], "give NAME=LO,HI, e.g. k1=1e3,1e4"),
        (None, ["--hand", "dong2013-x", "--set", "m_p=2"], "does not use 'm_p'"),
        (None, ["--name", " "], "--name ' ' is not allowed"),
    ],
)
def test_bad_input_is_refused_in_one_line_and_nothing_is_written(text, argv, message, tmp_path, capsys):
    measured = tmp_path / "z.csv"
    if text is None:
        measured.write_text(sample_path("impedance-z").read_text())
    else:
        measured.write_text(text)
    out = tmp_path / "out"
    code = main(["fit-hand", "--measured", str(measured), "--out", str(out), *argv])
    _, err = capsys.readouterr()
    assert code == 2 and len(err.strip().splitlines()) == 1 and message in err, err
    assert not out.exists()
