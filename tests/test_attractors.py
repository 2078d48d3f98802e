"""Every stable response of a band of the nonlinear absorber: branches from beyond the range, a basin check by
time integration, and the best and worst values over the attractors, each checked against an independent
DOP853 integration (scipy's solve_ivp on equations of motion written out here)."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from avglove.cli.absorber import DEFAULTS
from avglove.core.absorber import AbsorberParameters, with_absorber
from avglove.core.handarm import GLOVED
from avglove.core.model import BASE, Dof, Model, SpringDamper
from avglove.core.parameters import GEL_GLOVE
from avglove.errors import AvgloveError
from avglove.metrics.balanced import covering_response, level_transmissibility
from avglove.metrics.transmissibility import weighted_transmissibility
from avglove.metrics.weighting import band_centre_hz, wh_weighting
from avglove.solvers.balance.attractors import settled_orbits


def _absorber():
    """The CLI's default nonlinear absorber (mu 0.05, 10 Hz, zeta 0.05, k_nl 1e8) on the gel glove."""
    a = AbsorberParameters.tuned(
        GEL_GLOVE.m_H,
        DEFAULTS["mass_ratio"],
        DEFAULTS["tuning_hz"],
        DEFAULTS["damping_ratio"],
        k_nl=DEFAULTS["k_nl"],
    )
    return with_absorber(GLOVED, "nltva"), {**GEL_GLOVE.as_dict(), **a.as_dict()}


@functools.cache
def _medium(level: float):
    """The medium range at ``level`` with the CLI's defaults (its seed too), as ``docs/guide/absorbers.md`` reads it."""
    model, values = _absorber()
    return level_transmissibility(values, "medium", level, model, seed=DEFAULTS["seed"])


def _dop853(model, values, omega, Z_0, state, periods, per_period=256):
    """Positions ``(periods * per_period, n)`` at every sample of ``periods`` forcing periods from ``state`` at
    ``t = 0``, by DOP853 on ``M x'' + C x' + K x + k_nl u^3 (e_a - e_H) = k_b z + c_b z' + m_b z''``."""
    system = model.assemble(values)
    n = model.n_dof
    Minv = np.linalg.inv(system.M)
    a, h = model.index("z_a"), model.index("z_H")

    def rhs(t, s):
        x, v = s[:n], s[n:]
        z = Z_0 * np.cos(omega * t)
        force = (
            system.k_base * z
            - system.c_base * Z_0 * omega * np.sin(omega * t)
            - system.m_base * omega**2 * z
            - system.K @ x
            - system.C @ v
        )
        cubic = values["k_nl"] * (x[a] - x[h]) ** 3
        force[a] -= cubic
        force[h] += cubic
        return np.concatenate([v, Minv @ force])

    T = 2 * np.pi / omega
    t = np.arange(periods * per_period + 1) * T / per_period
    sol = solve_ivp(rhs, (0.0, periods * T), state, method="DOP853", t_eval=t, rtol=1e-10, atol=1e-13)
    assert sol.success, sol.message
    return sol.y[:n, :-1].T, sol.y[:, -1]


def _weighted(x: np.ndarray, f_hz: float, q: int, dof: int, Z_0: float, fundamental: bool) -> float:
    """A band's W_h-weighted acceleration per base amplitude from ``q`` periods of samples: the fundamental
    only, or every component at its own frequency."""
    X = 2 * np.fft.rfft(x[:, dof]) / len(x)
    j = np.arange(len(X))
    f = j * f_hz / q
    keep = (j == q) if fundamental else (j > 0) & (j < len(X) - 1)
    return float(
        np.sqrt(np.sum((np.abs(X[keep]) * (2 * np.pi * f[keep]) ** 2 * wh_weighting(f[keep])) ** 2)) / Z_0
    )


def test_a_linear_oscillator_settles_on_its_one_response_from_any_start():
    one = Model("1-DOF", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    values = {"m": 1.0, "k": 100.0, "c": 4.0}
    starts = np.array([[0.0, 0.0], [3.0, -1.0], [-10.0, 40.0]])
    exact = (100.0 + 20j) / (100.0 - 25.0 + 20j)
    for orbit in settled_orbits(one, values, 5.0, 1.0, starts, np.ones(1)):
        assert orbit.period == 1
        np.testing.assert_allclose(orbit.components[0, 0], exact, rtol=1e-5, err_msg="the fundamental")
        assert np.max(np.abs(orbit.components[1:])) < 1e-9, "a linear response has no other component"


def test_the_starts_are_checked():
    model, values = _absorber()
    with pytest.raises(AvgloveError, match="starts must be finite"):
        settled_orbits(model, values, 100.0, 0.01, np.full((1, 3), 0.0), np.ones(model.n_dof))
    with pytest.raises(AvgloveError, match="max_period"):
        settled_orbits(model, values, 100.0, 0.01, np.zeros((1, 14)), np.ones(7), max_period=0)
    with pytest.raises(AvgloveError, match="starts = -1"):
        level_transmissibility(values, (20, 20), 0.01, model, starts=-1)


def test_the_branches_from_below_find_the_resonant_branch_the_range_ends_miss():
    """Medium range at 10 mm: the range starts at 23.9 Hz, inside the hysteresis between the folds at 19.25 and
    79.9 Hz; followed from a decade below, the resonant branch is found and is stable at bands 14-19."""
    level = _medium(0.01)
    assert level.multi_valued_bands == [14, 15, 16, 17, 18, 19]
    for band in range(14, 20):
        i = band - 14
        balanced = [a for a in level.attractors[i] if a.kind == "balanced"]
        assert len(balanced) == 2 and level.solutions[i] == 2 and level.unstable[i] == 1, band
        resonant = max(balanced, key=lambda a: a.spring_stroke_m)
        assert 7e-3 < resonant.spring_stroke_m < 2.3e-2, "the absorber's stroke on the resonant branch"
    # the resonant branch only at bands 14-17, the lower one elsewhere: the stepped up-sweep, to 1e-4
    bare = {s: np.sqrt(np.sum(level.bare[s] ** 2)) for s in ("palm", "finger")}
    for site, expected in (("palm", 0.67255), ("finger", 1.04128)):
        chosen = []
        for band, attractors in zip(level.bands, level.attractors):
            balanced = sorted(
                (a for a in attractors if a.kind == "balanced"), key=lambda a: a.spring_stroke_m
            )
            chosen.append(balanced[-1 if 14 <= band <= 17 else 0].value[site])
        np.testing.assert_allclose(np.sqrt(np.sum(np.square(chosen))) / bare[site], expected, atol=1e-4)
    # counting every stable response, bands 18-19's resonant solutions included, best and worst spread wider
    for key, printed in (
        ("T_pw_best", 0.6522),
        ("T_pw_worst", 1.0253),
        ("T_fw_best", 1.0131),
        ("T_fw_worst", 1.2938),
    ):
        np.testing.assert_allclose(
            level.values[key], printed, atol=5e-5, err_msg=f"{key} as the guide prints it"
        )
    assert level.values["T_pw_upper"] == level.values["T_pw_worst"]
    np.testing.assert_allclose(
        level.values["T_pw"], 0.98465, atol=1e-5, err_msg="least response: lower branch"
    )


@pytest.mark.parametrize("which", ["best", "worst"])
def test_best_and_worst_match_an_integration_of_the_same_attractors(which):
    """Each band's chosen attractor, integrated by DOP853 from a state on it, gives the range value to 0.5%."""
    level = _medium(0.01)
    model, values = _absorber()
    pick = min if which == "best" else max
    ours, theirs = {"palm": [], "finger": []}, {"palm": [], "finger": []}
    for i, f in enumerate(level.frequency_hz):
        w = 2 * np.pi * f
        for site in ("palm", "finger"):
            a = pick(level.attractors[i], key=lambda a, s=site: a.value[s])
            q = max(a.period, 1)
            x, end = _dop853(model, values, w, 0.01, a.state, q)
            ours[site].append(a.value[site])
            theirs[site].append(_weighted(x, f, q, model.index(site), 0.01, a.kind == "balanced"))
            np.testing.assert_allclose(
                end, a.state, rtol=0, atol=1e-4 * np.max(np.abs(a.state)), err_msg="it stays"
            )
    for site, letter in (("palm", "p"), ("finger", "f")):
        bare = np.sqrt(np.sum(level.bare[site] ** 2))
        value = np.sqrt(np.sum(np.square(theirs[site]))) / bare
        np.testing.assert_allclose(level.values[f"T_{letter}w_{which}"], value, rtol=5e-3, err_msg=site)
        np.testing.assert_allclose(ours[site], theirs[site], rtol=5e-3, err_msg=f"{site} per band")


def test_a_third_subharmonic_is_found_from_rest_and_reported():
    """10 mm at band 16 (39.8 Hz): from rest the response repeats every three forcing periods; the absorber
    moves at 13.3 Hz, about 1.6 mm r.m.s. DOP853 from its state returns after three periods, not after one."""
    level = _medium(0.01)
    assert 16 in level.not_period_1_bands and 16 in level.not_balanced_bands
    band = list(level.bands).index(16)
    rest = [a for a in level.attractors[band] if a.from_rest]
    assert len(rest) == 1 and rest[0].kind == "time series" and rest[0].period == 3
    entry = level.to_dict()["attractors"]["16"]
    assert any(e["subharmonic"] == 3 and e["from_rest"] and e["periodic"] for e in entry)
    model, values = _absorber()
    w = 2 * np.pi * band_centre_hz(16)
    (orbit,) = settled_orbits(
        model, values, w, 0.01, np.zeros((1, 2 * model.n_dof)), np.full(model.n_dof, 0.01)
    )
    assert orbit.period == 3
    a = model.index("z_a")
    np.testing.assert_allclose(
        orbit.frequency_hz[np.argmax(np.abs(orbit.components[:, a]))], 13.27, atol=0.01
    )
    rms = np.sqrt(np.sum(np.abs(orbit.components[:, a]) ** 2) / 2)
    assert 1.5e-3 < rms < 1.7e-3, rms
    x, end = _dop853(model, values, w, 0.01, orbit.state, 3)
    scale = np.max(np.abs(orbit.state))
    np.testing.assert_allclose(end, orbit.state, atol=1e-6 * scale, err_msg="three periods bring it back")
    one_period = x[256]
    assert np.max(np.abs(one_period - orbit.state[: model.n_dof])) > 1e-2 * np.max(
        np.abs(orbit.state[: model.n_dof])
    )
    np.testing.assert_allclose(
        _weighted(x, band_centre_hz(16), 3, model.index("palm"), 0.01, False),
        rest[0].value["palm"],
        rtol=1e-3,
    )


def test_symmetry_breaking_is_refused_by_the_balance_and_described_by_the_time_series():
    """50 mm at bands 10-11: every odd-harmonic solution is unstable (a pitchfork); the settled response has
    even harmonics (a mean offset), which DOP853 from its state keeps."""
    model, values = _absorber()
    level = level_transmissibility(values, (10, 11), 0.05, model, starts=2)
    assert level.bands_without_stable_solution == [10, 11]
    assert level.values["T_pw"] is None and level.values["T_fw"] is None
    for i, f in enumerate(level.frequency_hz):
        (attractor,) = level.attractors[i]
        assert attractor.kind == "time series" and attractor.period == 1 and attractor.asymmetry > 0.05
        x, _ = _dop853(model, values, 2 * np.pi * f, 0.05, attractor.state, 1)
        np.testing.assert_allclose(
            _weighted(x, f, 1, model.index("palm"), 0.05, False), attractor.value["palm"], rtol=1e-3
        )
        a = model.index("z_a")
        X = 2 * np.fft.rfft(x[:, a]) / len(x)
        assert abs(X[2]) > 0.01 * abs(X[1]), "a second harmonic: the symmetry is broken"
    assert 0 < level.values["T_pw_best"] <= level.values["T_pw_worst"]


def test_a_vanishing_level_gives_the_linear_values_and_one_attractor_per_band():
    model, values = _absorber()
    linear = weighted_transmissibility(values, "low", model=with_absorber(GLOVED, "tva"))
    level = level_transmissibility(values, "low", 1e-6, model, starts=2)
    for key in ("T_pw", "T_pw_best", "T_pw_worst", "T_pw_upper"):
        np.testing.assert_allclose(level.values[key], linear.T_pw, rtol=1e-6, err_msg=key)
    np.testing.assert_allclose(level.values["T_fw_best"], linear.T_fw, rtol=1e-6)
    assert level.multi_attractor_bands == [] and all(len(a) == 1 for a in level.attractors)
    assert all(a[0].starts == 3 for a in level.attractors), "every start reaches the one response"


def test_the_basin_check_is_reproducible_and_a_band_has_the_same_starts_in_every_range():
    model, values = _absorber()
    response = covering_response(model, values, ["low", "medium"], 0.005)
    low = level_transmissibility(values, "low", 0.005, model, response=response, seed=3)
    medium = level_transmissibility(values, "medium", 0.005, model, response=response, seed=3)
    again = level_transmissibility(values, "medium", 0.005, model, response=response, seed=3)
    assert medium.to_dict() == again.to_dict()
    shared = low.to_dict()["attractors"]["14"]
    assert shared == medium.to_dict()["attractors"]["14"], "band 14 is in both ranges"
    with pytest.raises(AvgloveError, match="response covers"):
        level_transmissibility(values, "high", 0.005, model, response=response)
