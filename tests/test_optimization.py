import dataclasses

import numpy as np
import pytest

from avglove import GEL_GLOVE, AvgloveError, ParameterError, weighted_transmissibility
from avglove.optimize.convergence import ParetoArchive, has_converged
from avglove.optimize.nsga2 import range_generator, run_nsga2
from avglove.optimize.problem import GloveProblem
from avglove.optimize.sets import choose_sets
from avglove.optimize.settings import OptimizationSettings
from avglove.optimize.space import DesignSpace


def test_default_space_is_section_5_2(thesis):
    space = DesignSpace.thesis()
    opt = thesis["optimization"]
    assert list(space.names) == opt["variables"]
    np.testing.assert_array_equal(space.lower, opt["lower"])
    np.testing.assert_array_equal(space.upper, opt["upper"])


@pytest.mark.parametrize("range_name", ["low", "medium", "high"])
def test_problem_evaluates_a_population_like_the_core(range_name):
    problem = GloveProblem(range_name)
    rng = np.random.default_rng(5)
    X = problem.xl + rng.random((6, problem.n_var)) * (problem.xu - problem.xl)
    X = np.vstack([X, problem.xl, problem.xu])
    F = problem.evaluate(X)
    assert F.shape == (8, 2)
    for x, f in zip(X, F):
        params = GEL_GLOVE.replace(**dict(zip(problem.space.names, x)))
        w = weighted_transmissibility(params, range_name)
        np.testing.assert_allclose(f, [w.T_pw, w.T_fw], rtol=1e-12, err_msg=f"{range_name} {x}")


def test_other_parameters_keep_the_gel_glove_values():
    problem = GloveProblem("low")
    design = problem.space.designs(np.array([problem.xu]))
    assert design.m_g3[0] == 0.1302 and design.m_g4 == GEL_GLOVE.m_g4 == 0.0651
    assert design.k_s == GEL_GLOVE.k_s and design.m_g1 == GEL_GLOVE.m_g1


def test_hand_arm_variable_resolves_the_reference_per_design():
    space = DesignSpace.from_bounds({"k_6": (1e5, 1e6), "k_3": (3e4, 8e4)})
    problem = GloveProblem("medium", space)
    X = np.array([[2e5, 3e4], [2e5, 8e4]])
    F = problem.evaluate(X)
    for x, f in zip(X, F):
        w = weighted_transmissibility(GEL_GLOVE.replace(k_6=x[0], k_3=x[1]), "medium")
        np.testing.assert_allclose(f, [w.T_pw, w.T_fw], rtol=1e-12)


def test_custom_band_range_and_base():
    base = GEL_GLOVE.replace(k_s=2000.0)
    problem = GloveProblem((18, 26), DesignSpace.from_bounds({"c_6": (10, 200)}), base)
    F = problem.evaluate(np.array([[50.0]]))
    w = weighted_transmissibility(base.replace(c_6=50.0), (18, 26))
    np.testing.assert_allclose(F[0], [w.T_pw, w.T_fw], rtol=1e-12)


@pytest.mark.parametrize(
    "bounds, message",
    [
        ({"k_6": (1e6, 1e5)}, "variable k_6: lower bound 1000000.0 is not below upper bound 100000.0"),
        ({"k_6": (1e5, 1e5)}, "is not below upper bound"),
        ({"k_66": (1.0, 2.0)}, "unknown parameter 'k_66'"),
        ({"m_g3": (0.0, 0.1)}, "m_g3 = 0.0 is outside its physical range"),
        ({"c_6": (-1.0, 1.0)}, "c_6 = -1.0 is outside its physical range"),
        ({"c_6": (1.0, float("inf"))}, "must be finite"),
        ({"c_6": ("a", 1.0)}, "must be two numbers"),
        ({}, "at least one design variable"),
    ],
)
def test_design_space_errors(bounds, message):
    with pytest.raises(ParameterError, match=message.replace("(", r"\(")):
        DesignSpace.from_bounds(bounds)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"pop_size": 0}, "pop_size = 0 is not allowed: it must be a whole number from 2 to 10000"),
        ({"pop_size": -3}, "pop_size = -3"),
        (
            {"n_generations": 0},
            "n_generations = 0 is not allowed: it must be a whole number from 1 to 100000",
        ),
        ({"checkpoint_every": 0}, "checkpoint_every = 0"),
        ({"seed": -1}, "seed = -1 is not allowed"),
        ({"pop_size": 10.5}, "pop_size = 10.5"),
        ({"stop_window": 0}, "stop_window = 0 is not allowed: it must be a whole number from 1 to 100000"),
        (
            {"stop_tolerance": -1e-5},
            "stop_tolerance = -1e-05 is not allowed: it must be a number from 0 to 0.1",
        ),
        ({"stop_tolerance": float("nan")}, "stop_tolerance = nan is not allowed"),
        ({"stop_tolerance": True}, "stop_tolerance = True is not allowed"),
    ],
)
def test_settings_errors(kwargs, message):
    with pytest.raises(AvgloveError, match=message):
        OptimizationSettings(**kwargs)


def test_choose_sets_rules():
    F = np.array([[0.2, 0.9], [0.2, 0.8], [0.45, 0.5], [0.6, 0.2], [0.9, 0.1], [0.95, 0.1]])
    sets = choose_sets(F)
    assert sets["set1"] == 1  # least T_pw, tie broken by T_fw
    assert sets["set3"] == 4  # least T_fw, tie broken by T_pw
    # normalised distances to the ideal: row 2 is (0.333, 0.5), row 3 (0.533, 0.125)
    assert sets["set2"] == 3


def test_archive_keeps_only_non_dominated_unique_points_sorted():
    archive = ParetoArchive(1)
    archive.add(np.array([[1.0], [2.0], [3.0]]), np.array([[0.5, 0.5], [0.4, 0.6], [0.6, 0.6]]))
    archive.add(np.array([[4.0], [2.0]]), np.array([[0.3, 0.9], [0.4, 0.6]]))
    np.testing.assert_array_equal(archive.F, [[0.3, 0.9], [0.4, 0.6], [0.5, 0.5]])
    np.testing.assert_array_equal(archive.X[:, 0], [4.0, 2.0, 1.0])


def test_hypervolume_against_hand_computation():
    result = run_nsga2(GloveProblem("high"), OptimizationSettings(pop_size=10, n_generations=3))
    F = result.F
    ref = np.array(result.reference_point)
    # staircase area of a front sorted by T_pw (T_fw then decreasing)
    keep = np.all(F < ref, axis=1)
    G = F[keep]
    widths = np.diff(np.append(G[:, 0], ref[0]))
    area = np.sum(widths * (ref[1] - G[:, 1]))
    assert result.hypervolume == pytest.approx(area, rel=1e-12)
    assert result.reference_point == (0.5, 0.5)


def test_generators_are_seeded_per_range():
    assert range_generator(1, "low").integers(1 << 30) == range_generator(1, "low").integers(1 << 30)
    assert range_generator(1, "low").integers(1 << 30) != range_generator(2, "low").integers(1 << 30)


def test_same_seed_same_front_different_seed_different_front():
    settings = OptimizationSettings(pop_size=16, n_generations=8, seed=4)
    a = run_nsga2(GloveProblem("high"), settings)
    b = run_nsga2(GloveProblem("high"), settings)
    c = run_nsga2(GloveProblem("high"), OptimizationSettings(pop_size=16, n_generations=8, seed=5))
    np.testing.assert_array_equal(a.X, b.X)
    np.testing.assert_array_equal(a.F, b.F)
    assert a.F.shape != c.F.shape or not np.array_equal(a.F, c.F)
    assert a.n_evaluations == 16 * 8


@pytest.mark.parametrize(
    "history, tolerance, window, expected",
    [
        ([1.0, 2.0, 2.0], 1e-3, 2, False),  # grew by half over the window
        ([1.0, 2.0, 2.0], 1e-3, 1, True),  # no growth over the last one
        ([1.0, 2.0, 2.0], 1e-3, 3, False),  # not yet a whole window
        ([1.0, 1.0, 1.0], 0.0, 1, False),  # tolerance 0: never
        ([0.0, 0.0, 0.0], 0.5, 1, False),  # an empty hypervolume has not converged
        ([1.0, 1.00002, 1.00003], 2e-5, 2, False),  # 3.0e-5 of 1.00003: above 2e-5
        ([1.0, 1.00001, 1.00001], 2e-5, 2, True),  # 1.0e-5: below
    ],
)
def test_the_convergence_rule(history, tolerance, window, expected):
    assert has_converged(history, tolerance, window) is expected


def test_a_run_stops_when_converged_and_says_so():
    """A loose rule stops early: the front is that of the same run cut at that generation."""
    loose = OptimizationSettings(pop_size=12, n_generations=60, seed=3, stop_tolerance=0.05, stop_window=3)
    stopped = run_nsga2(GloveProblem("high"), loose, track_hypervolume=True)
    assert stopped.stop_reason == "converged" and 3 < stopped.generations < 60, stopped.generations
    history = stopped.hypervolume_history
    assert np.all(np.isfinite(history[: stopped.generations])) and np.all(
        np.isnan(history[stopped.generations :])
    )
    g = stopped.generations
    assert history[g - 1] - history[g - 4] < 0.05 * history[g - 1]
    assert not has_converged(history[: g - 1], 0.05, 3), "it stops at the first generation the rule holds"
    assert stopped.n_evaluations == 12 * g and stopped.summary()["stopped"]["reason"] == "converged"
    cut = run_nsga2(GloveProblem("high"), dataclasses.replace(loose, n_generations=g, stop_tolerance=0.0))
    assert cut.stop_reason == "generation limit" and cut.generations == g
    np.testing.assert_array_equal(stopped.F, cut.F)
    assert "no convergence stop" in cut.summary()["stopped"]["rule"]


def test_a_resumed_run_stops_where_the_whole_run_stops(tmp_path, interrupt_at):
    """The hypervolume so far travels in the checkpoint: the window spans the interruption."""
    settings = OptimizationSettings(
        pop_size=12, n_generations=80, seed=3, checkpoint_every=2, stop_tolerance=0.02, stop_window=6
    )
    whole = run_nsga2(GloveProblem("high"), settings)
    assert whole.stop_reason == "converged" and whole.generations > 10, whole.generations
    checkpoint = tmp_path / "checkpoint.npz"
    interrupt_at(GloveProblem("high"), settings, checkpoint, whole.generations - 3)
    resumed = run_nsga2(GloveProblem("high"), settings, checkpoint=checkpoint, resume=True)
    assert (resumed.generations, resumed.stop_reason) == (whole.generations, "converged")
    np.testing.assert_array_equal(resumed.F, whole.F)


def test_interrupted_run_resumes_to_the_same_front(tmp_path, interrupt_at):
    settings = OptimizationSettings(pop_size=16, n_generations=30, seed=2, checkpoint_every=5)
    whole = run_nsga2(GloveProblem("medium"), settings)
    checkpoint = tmp_path / "checkpoint.npz"
    interrupt_at(GloveProblem("medium"), settings, checkpoint, 23)
    assert checkpoint.exists()
    resumed = run_nsga2(GloveProblem("medium"), settings, checkpoint=checkpoint, resume=True)
    np.testing.assert_array_equal(resumed.X, whole.X)
    np.testing.assert_array_equal(resumed.F, whole.F)
    assert resumed.n_evaluations == whole.n_evaluations
    assert not checkpoint.exists()  # removed once complete


def test_checkpoint_of_other_settings_is_refused(tmp_path, interrupt_at):
    checkpoint = tmp_path / "checkpoint.npz"
    interrupt_at(
        GloveProblem("low"),
        OptimizationSettings(pop_size=10, n_generations=10, checkpoint_every=5),
        checkpoint,
        6,
    )
    with pytest.raises(AvgloveError, match=r"was written with other settings \(pop_size\)"):
        run_nsga2(
            GloveProblem("low"),
            OptimizationSettings(pop_size=12, n_generations=10, checkpoint_every=5),
            checkpoint=checkpoint,
            resume=True,
        )
    checkpoint.write_bytes(b"not a checkpoint")
    with pytest.raises(AvgloveError, match="is not an avglove checkpoint"):
        run_nsga2(
            GloveProblem("low"),
            OptimizationSettings(pop_size=10, n_generations=10),
            checkpoint=checkpoint,
            resume=True,
        )


def test_runs_on_several_cores_equal_runs_one_after_the_other():
    from avglove.optimize.runs import plan_ranges, run_many

    small = OptimizationSettings(pop_size=12, n_generations=6)
    jobs = [
        *plan_ranges("high", small, track_hypervolume=True),
        *plan_ranges("medium", small, objectives="vpa"),
        *plan_ranges("low", dataclasses.replace(small, seed=4)),
    ]
    pooled = run_many(jobs, processes=2)
    here = run_many(jobs, processes=1)
    for a, b in zip(pooled, here):
        np.testing.assert_array_equal(a.F, b.F)
        np.testing.assert_array_equal(a.X, b.X)
        assert a.objectives == b.objectives and a.range_name == b.range_name
    np.testing.assert_array_equal(pooled[0].hypervolume_history, here[0].hypervolume_history)
    with pytest.raises(AvgloveError, match="--objectives 'x' is not allowed"):
        plan_ranges("high", small, objectives="x")
