import json

import numpy as np
import pytest

from avglove import (
    BASE,
    GEL_GLOVE,
    GLOVED,
    GROUND,
    UNGLOVED,
    Dof,
    Model,
    ModelError,
    SpringDamper,
    harmonic_response,
    transmissibility,
    weighted_transmissibility,
)
from avglove.core.absorber import AbsorberParameters, with_absorber
from avglove.core.model import CubicSpring, Inerter
from avglove.errors import AvgloveError, ParameterError
from avglove.optimize.settings import OptimizationSettings
from avglove.solvers.balance.continuation import continue_branch
from avglove.solvers.balance.harmonics import hb_residual
from avglove.solvers.balance.periodic import time_steady_state
from avglove.studies.absorber import (
    AbsorberProblem,
    PeakProblem,
    absorber_benefit,
    den_hartog,
    h_inf_optimum,
    optimize_peak,
)


def test_inerter_to_ground_adds_its_inertance_to_the_apparent_mass():
    m, b, k, c = 2.0, 0.7, 5.0e3, 3.0
    with_inerter = Model(
        "i", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c"), Inerter("x", GROUND, inertance="b")]
    )
    heavier = Model("h", [Dof("x", ("m", "b"))], [SpringDamper(BASE, "x", k="k", c="c")])
    f = np.geomspace(0.5, 50, 80)
    values = {"m": m, "b": b, "k": k, "c": c}
    np.testing.assert_allclose(
        harmonic_response(with_inerter.assemble(values), f).X,
        harmonic_response(heavier.assemble(values), f).X,
        rtol=1e-13,
    )
    assert with_inerter.assemble(values).M[0, 0] == m + b


def test_inerter_to_the_base_closed_form():
    """m x'' + b (x'' - z'') + k (x - z) = 0  =>  x / z = (k - w^2 b) / (k - w^2 (m + b))."""
    m, b, k = 1.5, 0.4, 2.0e3
    model = Model("i", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k"), Inerter(BASE, "x", inertance="b")])
    f = np.linspace(0.1, 20, 57)
    w = 2 * np.pi * f
    r = harmonic_response(model.assemble({"m": m, "b": b, "k": k}), f)
    np.testing.assert_allclose(r.X[:, 0], (k - w**2 * b) / (k - w**2 * (m + b)), rtol=1e-12)


@pytest.mark.parametrize(
    "mu, tuning_excess, damping_excess",
    [
        (0.01, 0.0, -0.000467),
        (0.1, 0.000036, -0.004489),
        (0.5, 0.000665, -0.019289),
        (1.0, 0.001959, -0.033037),
    ],
)
def test_den_hartog_against_the_exact_optimum_in_both_conventions(mu, tuning_excess, damping_excess):
    (f_dh, z_dh), (f_h, z_h) = den_hartog(mu), h_inf_optimum(mu)
    assert f_dh == pytest.approx(1 / (1 + mu), rel=1e-15)
    assert den_hartog(mu, "primary")[1] == pytest.approx(np.sqrt(3 * mu / (8 * (1 + mu) ** 3)), rel=1e-14)
    assert den_hartog(mu, "primary")[1] == pytest.approx(z_dh * f_dh, rel=1e-14)
    assert h_inf_optimum(mu, "primary")[1] == pytest.approx(z_h * f_h, rel=1e-14)
    # in the same convention Den Hartog's damping is a little below the exact optimum, his tuning a little above
    assert f_dh / f_h - 1 == pytest.approx(tuning_excess, abs=2e-6)
    assert z_dh / z_h - 1 == pytest.approx(damping_excess, abs=2e-6)
    with pytest.raises(AvgloveError, match="convention = 'x'"):
        den_hartog(mu, "x")


@pytest.mark.parametrize("mu", [0.01, 0.1, 0.5, 1.0])
def test_nsga2_and_a_polish_find_the_exact_minimum_peak(mu):
    tuning, zeta, peak = optimize_peak(mu, n_generations=60)
    f_h, z_h = h_inf_optimum(mu)
    problem = PeakProblem(mu)
    assert np.all((problem.xl < [tuning, zeta]) & ([tuning, zeta] < problem.xu)), "the bounds do not bind"
    assert tuning == pytest.approx(f_h, rel=1e-4) and zeta == pytest.approx(z_h, rel=1e-3)
    exact = problem.peaks(np.array([[f_h, z_h]]), refine=True)[0]
    assert peak == pytest.approx(exact, rel=1e-6) and peak <= exact * (1 + 1e-9)


def _duffing():
    model = Model(
        "duffing",
        [Dof("x", "m")],
        [SpringDamper(BASE, "x", k="k", c="c"), CubicSpring("x", BASE, k_nl="knl")],
    )
    w_n = 2 * np.pi * 10
    return model, {"m": 1.0, "k": w_n**2, "c": 2 * 0.02 * w_n, "knl": 2.5e4}


@pytest.fixture(scope="module")
def duffing_branch():
    model, values = _duffing()
    return model, values, continue_branch(model, values, 5.0, 30.0, Z_0=0.01)


def test_continuation_follows_the_branch_through_two_folds(duffing_branch):
    model, values, branch = duffing_branch
    assert len(branch.folds) == 2
    f_up, f_down = branch.frequency_hz[branch.folds]
    assert f_up > f_down  # hardening: the upper branch bends to higher frequency
    for i in (0, branch.folds[0], len(branch.X) // 2, len(branch.X) - 1):
        residual = hb_residual(model, values, branch.X[i], branch.omega_rad_s[i], 0.01)
        assert np.max(np.abs(residual)) < 1e-8 * np.max(np.abs(branch.X[i])) * values["k"]


@pytest.mark.parametrize("where", ["away", "near the fold", "after the jump"])
def test_harmonic_balance_matches_time_integration(duffing_branch, where):
    model, values, branch = duffing_branch
    fold = branch.folds[0]
    f_fold = branch.frequency_hz[fold]
    upper = np.arange(fold)
    if where == "away":
        i = 10
    elif where == "near the fold":
        i = int(upper[np.argmin(np.abs(branch.frequency_hz[upper] - 0.98 * f_fold))])
    else:
        i = len(branch.X) - 5
    X = branch.X[i]
    settled = time_steady_state(model, values, branch.omega_rad_s[i], 0.01, X)
    assert abs(settled[0]) == pytest.approx(abs(X[0]), rel=0.01), f"{where}: {branch.frequency_hz[i]:.3f} Hz"


def test_nonlinear_absorber_on_the_gloved_hand():
    model = with_absorber(GLOVED, "nltva-inerter")
    absorber = AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 10.0, 0.1, b_a=0.05, k_nl=1e5)
    values = {**GEL_GLOVE.as_dict(), **absorber.as_dict()}
    branch = continue_branch(model, values, 4.0, 40.0, Z_0=0.005)
    i = int(np.argmin(np.abs(branch.frequency_hz - 12.0)))
    settled = time_steady_state(model, values, branch.omega_rad_s[i], 0.005, branch.X[i], settle_periods=40)
    for dof in ("z_a", "z_p", "z_f"):
        k = model.index(dof)
        assert abs(settled[k]) == pytest.approx(abs(branch.X[i, k]), rel=0.01), dof
    linear = continue_branch(with_absorber(GLOVED, "tva-inerter"), values, 4.0, 40.0, Z_0=0.005)
    j = int(np.argmin(np.abs(linear.frequency_hz - 12.0)))
    exact = harmonic_response(
        with_absorber(GLOVED, "tva-inerter").assemble(values), [linear.frequency_hz[j]], 0.005
    )
    np.testing.assert_allclose(linear.X[j], exact.X[0], rtol=1e-9)  # no cubic: the linear solution


def test_an_absorber_on_the_prescribed_base_changes_nothing():
    values = {**GEL_GLOVE.as_dict(), **AbsorberParameters.tuned(3.0, 0.1, 20.0, 0.1).as_dict()}
    f = np.geomspace(2, 500, 60)
    on_base = transmissibility(values, f, model=with_absorber(GLOVED, "tva", attach=BASE))
    plain = transmissibility(GEL_GLOVE, f)
    np.testing.assert_allclose(on_base.palm.relative, plain.palm.relative, rtol=1e-12)
    on_handle = transmissibility(values, f, model=with_absorber(GLOVED, "tva"))
    assert np.max(np.abs(on_handle.palm.relative / plain.palm.relative - 1)) > 0.05


def test_absorber_problem_equals_the_core_metric():
    problem = AbsorberProblem("medium", inerter=True, joint=True)
    rng = np.random.default_rng(4)
    X = problem.xl + rng.random((5, problem.n_var)) * (problem.xu - problem.xl)
    F = problem.evaluate(X)
    absorber = problem.absorber_values(X)
    for k, x in enumerate(X):
        glove = {n: x[j] for j, n in enumerate(problem.space.names) if n in GEL_GLOVE.names()}
        values = {**GEL_GLOVE.replace(**glove).as_dict(), **{n: v[k] for n, v in absorber.items()}}
        w = weighted_transmissibility(
            values, "medium", reference=UNGLOVED, model=with_absorber(GLOVED, "tva-inerter")
        )
        np.testing.assert_allclose(F[k], [w.T_pw, w.T_fw], rtol=1e-10)
    assert problem.space.upper[problem.space.names.index("mass_ratio")] == 0.1


def test_joint_design_is_at_least_as_good_as_the_glove_alone():
    """And the absorbers guide's high-range figures (60 x 100, the report's settings)."""
    b = absorber_benefit("high", OptimizationSettings(pop_size=60, n_generations=100))
    assert b.joint.F[:, 0].min() <= b.glove.F[:, 0].min() * 1.001
    assert b.joint.hypervolume >= b.glove.hypervolume
    assert len(b.rows()) == 4 and set(b.gain) == {"T_pw", "T_fw"}
    assert b.rigid_mass_kg == pytest.approx(0.1 * GEL_GLOVE.m_H) and "rigid on the handle" in b.rows()[3][0]
    assert b.gain_beyond_rigid_mass["T_pw"] == pytest.approx(
        1 - b.joint.F[:, 0].min() / b.rigid.F[:, 0].min()
    )
    least = {route[0]: (round(route[1], 3), round(route[2], 3)) for route in b.rows()}
    assert list(least.values()) == [(0.304, 0.214), (0.709, 0.614), (0.248, 0.171), (0.277, 0.194)], least
    assert [round(100 * b.gain_beyond_rigid_mass[k], 1) for k in ("T_pw", "T_fw")] == [10.7, 12.2]
    assert [round(100 * b.gain[k], 1) for k in ("T_pw", "T_fw")] == [18.6, 20.4]
    _, absorber = b.joint_set2()
    inertia = absorber["m_a"] + absorber["b_a"]
    assert absorber["c_a"] / (2 * np.sqrt(absorber["k_a"] * inertia)) == pytest.approx(0.05, rel=0.01)
    assert np.sqrt(absorber["k_a"] / inertia) / (2 * np.pi) == pytest.approx(254, rel=0.01)


def test_absorber_errors():
    with pytest.raises(ModelError, match="variant = 'magic'"):
        with_absorber(GLOVED, "magic")
    with pytest.raises(ModelError, match="attach = 'z_x'"):
        with_absorber(GLOVED, "tva", attach="z_x")
    with pytest.raises(ParameterError, match="m_a = 0.0 is outside its physical range"):
        AbsorberParameters(m_a=0.0, k_a=1.0, c_a=1.0)
    with pytest.raises(ParameterError, match="k_nl = -1.0"):
        AbsorberParameters(m_a=1.0, k_a=1.0, c_a=1.0, k_nl=-1.0)


def test_the_first_line_says_whether_the_absorber_helps(capsys):
    """At the defaults the absorber raises T_pw and T_fw a little in the medium and high ranges, while its
    mass bolted rigidly on does better in every range (issue 33): the first line says so, with the
    numbers; a design that helps is said to."""
    import json

    from avglove.cli import main

    assert main(["absorber", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    ranges, rigid = data["ranges"], data["rigid_mass_baseline"]["ranges"]
    raised = [
        n for n, e in ranges.items() if not all(e["with"][o] < e["without"][o] for o in ("T_pw", "T_fw"))
    ]
    better = [n for n in ranges if all(rigid[n]["with"][o] < ranges[n]["with"][o] for o in ("T_pw", "T_fw"))]
    assert raised == ["medium", "high"] and better == ["low", "medium", "high"], (raised, better)
    high = ranges["high"]
    assert data["verdict"].startswith("the absorber does not lower both T_pw and T_fw in medium (")
    assert f"high (T_pw {high['with']['T_pw']:.6g} against {high['without']['T_pw']:.6g}" in data["verdict"]
    assert "low (" not in data["verdict"] and "does better in low, medium, high" in data["verdict"]
    assert main(["absorber"]) == 0
    assert capsys.readouterr().out.splitlines()[0] == data["verdict"]
    assert main(["absorber", "--mass-ratio", "0.1", "--tuning-hz", "200", "--json"]) == 0
    other = json.loads(capsys.readouterr().out)
    helps = all(e["with"][o] < e["without"][o] for e in other["ranges"].values() for o in ("T_pw", "T_fw"))
    assert helps and other["verdict"] == "the absorber lowers T_pw and T_fw in every range"


def test_cli_absorber_evaluate_and_optimize(capsys, tmp_path):
    import json

    from avglove.cli import main

    assert (
        main(
            ["absorber", "--variant", "nltva", "--levels", "0.005", "--starts", "2", "--seed", "5", "--json"]
            + ["--out", str(tmp_path)]
        )
        == 0
    )
    data = json.loads(capsys.readouterr().out)
    assert data["variant"] == "nltva" and set(data["ranges"]) == {"low", "medium", "high"}
    level = data["level_dependent"]["ranges"]["medium"]["levels"]["0.005"]
    assert level["basin"]["starts"] == 2 and level["basin"]["seed"] == 5
    assert level["T_pw_best"] <= level["T_pw"] <= level["T_pw_worst"] == level["T_pw_upper"]
    assert level["multi_valued_bands"] == [14, 15], "the resonant branch from below the range (issue 29)"
    first = level["attractors"]["14"][0]
    assert {"kind", "periodic", "subharmonic", "share", "from_rest", "T_p", "T_f"} <= set(first)
    assert set(data["ranges"]["low"]) == {"without", "with"} and "0.005" in data["nonlinear"]
    assert (tmp_path / "absorber.png").exists() and (tmp_path / "absorber_transmissibility.csv").exists()
    assert (
        main(["absorber", "--optimize", "--range", "low", "--pop", "12", "--generations", "4", "--json"]) == 0
    )
    data = json.loads(capsys.readouterr().out)
    assert [r["route"] for r in data["low"]["routes"]] == [
        "optimized glove",
        "absorber on the wheel, gel glove",
        "optimized glove + absorber",
    ]
    assert set(data["low"]["gain_beyond_optimized_glove"]) == {"T_pw", "T_fw"}
    baseline = data["low"]["rigid_mass_baseline"]
    assert set(baseline) >= set(data["low"]["routes"][0]) and baseline["mass_kg"] == pytest.approx(
        0.1 * GEL_GLOVE.m_H
    )
    assert set(baseline["gain_of_the_absorber_beyond_it"]) == {"T_pw", "T_fw"}


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--mass-ratio", "0"], "--mass-ratio '0' is not allowed: a number >= 0.001 and <= 1"),
        (
            ["--optimize", "--max-mass-ratio", "2"],
            "--max-mass-ratio '2' is not allowed: a number > 0.001 and <= 1",
        ),
        (["--variant", "nltva", "--f-range", "30", "10"], "--f-range 30 10 is not allowed: need LO < HI"),
    ],
)
def test_cli_absorber_errors(capsys, argv, message):
    from avglove.cli import main

    code = main(["absorber", *argv])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and message in err and err.count("\n") == 1


def test_a_rigid_mass_is_the_handle_made_heavier_and_zero_is_no_mass():
    from avglove.core.absorber import RIGID_MASS, with_rigid_mass
    from avglove.optimize.problem import GloveProblem
    from avglove.solvers.harmonic import harmonic_response
    from avglove.studies.absorber import RigidMassProblem

    f = np.geomspace(1, 1250, 60)
    rigid = harmonic_response(with_rigid_mass(GLOVED).assemble({**GEL_GLOVE.as_dict(), RIGID_MASS: 0.262}), f)
    heavier = harmonic_response(GLOVED.assemble(GEL_GLOVE.replace(m_H=GEL_GLOVE.m_H + 0.262).as_dict()), f)
    np.testing.assert_allclose(rigid.X, heavier.X, rtol=1e-12, atol=0)
    X = np.vstack([GloveProblem("high").xl, GloveProblem("high").xu])
    np.testing.assert_array_equal(
        RigidMassProblem("high", 0.0).evaluate_designs(X), GloveProblem("high").evaluate_designs(X)
    )
    heavy = RigidMassProblem("high", 0.262).evaluate_designs(X)
    assert np.all(heavy != GloveProblem("high").evaluate_designs(X))


def test_cli_absorber_reports_the_rigid_mass_baseline(capsys):
    from avglove.cli import main

    assert main(["absorber", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    baseline = data["rigid_mass_baseline"]
    assert baseline["mass_kg"] == pytest.approx(data["absorber"]["m_a"]) and set(baseline["ranges"]) == set(
        data["ranges"]
    )
    for name, entry in baseline["ranges"].items():
        assert set(entry) == set(data["ranges"][name]) == {"without", "with"}
        assert entry["without"] == data["ranges"][name]["without"]
        tuned = data["ranges"][name]["with"]["T_pw"] / entry["without"]["T_pw"] - 1
        rigid = 1 - entry["with"]["T_pw"] / entry["without"]["T_pw"]
        assert abs(tuned) < 0.003 and 0.0235 <= rigid <= 0.0475, (
            name,
            tuned,
            rigid,
        )  # the absorbers guide's figures
    assert main(["absorber", "--at", "base", "--json"]) == 0
    base = json.loads(capsys.readouterr().out)["rigid_mass_baseline"]["ranges"]["high"]
    assert base["with"] == base["without"], "a mass on the imposed base changes nothing"


@pytest.mark.parametrize("inertance", [0.0, 0.05])
@pytest.mark.parametrize("attach", ["z_H", BASE])
def test_the_stroke_per_handle_acceleration_is_the_absorbers_own_closed_form(inertance, attach):
    """``(m_a + b_a) r'' + c_a r' + k_a r = -m_a x''`` for ``r = x_a - x``, ``x`` the handle (whatever the host)
    or the imposed base (whose acceleration is the handle's over the bare wheel's handle response)."""
    from avglove.metrics.weighting import band_centre_hz, wh_weighting
    from avglove.studies.absorber import EU_ACTION_VALUE_M_S2, absorber_stroke

    variant = "tva-inerter" if inertance else "tva"
    a = AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 12.0, 0.08, b_a=inertance * GEL_GLOVE.m_H)
    values = {**GEL_GLOVE.as_dict(), **a.as_dict()}
    stroke = absorber_stroke(values, with_absorber(GLOVED, variant, attach=attach), "low", attach=attach)
    w = 2 * np.pi * band_centre_hz(np.arange(6, 15))
    expected = a.m_a / np.abs(a.k_a - (a.m_a + a.b_a) * w**2 + 1j * w * a.c_a)
    if attach == BASE:
        from avglove.solvers.harmonic import harmonic_response

        expected /= np.abs(harmonic_response(GLOVED.assemble(values), w / (2 * np.pi)).dof("z_H"))
    np.testing.assert_allclose(stroke.stroke_per_acceleration, expected, rtol=1e-10)
    np.testing.assert_allclose(
        stroke.handle_acceleration_rms_m_s2, EU_ACTION_VALUE_M_S2 / wh_weighting(w / (2 * np.pi)), rtol=1e-12
    )
    np.testing.assert_allclose(
        stroke.stroke_amplitude_m, np.sqrt(2) * stroke.handle_acceleration_rms_m_s2 * expected, rtol=1e-10
    )


def test_the_stroke_of_a_measured_spectrum_takes_its_bands():
    from avglove.metrics.weighting import nominal_band_centre_hz
    from avglove.studies.absorber import absorber_stroke

    a = AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 10.0, 0.05)
    values = {**GEL_GLOVE.as_dict(), **a.as_dict()}
    f = nominal_band_centre_hz(np.arange(6, 15))
    rms = np.linspace(0.5, 2.0, 9)
    stroke = absorber_stroke(values, with_absorber(GLOVED, "tva"), "low", spectrum=(f[::-1], rms[::-1]))
    np.testing.assert_array_equal(stroke.handle_acceleration_rms_m_s2, rms)
    assert stroke.total_rms_m == pytest.approx(
        np.sqrt(np.sum((rms * stroke.stroke_per_acceleration) ** 2)), rel=1e-12
    )
    with pytest.raises(AvgloveError, match="no row for band 14"):
        absorber_stroke(values, with_absorber(GLOVED, "tva"), "low", spectrum=(f[:-1], rms[:-1]))


def test_static_deflection_balances_the_weight():
    from avglove.studies.absorber import GRAVITY_M_S2, static_deflection

    assert static_deflection(0.2, 800.0) == pytest.approx(0.2 * GRAVITY_M_S2 / 800.0, rel=1e-15)
    d = static_deflection(0.2, 800.0, 1e8)
    assert 800.0 * d + 1e8 * d**3 == pytest.approx(0.2 * GRAVITY_M_S2, rel=1e-12)
    assert 0 < d < 0.2 * GRAVITY_M_S2 / 800.0
    with pytest.raises(AvgloveError, match="static deflection needs"):
        static_deflection(0.2, 0.0)


def test_the_optimizer_keeps_the_damping_ratio_a_damper_can_reach():
    from avglove.metrics.weighting import band_numbers
    from avglove.studies.absorber import MIN_DAMPING_RATIO, absorber_space

    space = absorber_space(band_numbers("high"))
    assert space.lower[space.names.index("zeta_a")] == MIN_DAMPING_RATIO == 0.05
    assert (
        absorber_space(band_numbers("high"), min_damping_ratio=0.01).lower[space.names.index("zeta_a")]
        == 0.01
    )
    with pytest.raises(AvgloveError, match="min_damping_ratio = 0.5 is not allowed"):
        absorber_space(band_numbers("high"), min_damping_ratio=0.5)


def test_cli_absorber_gives_the_designer_stroke_deflection_and_damping(capsys, tmp_path):
    from avglove.cli import main
    from avglove.studies.absorber import static_deflection

    assert main(["absorber", "--damping-ratio", "0.02", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    a = data["absorber"]
    assert data["static_deflection_m"] == pytest.approx(static_deflection(a["m_a"], a["k_a"]), rel=1e-12)
    assert data["damping_ratio"]["within"] is False and data["damping_ratio"]["lower_bound"] == 0.05
    low = data["stroke"]["ranges"]["low"]
    assert low["max_at_hz"] == pytest.approx(10.0, rel=0.01) and len(low["stroke_amplitude_m"]) == 9
    assert main(["absorber", "--damping-ratio", "0.02"]) == 0
    assert "below 0.05, the least an elastomer or a fluid damper reaches" in capsys.readouterr().out
    spectrum = tmp_path / "spectrum.csv"
    from avglove.metrics.weighting import nominal_band_centre_hz

    spectrum.write_text(
        "frequency_hz,acceleration_rms_m_s2\n"
        + "".join(f"{f},1.0\n" for f in nominal_band_centre_hz(np.arange(6, 32)))
    )
    assert main(["absorber", "--handle-spectrum", str(spectrum), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["stroke"]["ranges"]["high"]["handle_acceleration_rms_m_s2"] == [1.0] * 9
    assert (
        main(["absorber", "--optimize", "--range", "high", "--pop", "12", "--generations", "3", "--json"])
        == 0
    )
    set2 = json.loads(capsys.readouterr().out)["high"]["joint_set2_absorber"]
    assert set2["damping_ratio"]["value"] >= 0.05 and set2["damping_ratio"]["within"]
    assert set2["stroke"]["max_stroke_amplitude_m"] > 0 and set2["static_deflection_m"] > 0


@pytest.mark.parametrize(
    "argv, message",
    [
        (
            ["--variant", "nltva", "--harmonics", "4"],
            "--harmonics '4' is not allowed: an odd whole number from 1 to 25",
        ),
        (
            ["--variant", "nltva", "--harmonics", "x"],
            "--harmonics 'x' is not allowed: an odd whole number from 1 to 25",
        ),
        (["--harmonics", "3"], "--harmonics does not apply to --variant tva"),
        (["--starts", "3"], "--starts does not apply to --variant tva"),
        (["--seed", "3"], "--seed does not apply to --variant tva"),
        (["--optimize", "--starts", "3"], "--starts does not apply with --optimize"),
        (
            ["--variant", "nltva", "--starts", "-1"],
            "--starts '-1' is not allowed: a whole number from 0 to 1000",
        ),
        (["--handle-accel", "0"], "--handle-accel '0' is not allowed: a number > 0 and <= 1000 m/s^2"),
        (
            ["--handle-accel", "2", "--handle-spectrum", "x.csv"],
            "--handle-accel does not apply with --handle-spectrum",
        ),
        (
            ["--min-damping-ratio", "0.5"],
            "--min-damping-ratio '0.5' is not allowed: a number >= 0.01 and < 0.5",
        ),
        (["--optimize", "--handle-accel", "2"], "--handle-accel does not apply with --optimize"),
    ],
)
def test_cli_absorber_designer_options_are_checked(capsys, argv, message):
    from avglove.cli import main

    code = main(["absorber", *argv])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and message in err and err.count("\n") == 1, err


def test_cli_absorber_refuses_a_spectrum_without_every_band(capsys, tmp_path):
    from avglove.cli import main

    spectrum = tmp_path / "s.csv"
    spectrum.write_text("frequency_hz,acceleration_rms_m_s2\n16,1.0\n31.5,2.0\n")
    code = main(["absorber", "--handle-spectrum", str(spectrum), "--out", str(tmp_path / "out")])
    out, err = capsys.readouterr()
    assert code == 2 and f"--handle-spectrum '{spectrum}'" in err and "has no row for band" in err
    assert not (tmp_path / "out").exists()
