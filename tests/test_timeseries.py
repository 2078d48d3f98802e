"""Exact discretization against scipy.signal.lsim, solve_ivp and the harmonic steady state."""

from dataclasses import dataclass

import numpy as np
import pytest
from scipy import signal

from avglove import (
    BASE,
    GEL_GLOVE,
    GLOVED,
    UNGLOVED,
    AvgloveError,
    Dof,
    Model,
    SpringDamper,
    harmonic_response,
)
from avglove.solvers.timeseries import simulate, simulate_ivp, state_space


@dataclass(frozen=True)
class BaseInerter:
    """A test-only link of inertance ``b`` (kg) to the base: stamps the mass matrix."""

    a: str
    b: str
    inertance: str

    def coefficients(self):
        return {"M": (self.inertance,)}


@pytest.fixture(scope="module")
def noise():
    return np.random.default_rng(11).normal(size=3000)


@pytest.mark.parametrize("model", [UNGLOVED, GLOVED], ids=lambda m: m.name)
@pytest.mark.parametrize("hold, interp", [("foh", True), ("zoh", False)])
def test_matches_scipy_lsim(model, hold, interp, noise):
    system = model.assemble(GEL_GLOVE)
    ss = state_space(system)
    t = np.arange(noise.size) / 5000.0
    r = simulate(system, noise, t_s=t, hold=hold)
    _, y, _ = signal.lsim(
        signal.StateSpace(ss.A, ss.B[:, None], ss.C, ss.D[:, None]), noise, t, interp=interp
    )
    scale = np.max(np.abs(y))
    np.testing.assert_allclose(r.x / scale, y / scale, atol=1e-10, err_msg=f"{model.name} {hold}")


@pytest.mark.parametrize("model", [UNGLOVED, GLOVED], ids=lambda m: m.name)
def test_matches_solve_ivp_on_random_input(model, noise):
    system = model.assemble(GEL_GLOVE)
    u = noise[:300]
    exact = simulate(system, u, fs_hz=5000.0)
    ivp = simulate_ivp(system, u, fs_hz=5000.0, method="RK45")
    scale = np.max(np.abs(exact.x))
    assert np.max(np.abs(exact.x - ivp.x)) / scale < 1e-6


def test_matches_solve_ivp_on_harmonic_input():
    system = GLOVED.assemble(GEL_GLOVE)
    t = np.arange(400) / 4000.0
    u = np.sin(2 * np.pi * 35.0 * t)
    exact, ivp = simulate(system, u, t_s=t), simulate_ivp(system, u, t_s=t, method="DOP853")
    assert np.max(np.abs(exact.x - ivp.x)) / np.max(np.abs(exact.x)) < 1e-6


@pytest.mark.parametrize("kind, factor", [("displacement", 1.0), ("velocity", None), ("acceleration", None)])
def test_harmonic_input_reaches_the_analytical_steady_state(kind, factor):
    """Fed with z, z' or z'' of a cosine, each DOF settles on x, x' or x'' of the harmonic solution."""
    system = UNGLOVED.assemble(GEL_GLOVE)
    f, fs = 40.0, 40000.0
    w = 2 * np.pi * f
    t = np.arange(int(4.0 * fs)) / fs
    base = {
        "displacement": np.cos(w * t),
        "velocity": -w * np.sin(w * t),
        "acceleration": -(w**2) * np.cos(w * t),
    }
    r = simulate(system, base[kind], t_s=t, kind=kind)
    h = harmonic_response(system, [f])
    x = h.displacement(t)[0].T
    expected = {"displacement": x, "velocity": h.velocity(t)[0].T, "acceleration": -(w**2) * x}[kind]
    tail = t > 3.0
    error = np.max(np.abs(r.x[tail] - expected[tail])) / np.max(np.abs(expected[tail]))
    assert error < 2e-5, f"{kind}: {error:.3g}"  # first-order hold of a cosine: (w dt)^2 / 12 = 3e-6


def test_one_dof_static_and_resonant_closed_forms():
    m, k, c = 1.0, (2 * np.pi * 10.0) ** 2, 2.0
    model = Model("1-DOF", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    system = model.assemble({"m": m, "k": k, "c": c})
    r = simulate(system, np.ones(40000), fs_hz=2000.0, kind="displacement")
    assert r.dof("x")[-1] == pytest.approx(1.0, rel=1e-7)  # settles on the base (e^-20 of transient left)
    # impulse-like check: the free response after a short pulse decays at the damped frequency
    zeta = c / (2 * np.sqrt(k * m))
    pulse = np.zeros(8000)
    pulse[1] = 1.0
    x = simulate(system, pulse, fs_hz=2000.0, kind="displacement").dof("x")
    peaks = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] > x[2:])) + 1
    period = np.mean(np.diff(peaks[2:12])) / 2000.0
    assert period == pytest.approx(1 / (10.0 * np.sqrt(1 - zeta**2)), rel=2e-3)


def test_base_inerter_path_matches_the_harmonic_solution():
    """A link stamping M to the base exercises beta_0 (the feedthrough of the base motion)."""
    model = Model(
        "inerter", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c"), BaseInerter(BASE, "x", "b")]
    )
    system = model.assemble({"m": 2.0, "k": 5000.0, "c": 10.0, "b": 0.5})
    assert system.m_base[0] == 0.5 and system.M[0, 0] == 2.5
    f, fs = 12.0, 20000.0
    t = np.arange(int(12 * fs)) / fs  # the transient decays as exp(-t / 0.5 s)
    r = simulate(system, np.cos(2 * np.pi * f * t), t_s=t, kind="displacement")
    expected = harmonic_response(system, [f]).displacement(t)[0, 0]
    tail = t > 11.0
    assert np.max(np.abs(r.dof("x")[tail] - expected[tail])) / np.max(np.abs(expected)) < 1e-4


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"t_s": [0.0, 0.1, 0.3, 0.4]}, "not uniformly spaced"),
        ({"t_s": [0.0, 0.1, 0.1, 0.2]}, "not increasing"),
        ({"t_s": [0.0, 0.2, 0.1, 0.3]}, "not increasing"),
        ({"t_s": [0.0, np.nan, 0.2, 0.3]}, "NaN or infinite"),
        ({"t_s": [0.0, 0.1, 0.2]}, "4 samples but time has 3"),
        ({"fs_hz": -5.0}, "fs_hz = -5.0 is not allowed"),
        ({}, "give the sample times t_s, or the sample rate fs_hz"),
    ],
)
def test_bad_time(kwargs, message):
    with pytest.raises(AvgloveError, match=message):
        simulate(UNGLOVED.assemble(GEL_GLOVE), [0.0, 1.0, 0.0, 1.0], **kwargs)


@pytest.mark.parametrize(
    "u, message",
    [
        ([0.0, np.nan, 1.0], "NaN or infinite sample at index 1"),
        ([0.0, np.inf, 1.0], "NaN or infinite sample at index 1"),
        ([1.0], "at least 2 samples"),
    ],
)
def test_bad_samples(u, message):
    with pytest.raises(AvgloveError, match=message):
        simulate(UNGLOVED.assemble(GEL_GLOVE), u, fs_hz=100.0)


def test_bad_kind_hold_and_batch():
    s = UNGLOVED.assemble(GEL_GLOVE)
    with pytest.raises(AvgloveError, match="kind = 'jerk'"):
        simulate(s, [0.0, 1.0], fs_hz=10.0, kind="jerk")
    with pytest.raises(AvgloveError, match="hold = 'cubic'"):
        simulate(s, [0.0, 1.0], fs_hz=10.0, hold="cubic")
    with pytest.raises(AvgloveError, match="needs one design"):
        simulate(GLOVED.assemble(GEL_GLOVE.replace(k_6=[1e5, 1e6])), [0.0, 1.0], fs_hz=10.0)
