"""Vibration power absorption: power balance, closed forms, an independent dense solve, the CLI."""

import json

import numpy as np
import pytest

from avglove import GEL_GLOVE
from avglove.cli import main
from avglove.core.absorber import with_absorber
from avglove.core.handarm import GLOVED, UNGLOVED
from avglove.core.model import BASE, Dof, Model, SpringDamper
from avglove.errors import AvgloveError, ModelError
from avglove.metrics.power import (
    BALANCE_RTOL,
    DEFAULT_GROUPS,
    damper_power,
    vibration_power,
    vpa_transmissibility,
)
from avglove.metrics.weighting import band_centre_hz, band_numbers
from avglove.optimize.problem import VPAProblem

F_HZ = np.geomspace(1.0, 1250.0, 200)
ABSORBER = {"m_a": 0.26, "k_a": 6.5e5, "c_a": 40.0, "b_a": 0.02}


@pytest.mark.parametrize(
    "model, extra",
    [(UNGLOVED, {}), (GLOVED, {}), (with_absorber(GLOVED, "tva-inerter"), ABSORBER)],
    ids=["ungloved", "gloved", "tva-inerter"],
)
def test_the_input_power_equals_the_sum_of_every_dampers_dissipation(model, extra):
    p = damper_power({**GEL_GLOVE.as_dict(), **extra}, F_HZ, model)
    np.testing.assert_allclose(
        p.dissipated, p.input, rtol=BALANCE_RTOL, atol=0, err_msg=f"{model.name}: power balance"
    )
    assert np.all(p.input > 0)
    if extra:
        assert "c_a" in p.dampers and np.all(p.dampers["c_a"] > 0)


@pytest.mark.parametrize("zeta", [0.02, 0.2, 1.5])
def test_a_base_excited_oscillator_matches_its_closed_form(zeta):
    m, k = 1.3, 5.0e4
    c = 2 * zeta * np.sqrt(k * m)
    one = Model("1-DOF", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    p = damper_power({"m": m, "k": k, "c": c}, F_HZ, one)
    omega = 2 * np.pi * F_HZ
    r = omega / np.sqrt(k / m)
    relative = (
        r**2 / np.sqrt((1 - r**2) ** 2 + (2 * zeta * r) ** 2) / omega**2
    )  # |X - Z| per unit acceleration
    np.testing.assert_allclose(p.dampers["c"][0], 0.5 * c * omega**2 * relative**2, rtol=1e-12, atol=0)
    np.testing.assert_allclose(p.input[0], p.dampers["c"][0], rtol=1e-12)


def test_damper_powers_match_an_independent_dense_solve():
    values = GEL_GLOVE.as_dict()
    p = damper_power(values, F_HZ, GLOVED)
    system = GLOVED.assemble(values)
    omega = 2 * np.pi * F_HZ
    A = (
        system.K[None]
        + 1j * omega[:, None, None] * system.C[None]
        - omega[:, None, None] ** 2 * system.M[None]
    )
    b = (
        system.k_base[None]
        + 1j * omega[:, None] * system.c_base[None]
        - omega[:, None] ** 2 * system.m_base[None]
    )
    X = np.linalg.solve(A, b[..., None])[..., 0] * (-1 / omega[:, None] ** 2)  # per unit base acceleration
    names = GLOVED.dof_names
    Z = -1 / omega**2
    expected = {
        "c_3": values["c_3"] * np.abs(X[:, names.index("z_p")] - X[:, names.index("z_tp")]) ** 2,
        "c_4": values["c_4"] * np.abs(X[:, names.index("z_p")] - X[:, names.index("z_f")]) ** 2,
        "c_s": values["c_s"] * np.abs(X[:, names.index("z_H")] - Z) ** 2,
        "c_0": values["c_0"] * np.abs(X[:, names.index("z_0")]) ** 2,
    }
    for symbol, value in expected.items():
        np.testing.assert_allclose(p.dampers[symbol][0], 0.5 * omega**2 * value, rtol=1e-10, err_msg=symbol)
    # a link with c_1 + c_4 in parallel splits its power in proportion to them
    np.testing.assert_allclose(
        p.dampers["c_1"][0] / p.dampers["c_4"][0], values["c_1"] / values["c_4"], rtol=1e-12
    )


def test_groups_ratios_and_json_form():
    r = vibration_power(f_hz=[8.0, 63.0, 500.0])
    data = r.to_dict()
    assert set(data) == {"frequency_hz", "input", "groups"} and set(data["input"]) == {"ungloved", "gloved"}
    assert set(data["groups"]) == {"fingers", "palm", "arm", "glove", "pad"}, "no absorber in the plain model"
    assert set(data["groups"]["glove"]) == {"gloved"}, "the glove has no ungloved value and no ratio"
    fingers = r.group("fingers")
    np.testing.assert_allclose(fingers["ratio"], fingers["gloved"] / fingers["ungloved"], rtol=1e-15)
    total = sum(np.asarray(r.group(n)["gloved"]) for n in data["groups"])
    np.testing.assert_allclose(total, r.gloved.input[0], rtol=1e-10, err_msg="the groups hold every damper")
    with pytest.raises(AvgloveError, match="not damping coefficients"):
        vibration_power(f_hz=[8.0], groups={"x": ("c_9",)})
    with pytest.raises(ModelError, match="cubic springs"):
        damper_power({**GEL_GLOVE.as_dict(), **ABSORBER, "k_nl": 1e6}, [8.0], with_absorber(GLOVED, "nltva"))


def test_band_forms_and_the_vpa_objective_agree():
    r = vibration_power(bands="high")
    flat = vpa_transmissibility(r, "flat", "high")
    palm = flat["groups"]["palm"]
    assert palm["gloved_total_w"] == pytest.approx(2 * np.sum(r.group("palm")["gloved"]), rel=1e-14)
    assert palm["transmissibility"] == pytest.approx(
        palm["gloved_total_w"] / palm["ungloved_total_w"], rel=1e-15
    )
    wh = vpa_transmissibility(r, "wh", "high")
    assert wh["groups"]["palm"]["transmissibility"] != pytest.approx(palm["transmissibility"], rel=1e-3)
    problem = VPAProblem("high")
    X = np.array([[GEL_GLOVE[n] for n in problem.space.names]])
    F = problem.evaluate_designs(X)
    np.testing.assert_allclose(
        F[0], [palm["transmissibility"], flat["groups"]["fingers"]["transmissibility"]], rtol=1e-12
    )
    np.testing.assert_allclose(r.frequency_hz, band_centre_hz(band_numbers("high")))


def test_cli_power_json_table_and_files(capsys, tmp_path):
    assert main(["power", "--range", "medium", "--json", "--out", str(tmp_path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data == json.loads((tmp_path / "power.json").read_text())
    assert data["settings"]["groups"] == {k: list(v) for k, v in DEFAULT_GROUPS.items()}
    assert "W per (m/s^2)^2" in data["settings"]["unit"] and data["settings"]["spectrum"] == "flat"
    assert set(data["range"]["groups"]["palm"]) >= {"ungloved_total_w", "gloved_total_w", "transmissibility"}
    assert (tmp_path / "power.csv").read_text().splitlines()[0].startswith("frequency_hz,input_ungloved")
    assert main(["power", "--freq", "16", "250"]) == 0
    assert "palm ratio" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--freq", "10", "--spectrum", "wh"], "--spectrum does not apply with --freq"),
        (["--freq", "0"], "--freq '0' is not allowed: a number >= 0.01"),
        (["--freq", "1e-320"], "--freq '1e-320' is not allowed: a number >= 0.01"),
        (["--range", "mid"], "--range 'mid' is not allowed"),
        (["--freq", "10", "--range", "low"], "not allowed with argument"),
        ([], "one of the arguments --freq --range is required"),
    ],
)
def test_cli_power_errors(capsys, argv, message):
    code = main(["power", *argv])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and message in err and err.count("\n") == 1, err


def test_a_measured_spectrum_is_carried_to_the_base(tmp_path, capsys):
    from avglove.metrics.power import measured_band_spectrum
    from avglove.metrics.weighting import nominal_band_centre_hz
    from avglove.solvers.harmonic import harmonic_response

    bands = band_numbers("high")
    nominal = nominal_band_centre_hz(bands)
    r = vibration_power(bands="high")
    flat = vpa_transmissibility(r, "flat", "high")
    doubled = vpa_transmissibility(
        r, measured_band_spectrum(GEL_GLOVE, nominal, np.full(9, 2.0), "high", at="base"), "high"
    )
    assert doubled["groups"]["palm"]["gloved_total_w"] == pytest.approx(
        4 * flat["groups"]["palm"]["gloved_total_w"], rel=1e-14
    )
    # the handle moving as the ungloved model moves it under 1 m/s^2 at the base is the flat spectrum
    handle = np.abs(
        harmonic_response(UNGLOVED.assemble(GEL_GLOVE.as_dict()), band_centre_hz(bands)).dof("z_H")
    )
    np.testing.assert_allclose(measured_band_spectrum(GEL_GLOVE, nominal, handle, "high"), 1.0, rtol=1e-12)
    csv = tmp_path / "spectrum.csv"
    csv.write_text(
        "frequency_hz,acceleration_rms_m_s2\n"
        + "".join(f"{f},{float(a)!r}\n" for f, a in zip(nominal, handle))
    )
    assert main(["power", "--range", "high", "--measured", str(csv), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(data["settings"]["measured"]["base_band_rms_m_s2"], 1.0, rtol=1e-12)
    assert data["range"]["groups"]["palm"]["transmissibility"] == pytest.approx(
        flat["groups"]["palm"]["transmissibility"], rel=1e-12
    )
    short = tmp_path / "short.csv"
    short.write_text("frequency_hz,acceleration_rms_m_s2\n200,1\n250,1\n")
    assert main(["power", "--range", "high", "--measured", str(short)]) == 2
    assert "has no row for band 25" in capsys.readouterr().err
    assert main(["power", "--range", "high", "--at", "base"]) == 2
    assert "--at does not apply without --measured" in capsys.readouterr().err
