"""Modal analysis, sweeps, the damping study and the 1-DOF approximations against closed forms and the core."""

import numpy as np
import pytest

from avglove import (
    GEL_GLOVE,
    GROUND,
    UNGLOVED,
    AvgloveError,
    Dof,
    Model,
    SpringDamper,
    transmissibility,
)
from avglove.studies.modal import modal_analysis, zone_boundaries
from avglove.studies.parametric import ONE_DOF_MASSES, damping_study, one_dof, sweep


def test_one_dof_modes_are_the_closed_form():
    m, k, c = 2.0, 8.0e4, 40.0
    model = Model("1-DOF", [Dof("x", "m")], [SpringDamper(GROUND, "x", k="k", c="c")])
    modes = modal_analysis(model.assemble({"m": m, "k": k, "c": c}))
    f_n = np.sqrt(k / m) / (2 * np.pi)
    zeta = c / (2 * np.sqrt(k * m))
    assert modes.undamped_hz[0] == pytest.approx(f_n, rel=1e-12)
    assert modes.damped_natural_hz[0] == pytest.approx(f_n, rel=1e-12)
    assert modes.damping_ratio[0] == pytest.approx(zeta, rel=1e-12)
    assert modes.damped_hz[0] == pytest.approx(f_n * np.sqrt(1 - zeta**2), rel=1e-12)


def test_two_dof_undamped_frequencies_are_the_closed_form():
    """ground -k1- m1 -k2- m2: omega^2 roots of m1 m2 w^4 - (m1 k2 + m2 (k1 + k2)) w^2 + k1 k2 = 0."""
    m1, m2, k1, k2 = 1.5, 0.5, 3.0e4, 1.0e4
    model = Model(
        "2-DOF",
        [Dof("a", "m1"), Dof("b", "m2")],
        [SpringDamper(GROUND, "a", k="k1", c="c"), SpringDamper("a", "b", k="k2", c="c")],
    )
    modes = modal_analysis(model.assemble(dict(m1=m1, m2=m2, k1=k1, k2=k2, c=0.0)))
    a, b, c = m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2
    w2 = np.sort([(-b - np.sqrt(b * b - 4 * a * c)) / (2 * a), (-b + np.sqrt(b * b - 4 * a * c)) / (2 * a)])
    np.testing.assert_allclose(modes.undamped_hz, np.sqrt(w2) / (2 * np.pi), rtol=1e-12)
    shapes = modes.shapes
    K = np.array([[k1 + k2, -k2], [-k2, k2]])
    M = np.diag([m1, m2])
    np.testing.assert_allclose(shapes.T @ M @ shapes, np.eye(2), atol=1e-12)  # mass-normalised
    np.testing.assert_allclose(shapes.T @ K @ shapes, np.diag(w2), rtol=1e-10, atol=1e-9 * w2.max())
    np.testing.assert_allclose(modes.damping_ratio, 0.0, atol=1e-12)


def test_hand_arm_modes_match_the_damped_state_matrix():
    system = UNGLOVED.assemble(GEL_GLOVE)
    modes = modal_analysis(system)
    assert len(modes.undamped_hz) == 4 and np.all(np.diff(modes.undamped_hz) > 0)
    lam = 2j * np.pi * modes.damped_hz - 2 * np.pi * modes.damped_natural_hz * modes.damping_ratio
    for value in lam:
        D = system.K + value * system.C + value**2 * system.M
        assert abs(np.linalg.det(D)) / np.prod(np.linalg.norm(D, axis=1)) < 1e-9


def test_zone_boundaries_against_the_thesis():
    b = zone_boundaries(GEL_GLOVE)
    assert b["finger"].boundary_hz == pytest.approx(322.0, rel=1e-3)
    assert b["finger"].natural_hz == pytest.approx(
        np.sqrt(GEL_GLOVE.k_2 / GEL_GLOVE.m_f) / (2 * np.pi), rel=1e-14
    )
    assert b["palm"].boundary_hz == pytest.approx(43.0, rel=0.025)
    assert b["palm"].relative_peak_hz * np.sqrt(2) == pytest.approx(43.0, rel=0.01)
    assert b["finger"].zone(286.6) == "amplification" and b["finger"].zone(350.0) == "isolation"
    assert b["palm"].zone(31.8) == "amplification" and b["palm"].zone(47.8) == "isolation"


@pytest.mark.parametrize("names", ["k_6", ("k_6", "k_7"), "m_g3"])
def test_sweep_equals_the_core_value_by_value(names):
    values = np.array([0.5, 1.0, 3.0]) * GEL_GLOVE[names if isinstance(names, str) else names[0]]
    f = np.geomspace(1, 500, 40)
    r = sweep(names, values, f)
    group = (names,) if isinstance(names, str) else names
    for i, v in enumerate(values):
        one = transmissibility(GEL_GLOVE.replace(**{n: v for n in group}), f)
        # the sweep runs the sparse kernel, the core a dense LU: they round differently (~1e-13)
        np.testing.assert_allclose(r.palm.relative[i], one.palm.relative, rtol=1e-11)
        np.testing.assert_allclose(r.finger.gloved[i], one.finger.gloved, rtol=1e-11)
    assert r.columns()["value"].size == values.size * f.size


def test_sweep_errors():
    with pytest.raises(AvgloveError, match="at least one value"):
        sweep("k_6", [], [10.0])
    with pytest.raises(AvgloveError, match="unknown parameter 'k_60'"):
        sweep("k_60", [1.0], [10.0])


def test_damping_study_values_minima_and_crossings():
    d = damping_study("c_6", "finger")
    assert (d.f_A_hz, d.f_I_hz) == (286.6, 350.0)
    T = transmissibility(GEL_GLOVE.replace(c_6=d.values[123]), [286.6, 350.0]).finger.relative
    np.testing.assert_allclose([d.T_A[123], d.T_I[123]], T, rtol=1e-13)
    assert 50 < d.minima["f_A"] < 2000 and 50 < d.minima["f_I"] < 2000  # c_6*: an interior minimum
    assert np.all(d.T_I < d.T_A)  # the thesis: f_I stays below f_A whatever c_6
    c4 = damping_study("c_4", "finger")
    assert len(c4.crossings) == 2  # c_4*: f_A drops below f_I, then rises above again
    for crossing in c4.crossings:
        T = transmissibility(GEL_GLOVE.replace(c_4=crossing), [286.6, 350.0]).finger.relative
        assert T[0] == pytest.approx(T[1], rel=2e-3)
    assert damping_study("c_7", "palm").minima["f_I"] is not None  # c_7*
    with pytest.raises(AvgloveError, match="site = 'thumb'"):
        damping_study("c_6", "thumb")


@pytest.mark.parametrize("site", ["finger", "palm"])
def test_one_dof_is_the_closed_form(site):
    masses, k, c = ONE_DOF_MASSES[site]
    m = sum(GEL_GLOVE[name] for name in masses)
    f = np.geomspace(1, 1250, 300)
    w = 2 * np.pi * f
    closed = np.abs(GEL_GLOVE[k] + 1j * w * GEL_GLOVE[c]) / np.abs(
        GEL_GLOVE[k] - w**2 * m + 1j * w * GEL_GLOVE[c]
    )
    np.testing.assert_allclose(one_dof(site, f), closed, rtol=1e-12)


def test_one_dof_choice_reproduces_the_thesis_observation():
    """Sec. 5.1: the palm's 1-DOF model is fair over 400-1250 Hz, the finger's is not."""
    f = np.geomspace(400, 1250, 100)
    T = transmissibility(GEL_GLOVE, f)
    error = {
        s: np.sqrt(np.mean(np.log10(one_dof(s, f) / T.site(s).relative) ** 2)) for s in ("palm", "finger")
    }
    assert error["palm"] < 0.15 < error["finger"]


def test_one_dof_batch_over_k7():
    k7 = np.array([1e5, 1e6])
    t = one_dof("palm", [800.0], GEL_GLOVE.replace(k_7=k7))
    assert t.shape == (2, 1) and t[0, 0] < t[1, 0]  # softer transmits less above resonance
