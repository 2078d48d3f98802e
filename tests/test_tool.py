"""Hand-held tools: force excitation, the tool model, pulse trains, power, a day of tasks, ``avglove tool``."""

from __future__ import annotations

import io
import json
from contextlib import redirect_stderr, redirect_stdout

import numpy as np
import pytest
import scipy.linalg

from avglove import GEL_GLOVE, GLOVED, GROUND, UNGLOVED, Dof, Model, SpringDamper, harmonic_response
from avglove.cli import main
from avglove.core.absorber import AbsorberParameters
from avglove.core.model import BASE
from avglove.core.tool import HANDLE_DOF, TOOL_DOF, ToolParameters, tool_model
from avglove.errors import AvgloveError, ParameterError
from avglove.excitation import PulseRecord, PulseTrain, RotatingUnbalance, force_spectrum
from avglove.metrics.exposure import daily_exposure_of_tasks
from avglove.metrics.power import BALANCE_RTOL, damper_power
from avglove.metrics.weighting import wh_weighting
from avglove.solvers.time import integrate_forced
from avglove.studies.tool import SITES, ToolConfiguration, tool_response, tool_values

HAMMER = ToolParameters(m_T=5.0, m_hd=0.4, k_h=3e4, c_h=60.0)
ABSORBER = AbsorberParameters.tuned(5.0, 0.1, 40.0, 0.1, b_a=0.2)


def _values(absorber=None):
    return tool_values(GEL_GLOVE.as_dict(), HAMMER, absorber)


def test_a_1_dof_tool_on_a_1_dof_hand_is_the_closed_form():
    """Tool body m_T on a mount (k_h, c_h) to a hand m_H on (k_0, c_0) to the ground: X = F adj(D) / det D."""
    hand = Model(
        "1-DOF hand",
        [Dof(HANDLE_DOF, ("m_H",))],
        [SpringDamper(GROUND, HANDLE_DOF, k="k_0", c="c_0"), SpringDamper(BASE, HANDLE_DOF, k="k_s")],
    )
    model = tool_model(hand)
    m_T, m_hd, k_h, c_h, k_0, c_0, F = 3.0, 0.7, 4e4, 35.0, 2e4, 90.0, 250.0
    system = model.assemble({"m_T": m_T, "m_hd": m_hd, "k_h": k_h, "c_h": c_h, "k_0": k_0, "c_0": c_0})
    f = np.geomspace(1.0, 5000.0, 300)
    X = harmonic_response(system, f, force={"tool": F}).X
    w = 2 * np.pi * f
    link = k_h + 1j * w * c_h
    d11 = link - w**2 * m_T
    d22 = link + k_0 + 1j * w * c_0 - w**2 * m_hd
    det = d11 * d22 - link**2
    np.testing.assert_allclose(X[:, 0], F * d22 / det, rtol=1e-12, err_msg="tool body")
    np.testing.assert_allclose(X[:, 1], F * link / det, rtol=1e-12, err_msg="handle")


@pytest.mark.parametrize("glove", [False, True])
@pytest.mark.parametrize("absorber_on", ["tool", "handle"])
def test_a_force_on_a_named_mass_is_the_dense_solve(glove, absorber_on):
    """(K - w^2 M + i w C) x = F e, solved frequency by frequency with scipy, for glove + mount + absorber."""
    config = ToolConfiguration(
        "c", glove=glove, mounted=True, absorber="tva-inerter", absorber_on=absorber_on
    )
    model = config.model()
    system = model.assemble(_values(ABSORBER))
    f = np.array([0.0, 3.0, 40.0, 123.4, 800.0, 2500.0])
    F = np.array([10.0, 5 - 2j, 100j, 3.0, 1.0, 0.5])
    X = harmonic_response(system, f, force={"tool": F}).X
    e = np.zeros(model.n_dof)
    e[model.index(TOOL_DOF)] = 1.0
    for i, fi in enumerate(f):
        w = 2 * np.pi * fi
        dense = system.K - w**2 * system.M + 1j * w * system.C
        np.testing.assert_allclose(
            X[i], scipy.linalg.solve(dense, F[i] * e), rtol=1e-12, atol=0, err_msg=f"{fi} Hz"
        )


def test_the_base_excited_models_are_unchanged_by_the_force_option():
    system = GLOVED.assemble(GEL_GLOVE)
    f = np.geomspace(4, 1250, 40)
    plain = harmonic_response(system, f).X
    np.testing.assert_array_equal(harmonic_response(system, f, 1.0, force={}).X, plain)
    both = harmonic_response(system, f, 2.0, force={"z_H": 3.0}).X
    only_force = harmonic_response(system, f, force={"z_H": 3.0}).X
    np.testing.assert_allclose(both, 2 * plain + only_force, rtol=1e-12, atol=1e-18)


def test_the_tool_model_replaces_the_pad_by_the_tool():
    for hand in (GLOVED, UNGLOVED):
        mounted, rigid = tool_model(hand), tool_model(hand, mounted=False)
        assert all(BASE not in (link.a, link.b) for link in mounted.links + rigid.links)
        assert mounted.n_dof == hand.n_dof + 1 and rigid.n_dof == hand.n_dof
        assert "m_T" in rigid.dofs[rigid.index(HANDLE_DOF)].mass and "m_H" not in rigid.symbols
        assert {"k_h", "c_h"} <= mounted.symbols and "k_s" not in mounted.symbols
    with pytest.raises(
        ParameterError, match="k_h = -1.0 is outside its physical range: a stiffness must be > 0"
    ):
        ToolParameters(m_T=1.0, m_hd=0.1, k_h=-1.0)


def _static(system, mean):
    e = np.zeros(system.n_dof)
    e[system.model.index("tool")] = 1.0
    return np.linalg.solve(system.K, mean * e)


def _periodic_state(system, train):
    """The state at t = 0 of the periodic orbit, from time integration alone (no series).

    One period from rest gives ``y(T) = Phi 0 + p``; the orbit's start solves ``y = Phi y + p`` with the
    state-transition matrix ``Phi = expm(A T)``: the state after every transient has died.
    """
    n = system.n_dof
    T = train.period_s
    zero = np.zeros(n)
    t = np.array([0.0, T])
    M_inv = np.linalg.inv(system.M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-M_inv @ system.K, -M_inv @ system.C]])
    p = integrate_forced(
        system, "tool", train.value, t, zero, zero, breakpoints=train.breakpoints(T), velocities=True
    )[-1]
    Phi = scipy.linalg.expm(A * T)
    return np.linalg.solve(np.eye(2 * n) - Phi, p)


@pytest.mark.parametrize("shape", ["half-sine", "rectangle"])
def test_a_pulse_train_s_harmonics_equal_a_time_integration(shape):
    """Sum over harmonics vs solve_ivp of the same blows on the periodic orbit (after transients), at the handle."""
    train = PulseTrain(blow_hz=40.0, peak_force_n=800.0, pulse_s=3e-3, shape=shape)
    force = train.harmonics(1500 if shape == "rectangle" else 400)
    config = ToolConfiguration("c", glove=True, mounted=True, absorber="tva", absorber_on="tool")
    system = config.model().assemble(_values(ABSORBER))
    X = harmonic_response(system, force.f_hz, force={"tool": force.amplitude_n}).X
    static = _static(system, force.mean_n)
    w = 2 * np.pi * force.f_hz
    t = np.linspace(0.0, train.period_s, 401)
    series = static[None, :] + np.real(np.exp(1j * np.outer(t, w)) @ X)
    y0 = _periodic_state(system, train)
    n = system.n_dof
    numerical = integrate_forced(
        system, "tool", train.value, t, y0[:n], y0[n:], breakpoints=train.breakpoints(t[-1])
    )
    handle = system.model.index(HANDLE_DOF)
    swing = np.ptp(series[:, handle])
    error = np.max(np.abs(numerical[:, handle] - series[:, handle])) / swing
    assert error < 1e-6, f"{shape}: {error:.2e} of the handle's swing"


@pytest.mark.parametrize("kept", [3, 10, 30, 100])
def test_the_reported_truncation_bound_is_above_the_measured_error(kept):
    train = PulseTrain(blow_hz=40.0, peak_force_n=800.0, pulse_s=3e-3)
    config = ToolConfiguration("c", glove=True, mounted=True)
    full = tool_response(config, _values(), train.harmonics(2000), blow_hz=40.0)
    cut = tool_response(config, _values(), train.harmonics(kept), blow_hz=40.0)
    rest = slice(kept, None)
    for site in SITES:
        a = full.acceleration(site)[rest]
        tail = float(np.sqrt(np.sum(np.abs(wh_weighting(full.force.f_hz[rest]) * a) ** 2) / 2))
        bound = cut.truncation_bound[site]
        assert full.a_hw[site] - cut.a_hw[site] <= tail * (1 + 1e-9) + 1e-15, site
        assert tail <= bound, f"{site}: measured {tail:.3e} above the bound {bound:.3e}"
        assert bound < 100 * tail + 1e-12, f"{site}: the bound {bound:.3e} is not informative ({tail:.3e})"


def test_the_force_truncation_is_the_parseval_rest():
    train = PulseTrain(blow_hz=25.0, peak_force_n=500.0, pulse_s=8e-3)
    many = train.harmonics(20000)
    for n in (5, 50):
        few = train.harmonics(n)
        rest = np.sqrt(np.sum(np.abs(many.amplitude_n[n:]) ** 2) / 2)
        assert few.truncated_rms_n == pytest.approx(rest, rel=1e-3), n


def test_a_record_of_one_period_gives_the_closed_form_series():
    train = PulseTrain(blow_hz=40.0, peak_force_n=800.0, pulse_s=25e-3 / 3)
    N = 2**16
    record = PulseRecord(40.0, train.value(np.arange(N) / (N * 40.0))).harmonics(30)
    np.testing.assert_allclose(record.amplitude_n, train.harmonics(30).amplitude_n, atol=0.02)
    assert record.mean_n == pytest.approx(train.harmonics(1).mean_n, rel=1e-4)
    with pytest.raises(AvgloveError, match="more than a record of 8 samples holds"):
        PulseRecord(40.0, np.ones(8)).harmonics(4)


def test_a_rotating_unbalance_is_one_harmonic_of_m_e_omega_squared():
    rotor = RotatingUnbalance(2e-4, 140.0)
    h = rotor.harmonics()
    assert h.n_harmonics == 1 and h.truncated_rms_n == 0
    assert abs(h.amplitude_n[0]) == pytest.approx(2e-4 * (2 * np.pi * 140.0) ** 2, rel=1e-15)
    t = np.linspace(0, 0.1, 7)
    np.testing.assert_allclose(rotor.value(t), np.real(h.amplitude_n[0] * np.exp(2j * np.pi * 140 * t)))


@pytest.mark.parametrize("where", ["tool", "handle"])
def test_the_power_a_force_delivers_is_what_the_dampers_dissipate(where):
    model = ToolConfiguration(
        "c", glove=True, mounted=True, absorber="tva-inerter", absorber_on=where
    ).model()
    p = damper_power(_values(ABSORBER), np.geomspace(0.5, 5000, 200), model, force_on="tool")
    np.testing.assert_allclose(p.dissipated, p.input, rtol=BALANCE_RTOL, err_msg="input = sum of dampers")
    assert {"c_h", "c_a", "c_6", "c_0"} <= set(p.dampers) and np.all(p.input > 0)


def test_the_shares_of_the_input_power_add_to_one_and_follow_the_treatments():
    force = PulseTrain(40.0, 800.0, 3e-3).harmonics(100)
    config = ToolConfiguration("c", glove=True, mounted=True, absorber="tva")
    r = tool_response(config, _values(ABSORBER), force, blow_hz=40.0)
    assert sum(r.power_share.values()) == pytest.approx(1.0, abs=1e-12)
    assert set(r.power_share) == {"fingers", "palm", "arm", "glove", "mount", "absorber"}
    bare = tool_response(ToolConfiguration("b"), _values(), force, blow_hz=40.0)
    assert set(bare.power_share) == {"fingers", "palm", "arm"}


def test_a_day_of_several_tasks():
    tasks = [("breaker", 12.0, 0.5), ("drill", 7.5, 1.25), ("grinder", 3.2, 3.0)]
    day = daily_exposure_of_tasks(tasks)
    expected = np.sqrt(sum(a**2 * T / 8.0 for _, a, T in tasks))
    assert day.A8 == pytest.approx(expected, rel=1e-12)
    for task, (_, a, T) in zip(day.tasks, tasks, strict=True):
        assert task["points"] == pytest.approx((a / 2.5) ** 2 * T / 8 * 100, rel=1e-12)
    assert day.points == pytest.approx(100 * (day.A8 / 2.5) ** 2, rel=1e-12)
    assert sum(t["share"] for t in day.tasks) == pytest.approx(1.0, abs=1e-12)
    data = day.to_dict()
    assert data["exceeds_action"] and not data["exceeds_limit"] and len(data["tasks"]) == 3
    with pytest.raises(AvgloveError, match="more than a day"):
        daily_exposure_of_tasks([("a", 1.0, 20.0), ("b", 1.0, 5.0)])


def test_measured_tones_are_kept_as_given():
    tones = force_spectrum([40.0, 80.0], [100.0, 50.0])
    r = tool_response(ToolConfiguration("b"), _values(), tones)
    a = r.acceleration("handle")
    assert r.a_hw["handle"] == pytest.approx(np.sqrt(np.sum(np.abs(wh_weighting([40.0, 80.0]) * a) ** 2) / 2))
    assert r.truncation_bound == dict.fromkeys(SITES, 0.0)


def _cli(*argv):
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main([str(a) for a in argv])
    return code, out.getvalue(), err.getvalue()


def test_the_tool_command_s_json(tmp_path):
    code, out, err = _cli(
        "tool", "--tool-mass", "5", "--excitation", "pulse", "--blow-hz", "40", "--peak-force-n", "800",
        "--pulse-ms", "3", "--glove", "gel", "--mount-stiffness", "3e4", "--absorber", "tva", "--json",
        "--out", tmp_path / "run",
    )  # fmt: skip
    assert code == 0, err
    data = json.loads(out)
    assert set(data) == {"configurations", "settings", "day", "versus_bare"}
    assert list(data["configurations"]) == ["bare", "glove", "mount", "absorber", "combined"]
    for name, entry in data["configurations"].items():
        assert {"a_hw_handle", "a_hw_palm", "a_hw_fingers", "A8", "harmonics"} <= set(entry), name
        assert entry["A8"] == pytest.approx(entry["a_hw_handle"] * np.sqrt(2 / 8), rel=1e-12)
        assert entry["harmonics"] == 200
    assert data["configurations"]["mount"]["a_hw_handle"] < data["configurations"]["bare"]["a_hw_handle"]
    for name, day in data["day"].items():  # this tool alone: its A(8) and its points
        assert day["A8"] == pytest.approx(data["configurations"][name]["A8"], rel=1e-12)
        assert day["tasks"][0]["points"] == pytest.approx(
            data["configurations"][name]["exposure_points"], rel=1e-12
        )
    assert json.loads((tmp_path / "run" / "tool.json").read_text()) == data
    assert (
        (tmp_path / "run" / "tool.csv").read_text().startswith("frequency_hz,force_amplitude_n,bare_a_handle")
    )


def test_the_tool_command_s_day_of_several_tasks():
    code, out, err = _cli("tool", "--excitation", "unbalance", "--hours", "3", "--task", "breaker=12:0.5",
                          "drill=7.5:1.25", "--json")  # fmt: skip
    assert code == 0, err
    for name, day in json.loads(out)["day"].items():
        a = json.loads(out)["configurations"][name]["a_hw_handle"]
        tasks = [(a, 3.0), (12.0, 0.5), (7.5, 1.25)]
        assert day["A8"] == pytest.approx(np.sqrt(sum(x**2 * T / 8 for x, T in tasks)), rel=1e-12)
        points = [t["points"] for t in day["tasks"]]
        np.testing.assert_allclose(points, [(x / 2.5) ** 2 * T / 8 * 100 for x, T in tasks], rtol=1e-12)
    code, _, err = _cli("tool", "--task", "x=1:20", "y=1:3")
    assert code == 2 and "--task with --hours 2: 25 hours in all is more than a day" in err, err


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (
            ["--excitation", "unbalance", "--blow-hz", "40"],
            "--blow-hz does not apply to --excitation unbalance",
        ),
        (["--pulse-ms", "30"], "--pulse-ms 30 is longer than a blow period"),
        (["--harmonics", "2000", "--blow-hz", "100"], "must stay below 100000 Hz"),
        (["--excitation", "spectrum"], "needs --force-spectrum"),
        (["--damping-ratio", "0.2"], "--damping-ratio does not apply without --absorber"),
        (["--mount-damping-ratio", "0.2"], "--mount-damping-ratio does not apply without --mount-stiffness"),
        (
            ["--absorber", "tva", "--inertance-ratio", "0.1"],
            "--inertance-ratio does not apply to --absorber tva",
        ),
        (["--absorber", "nltva", "--harmonics", "150"], "a nonlinear absorber is balanced with at most 120"),
        (["--absorber", "tva", "--k-nl", "1e9"], "--k-nl does not apply to --absorber tva"),
        (["--tool-mass", "0"], "--tool-mass '0' is not allowed"),
    ],
)
def test_the_tool_command_refuses_in_one_line(argv, fragment):
    code, out, err = _cli("tool", *argv)
    assert code == 2 and out == "" and err.count("\n") == 1 and fragment in err, err


def _problem(design="mount", glove=False):
    from avglove.studies.tool import ROTARY_TOOL, ToolProblem

    return ToolProblem(ROTARY_TOOL.tool, ROTARY_TOOL.forcing(), design=design, glove=glove)


@pytest.mark.parametrize(("design", "glove"), [("mount", False), ("absorber", False), ("mount", True)])
def test_the_tool_problem_s_batch_is_tool_response_design_by_design(design, glove):
    problem = _problem(design, glove)
    rng = np.random.default_rng(3)
    X = problem.xl + rng.random((5, problem.n_var)) * (problem.xu - problem.xl)
    F = problem.evaluate(X)
    for x, f in zip(X, F, strict=True):
        values = problem.design_values(dict(zip(problem.space.names, x, strict=True)))
        one = tool_response(problem.configuration, values, problem.force)
        np.testing.assert_allclose(f, [one.a_hw["handle"], one.a_hw["fingers"]], rtol=1e-12)


def test_a_mount_is_no_softer_than_the_feed_force_allows():
    from avglove.studies.tool import ROTARY_TOOL, ToolProblem

    problem = ToolProblem(ROTARY_TOOL.tool, ROTARY_TOOL.forcing(), feed_force_n=150.0, max_deflection_m=3e-3)
    assert problem.xl[problem.space.names.index("k_h")] == pytest.approx(150.0 / 3e-3)
    with pytest.raises(AvgloveError, match="needs a mount stiffer than"):
        ToolProblem(ROTARY_TOOL.tool, ROTARY_TOOL.forcing(), feed_force_n=1000.0, max_deflection_m=1e-4)


def test_tool_optimization_is_seeded_and_resumes_to_the_same_front(tmp_path, interrupt_at):
    from avglove.optimize.nsga2 import run_nsga2
    from avglove.optimize.settings import OptimizationSettings

    settings = OptimizationSettings(pop_size=12, n_generations=12, seed=5, checkpoint_every=2)
    whole = run_nsga2(_problem("absorber"), settings)
    again = run_nsga2(_problem("absorber"), settings)
    np.testing.assert_array_equal(again.F, whole.F)
    checkpoint = tmp_path / "checkpoint.npz"
    interrupt_at(_problem("absorber"), settings, checkpoint, 7)
    resumed = run_nsga2(_problem("absorber"), settings, checkpoint=checkpoint, resume=True)
    np.testing.assert_array_equal(resumed.X, whole.X)
    np.testing.assert_array_equal(resumed.F, whole.F)
    untreated = _problem("absorber").untreated
    assert np.all(whole.F[:, 0] < untreated[0]) and np.all(whole.F[:, 1] < untreated[1])


def test_the_tool_command_optimizes_and_resumes(tmp_path):
    argv = ["tool", "--excitation", "unbalance", "--optimize", "mount", "--pop", "8", "--generations", "3",
            "--json", "--quiet", "--out", tmp_path / "run"]  # fmt: skip
    code, out, err = _cli(*argv)
    assert code == 0, err
    data = json.loads(out)
    set2 = data["optimization"]["sets"]["set2"]
    assert data["configurations"]["optimized"]["a_hw_handle"] == pytest.approx(set2["a_hw_handle"], rel=1e-12)
    assert set2["parameters"]["k_h"] >= 100.0 / 5e-3
    assert (tmp_path / "run" / "optimization" / "pareto.csv").exists()
    code, again, err = _cli(*argv, "--resume")
    assert code == 0 and json.loads(again)["optimization"] == data["optimization"], err
    code, _, err = _cli("tool", "--pop", "8")
    assert code == 2 and "--pop does not apply without --optimize" in err


NONLINEAR = AbsorberParameters.tuned(5.0, 0.1, 40.0, 0.1, k_nl=3e9)


def test_a_nonlinear_absorber_under_blows_is_the_settled_time_integration():
    """Every harmonic of the blows balanced together against DOP853 of the full equations, 100 periods on."""
    from scipy.integrate import solve_ivp

    from avglove.solvers.balance.forced import forced_balance

    train = PulseTrain(blow_hz=40.0, peak_force_n=800.0, pulse_s=3e-3)
    force = train.harmonics(100)
    model = ToolConfiguration("c", glove=True, mounted=True, absorber="nltva").model()
    values = _values(NONLINEAR)
    balanced = forced_balance(model, values, 40.0, np.concatenate([[force.mean_n], force.amplitude_n]))
    system, n = model.assemble(values), model.n_dof
    tool, absorber, handle = (model.index(d) for d in ("tool", "z_a", HANDLE_DOF))
    M_inv = np.linalg.inv(system.M)

    def rhs(t, s, inside):
        x, v = s[:n], s[n:]
        f = -system.K @ x - system.C @ v
        f[tool] += train.value(np.array([min(max(t, inside[0]), inside[1])]))[0]
        spring = NONLINEAR.k_nl * (x[absorber] - x[tool]) ** 3
        f[absorber] -= spring
        f[tool] += spring
        return np.concatenate([v, M_inv @ f])

    h = np.arange(balanced.X_h.shape[0])
    w = 2 * np.pi * 40.0
    state = np.concatenate(
        [np.real(balanced.X_h.sum(0)), np.real((1j * w * h[:, None] * balanced.X_h).sum(0))]
    )
    T = train.period_s
    periods = 100
    for p in range(periods):
        for a, b in ((p * T, p * T + train.pulse_s), (p * T + train.pulse_s, (p + 1) * T)):
            margin = 1e-9 * (b - a)
            last = solve_ivp(rhs, (a, b), state, method="DOP853", rtol=1e-11, atol=1e-14, args=((a + margin, b - margin),),
                             dense_output=p == periods - 1)  # fmt: skip
            state = last.y[:, -1]
            if p == periods - 1:
                t = np.linspace(a, b, 40)
                series = np.real(np.exp(1j * np.outer(t, w * h)) @ balanced.dof(HANDLE_DOF))
                swing = np.ptp(
                    np.real(np.exp(1j * np.outer(np.linspace(0, T, 200), w * h)) @ balanced.dof(HANDLE_DOF))
                )
                error = np.max(np.abs(last.sol(t)[handle] - series)) / swing
                assert error < 1e-6, f"{error:.2e} of the handle's swing"
    linear = harmonic_response(system, force.f_hz, force={"tool": force.amplitude_n}).dof(HANDLE_DOF)
    change = np.max(np.abs(balanced.dof(HANDLE_DOF)[1:] - linear)) / np.max(np.abs(linear))
    assert change > 0.05, (
        f"the cubic spring changes the handle by only {change:.1%}: the check would not see it"
    )


def test_a_nonlinear_absorber_s_power_balances_and_its_bound_is_not_claimed():
    from avglove.metrics.power import harmonic_power

    force = PulseTrain(40.0, 800.0, 3e-3).harmonics(60)
    config = ToolConfiguration("c", glove=True, mounted=True, absorber="nltva-inerter")
    values = _values(AbsorberParameters.tuned(5.0, 0.1, 40.0, 0.1, b_a=0.2, k_nl=3e9))
    r = tool_response(config, values, force, blow_hz=40.0)
    p = harmonic_power(r.model, values, force.f_hz, r.X, "tool", force.amplitude_n)
    assert np.sum(p.dissipated) == pytest.approx(np.sum(p.input), rel=1e-10)
    assert r.truncation_bound == dict.fromkeys(SITES) and sum(r.power_share.values()) == pytest.approx(1.0)
    with pytest.raises(AvgloveError, match="needs a periodic force"):
        tool_response(config, values, force_spectrum([40.0, 97.0], [10.0, 5.0]))
