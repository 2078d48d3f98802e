"""Multi-harmonic balance of the nonlinear absorbers: against long time integrations, Floquet stability against
perturbed integrations and an independent monodromy, folds over the whole range, level-dependent T_pw / T_fw."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from avglove.cli.absorber import DEFAULTS
from avglove.core.absorber import AbsorberParameters, with_absorber
from avglove.core.handarm import GLOVED
from avglove.core.parameters import GEL_GLOVE
from avglove.errors import AvgloveError
from avglove.metrics.balanced import level_transmissibility
from avglove.solvers.balance.continuation import continue_branch
from avglove.solvers.balance.floquet import floquet_multipliers
from avglove.solvers.balance.harmonics import _Balance, hb_residual
from avglove.solvers.balance.periodic import periodic_steady_state
from avglove.solvers.balance.response import balance_response

F_RANGE = DEFAULTS["f_range"]


def _absorber(variant: str):
    """The CLI's default absorber (mu 0.05, 10 Hz, zeta 0.05, k_nl 1e8, inertance 0.05 m_H) on the gel glove."""
    inertance = DEFAULTS["inertance_ratio"] * GEL_GLOVE.m_H if "inerter" in variant else 0.0
    absorber = AbsorberParameters.tuned(
        GEL_GLOVE.m_H,
        DEFAULTS["mass_ratio"],
        DEFAULTS["tuning_hz"],
        DEFAULTS["damping_ratio"],
        b_a=inertance,
        k_nl=DEFAULTS["k_nl"],
    )
    return with_absorber(GLOVED, variant), {**GEL_GLOVE.as_dict(), **absorber.as_dict()}


@functools.cache
def _response(variant: str, level: float):
    model, values = _absorber(variant)
    return model, values, balance_response(model, values, *F_RANGE, level)


def _upper_branch_point(branch, fraction: float) -> int:
    """The point of the resonant branch (before its first fold) nearest ``fraction`` of the fold frequency."""
    fold = branch.folds[0]
    return int(np.argmin(np.abs(branch.frequency_hz[:fold] - fraction * branch.frequency_hz[fold])))


# every default level at which the branch folds inside the default range (nltva at 10 mm folds above it)
FOLDING = [
    ("nltva", 0.002),
    ("nltva", 0.005),
    ("nltva-inerter", 0.002),
    ("nltva-inerter", 0.005),
    ("nltva-inerter", 0.01),
]


@pytest.mark.parametrize("fraction", [0.98, 0.995])
@pytest.mark.parametrize("variant, level", FOLDING)
def test_the_balance_matches_a_long_time_integration_near_the_fold(variant, level, fraction):
    model, values, response = _response(variant, level)
    branch = response.branches[0]
    assert len(branch.folds) == 2, "the resonant branch folds twice inside the range"
    i = _upper_branch_point(branch, fraction)
    settled = periodic_steady_state(
        model, values, branch.omega_rad_s[i], level, branch.X_h[i], settle_periods=40, measure_periods=5
    )
    assert settled.drift < 1e-6, f"not settled: the two windows differ by {settled.drift:.2g}"
    for dof in ("z_a", "palm"):
        k = model.index(dof)
        np.testing.assert_allclose(
            abs(settled.fundamental[k]),
            abs(branch.X[i, k]),
            rtol=5e-3,
            err_msg=f"{variant}, Z0 = {level} m, {dof} at {fraction:.1%} of the fold, "
            f"H = {response.harmonics}",
        )
    assert branch.stable[i], "a point of the resonant branch below its fold is stable"


def test_one_harmonic_is_not_enough_near_the_fold():
    """The issue's case: at 98% of the fold the single-harmonic balance is 2-3% off; the default H is not."""
    model, values, response = _response("nltva", 0.005)
    one = continue_branch(model, values, *F_RANGE, 0.005)
    i = _upper_branch_point(one, 0.98)
    settled = periodic_steady_state(model, values, one.omega_rad_s[i], 0.005, one.X[i], settle_periods=150)
    assert settled.drift < 1e-6
    errors = {
        d: abs(settled.fundamental[model.index(d)]) / abs(one.X[i, model.index(d)]) - 1
        for d in ("z_a", "palm")
    }
    assert errors["z_a"] < -0.015 and errors["palm"] < -0.025, errors
    assert response.harmonics >= 5 and response.harmonic_change < 1e-3


def test_the_single_harmonic_balance_is_the_classical_describing_function():
    model, values = _absorber("nltva")
    balance = _Balance(model, values, 0.005, harmonics=1)
    X = np.linspace(1, 2, model.n_dof) * 1e-3 * np.exp(1j * np.linspace(0, 3, model.n_dof))
    y = balance.unknowns(X[None])
    s = balance.system
    w = 2 * np.pi * 12
    U = X[model.index("z_a")] - X[model.index("z_H")]
    expected = (s.K - w**2 * s.M + 1j * w * s.C) @ X - balance.forcing(w)
    cubic = 0.75 * values["k_nl"] * abs(U) ** 2 * U
    expected[model.index("z_a")] += cubic
    expected[model.index("z_H")] -= cubic
    np.testing.assert_allclose(
        balance.harmonics_of(balance.residual(y, w))[0],
        expected,
        rtol=1e-12,
        atol=1e-12 * np.max(np.abs(expected)),
    )


@pytest.mark.parametrize("harmonics", [1, 5])
def test_the_analytic_jacobian_equals_finite_differences(harmonics):
    model, values, response = _response("nltva-inerter", 0.005)
    balance = _Balance(model, values, 0.005, harmonics)
    branch = response.branches[0]
    i = branch.folds[0] - 3
    y = balance.unknowns(branch.X_h[i])
    w = branch.omega_rad_s[i]
    J, dw = balance.jacobian(y, w)
    step = 1e-7 * np.max(np.abs(y))
    numeric = np.column_stack(
        [
            (balance.residual(y + step * e, w) - balance.residual(y - step * e, w)) / (2 * step)
            for e in np.eye(y.size)
        ]
    )
    np.testing.assert_allclose(J, numeric, rtol=1e-5, atol=1e-6 * np.max(np.abs(J)))
    np.testing.assert_allclose(
        dw,
        (balance.residual(y, w + 1e-4) - balance.residual(y, w - 1e-4)) / 2e-4,
        rtol=1e-6,
        atol=1e-8 * np.max(np.abs(dw)),
    )


def test_every_point_solves_the_balance_and_the_stability_changes_at_the_folds():
    model, values, response = _response("nltva", 0.005)
    branch = response.branches[0]
    for i in range(0, len(branch.omega_rad_s), 25):
        residual = hb_residual(model, values, branch.X_h[i], branch.omega_rad_s[i], 0.005)
        assert np.max(np.abs(residual)) < 1e-8 * np.max(np.abs(branch.X_h[i])) * values["k_a"]
    changes = np.flatnonzero(np.diff(branch.stable.astype(int)))
    assert len(changes) == 2
    np.testing.assert_allclose(changes, branch.folds, atol=1, err_msg="stability changes at the folds")
    assert not branch.stable[branch.folds[0] + 1 : branch.folds[1]].any(), "the middle branch is unstable"


def _perturbed_run(model, values, branch, i, level, size):
    """Integrate from the balanced state of point ``i`` displaced by ``size`` of its amplitude; the settled fundamental."""
    n = model.n_dof
    push = np.zeros(2 * n)
    push[model.index("z_a")] = size * np.max(np.abs(branch.X[i]))
    return periodic_steady_state(
        model,
        values,
        branch.omega_rad_s[i],
        level,
        branch.X_h[i],
        perturbation=push,
        settle_periods=200,
        measure_periods=10,
    ).fundamental


@pytest.mark.parametrize("where", ["upper", "middle", "lower"])
def test_unstable_points_leave_the_branch_and_stable_ones_stay(where):
    model, values, response = _response("nltva", 0.005)
    branch = response.branches[0]
    first, second = branch.folds
    i = {"upper": first - 20, "middle": (first + second) // 2, "lower": second + 20}[where]
    assert branch.stable[i] == (where != "middle")
    settled = _perturbed_run(model, values, branch, i, 0.005, 0.02)
    k = model.index("z_a")
    change = abs(abs(settled[k]) / abs(branch.X[i, k]) - 1)
    if where == "middle":
        assert change > 0.1, f"an unstable point stayed ({change:.2%} from the branch)"
    else:
        assert change < 1e-3, f"a stable point left the branch ({change:.2%})"


def test_the_floquet_multipliers_match_an_independent_monodromy():
    """The variational equations integrated with the full nonlinear ones from the settled orbit (DOP853)."""
    model, values, response = _response("nltva", 0.005)
    branch = response.branches[0]
    i = branch.folds[0] - 15
    w, level = branch.omega_rad_s[i], 0.005
    system = model.assemble(values)
    n = model.n_dof
    Minv = np.linalg.inv(system.M)
    a, h = model.index("z_a"), model.index("z_H")
    k_nl = values["k_nl"]

    def rhs(t, s):
        x, v = s[:n], s[n : 2 * n]
        Phi = s[2 * n :].reshape(2 * n, 2 * n)
        z = level * np.cos(w * t)
        force = (
            system.k_base * z
            - system.c_base * level * w * np.sin(w * t)
            - system.m_base * level * w * w * np.cos(w * t)
            - system.K @ x
            - system.C @ v
        )
        u = x[a] - x[h]
        force[a] -= k_nl * u**3
        force[h] += k_nl * u**3
        K_t = system.K.copy()
        for r, c, sign in ((a, a, 1), (h, h, 1), (a, h, -1), (h, a, -1)):
            K_t[r, c] += sign * 3 * k_nl * u**2
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K_t, -Minv @ system.C]])
        return np.concatenate([v, Minv @ force, (A @ Phi).ravel()])

    settled = periodic_steady_state(model, values, w, level, branch.X_h[i], settle_periods=150, harmonics=15)
    h_k = settled.harmonics
    x0 = np.real(np.sum(settled.X_h, axis=0))
    v0 = np.real(np.sum(1j * w * h_k[:, None] * settled.X_h, axis=0))
    period = 2 * np.pi / w
    sol = solve_ivp(
        rhs,
        (0, period),
        np.concatenate([x0, v0, np.eye(2 * n).ravel()]),
        method="DOP853",
        rtol=1e-11,
        atol=1e-14,
    )
    independent = np.sort(np.abs(np.linalg.eigvals(sol.y[2 * n :, -1].reshape(2 * n, 2 * n))))[::-1]
    ours = np.sort(np.abs(floquet_multipliers(model, values, branch.X_h[i], w, level)))[::-1]
    np.testing.assert_allclose(ours[:4], independent[:4], rtol=1e-4, err_msg="the four largest multipliers")


def test_a_fold_above_the_range_is_said_and_both_solutions_are_kept():
    """nltva at 10 mm: the resonant branch from 4 Hz is still rising at 40 Hz, where the lower one also exists."""
    model, values, response = _response("nltva", 0.01)
    up, down = response.branches
    assert up.exit == "top" and len(up.folds) == 0
    assert "two solutions at 40 Hz" in response.end_state and "above the range" in response.end_state
    np.testing.assert_allclose([up.frequency_hz[-1], down.frequency_hz[0]], [40.0, 40.0], rtol=1e-12)
    a = model.index("z_a")
    assert abs(up.X[-1, a]) > 5 * abs(down.X[0, a])
    assert up.stable[-1] and down.stable[0], "both solutions at 40 Hz are stable"
    for branch, j in ((up, -1), (down, 0)):
        settled = periodic_steady_state(
            model, values, branch.omega_rad_s[j], 0.01, branch.X_h[j], settle_periods=40, measure_periods=5
        )
        assert settled.drift < 1e-6
        np.testing.assert_allclose(abs(settled.fundamental[a]), abs(branch.X[j, a]), rtol=5e-3)
    np.testing.assert_allclose(response.folds_hz, down.frequency_hz[down.folds])


def test_harmonics_are_checked():
    model, values = _absorber("nltva")
    for bad in (0, 2, 27, True, 3.0):
        with pytest.raises(AvgloveError, match="harmonics"):
            balance_response(model, values, 4.0, 40.0, 0.005, harmonics=bad)


def test_the_level_dependent_solutions_hold_in_the_time_domain():
    """At 5 mm, bands 12-14 have two stable solutions; a time integration from each stays on it, and the
    transmissibility at the band follows from its palm amplitude."""
    model, values = _absorber("nltva")
    level = level_transmissibility(values, "low", 0.005, model, starts=2)
    assert level.multi_valued_bands == [12, 13, 14]
    assert level.values["T_pw_best"] < level.values["T_pw"] - 0.1, "the resonant branch lowers T_pw at 5 mm"
    assert level.values["T_pw_upper"] == level.values["T_pw_worst"] >= level.values["T_pw"]
    band = list(level.bands).index(13)
    assert level.solutions[band] == 2 and level.unstable[band] == 1
    assert level.spring_stroke_m["upper"][band] > 2 * level.spring_stroke_m["lower"][band]
    w = 2 * np.pi * level.frequency_hz[band]
    p = model.index("palm")
    for which in ("lower", "upper"):
        X_h = level.picked[which][band]
        settled = periodic_steady_state(model, values, w, 0.005, X_h, settle_periods=40, measure_periods=5)
        assert settled.drift < 1e-6, which
        np.testing.assert_allclose(abs(settled.fundamental[p]), abs(X_h[0, p]), rtol=5e-3, err_msg=which)
