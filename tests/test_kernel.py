"""The structure-aware kernel against the core solver and closed forms, on both executors."""

import itertools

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
    ParameterError,
    SpringDamper,
    harmonic_response,
    weighted_transmissibility,
)
from avglove.metrics.designs import evaluate_designs, site_responses
from avglove.optimize.space import DesignSpace
from avglove.solvers.kernel import HAVE_NUMBA, compile_program, solve_outputs

BACKENDS = [
    "numpy",
    pytest.param("numba", marks=pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")),
]
SPACE = DesignSpace.thesis()


def random_designs(n, seed=0):
    rng = np.random.default_rng(seed)
    return SPACE.lower + rng.random((n, SPACE.lower.size)) * (SPACE.upper - SPACE.lower)


def corners():
    """Every corner of the nine-variable box (512 designs)."""
    return np.array(
        [
            [SPACE.lower[j] if bit == 0 else SPACE.upper[j] for j, bit in enumerate(bits)]
            for bits in itertools.product((0, 1), repeat=SPACE.lower.size)
        ]
    )


def dense_reference(X, f):
    h = harmonic_response(GLOVED.assemble(SPACE.designs(X)), f, check_singular=False)
    return h.dof("palm"), h.dof("finger")


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("designs", ["random", "corners"])
def test_responses_equal_the_dense_solver(backend, designs):
    X = random_designs(300) if designs == "random" else corners()
    f = np.geomspace(1.0, 2000.0, 25)
    x = site_responses(SPACE.designs(X).as_dict(), len(X), f, backend=backend)
    palm, finger = dense_reference(X, f)
    np.testing.assert_allclose(x["palm"], palm, rtol=1e-10, err_msg=f"{backend} {designs} palm")
    np.testing.assert_allclose(x["finger"], finger, rtol=1e-10, err_msg=f"{backend} {designs} finger")


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("range_name", ["low", "medium", "high"])
def test_objectives_equal_the_core_metric(backend, range_name):
    X = np.vstack([random_designs(50, seed=3), corners()[::37]])
    e = evaluate_designs(X, SPACE.names, range_name, backend=backend)
    w = weighted_transmissibility(SPACE.designs(X), range_name)
    np.testing.assert_allclose(e.T_pw, w.T_pw, rtol=1e-10)
    np.testing.assert_allclose(e.T_fw, w.T_fw, rtol=1e-10)


@pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")
def test_both_executors_agree_and_chunks_do_not_matter():
    X = random_designs(1000, seed=9)
    a = evaluate_designs(X, backend="numpy", chunk_size=1000, responses=True)
    b = evaluate_designs(X, backend="numba", chunk_size=333, responses=True)
    np.testing.assert_allclose(a.F, b.F, rtol=1e-12)
    np.testing.assert_allclose(a.palm, b.palm, rtol=1e-12)
    c = evaluate_designs(X, backend="numba", chunk_size=1000)
    np.testing.assert_allclose(b.F, c.F, rtol=1e-13)


@pytest.mark.parametrize("backend", BACKENDS)
def test_hand_arm_variables_solve_the_reference_per_design(backend):
    X = np.array([[2e5, 3e4], [2e5, 8e4], [9e5, 5.5e4]])
    e = evaluate_designs(X, ["k_6", "k_3"], "medium", backend=backend)
    for x, T_pw, T_fw in zip(X, e.T_pw, e.T_fw):
        w = weighted_transmissibility(GEL_GLOVE.replace(k_6=x[0], k_3=x[1]), "medium")
        assert (T_pw, T_fw) == pytest.approx((w.T_pw, w.T_fw), rel=1e-10)


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_generic_one_dof_model_matches_its_closed_form(backend):
    model = Model(
        "1-DOF",
        [Dof("x", "m")],
        [SpringDamper(BASE, "x", k="k", c="c")],
        outputs={"palm": "x", "finger": "x"},
    )
    program = compile_program(model, ["palm"])
    m = np.array([1.0, 2.0, 3.0])
    values = {"m": m, "k": 4.0e4, "c": np.array([10.0, 20.0, 0.5])}
    f = np.linspace(0.0, 80.0, 161)
    w = 2 * np.pi * f
    x = solve_outputs(program, values, 3, w, backend=backend)[..., 0]
    closed = (4.0e4 + 1j * w * values["c"][:, None]) / (
        4.0e4 - w**2 * m[:, None] + 1j * w * values["c"][:, None]
    )
    np.testing.assert_allclose(x, closed, rtol=1e-12)


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_chain_with_fill_in_matches_the_dense_solver(backend):
    """A ring of four masses forces fill-in during elimination."""
    model = Model(
        "ring",
        [Dof(n, "m") for n in "abcd"],
        [
            SpringDamper(BASE, "a", k="k", c="c"),
            SpringDamper("a", "b", k="k", c="c"),
            SpringDamper("b", "c", k="k", c="c"),
            SpringDamper("c", "d", k="k", c="c"),
            SpringDamper("d", "a", k="k", c="c"),
            SpringDamper(GROUND, "c", k="k", c="c"),
        ],
        outputs={"palm": "c", "finger": "d"},
    )
    program = compile_program(model, ["palm", "finger"])
    assert len(program.slots) > 4 + 4  # 4 diagonal, 4 ring edges and at least one fill-in
    values = {"m": 0.5, "k": np.array([1e3, 5e3]), "c": 2.0}
    f = np.geomspace(0.5, 50, 30)
    x = solve_outputs(program, values, 2, 2 * np.pi * f, backend=backend)
    for i, k in enumerate(values["k"]):
        h = harmonic_response(model.assemble({"m": 0.5, "k": k, "c": 2.0}), f)
        np.testing.assert_allclose(x[i, :, 0], h.dof("c"), rtol=1e-11)
        np.testing.assert_allclose(x[i, :, 1], h.dof("d"), rtol=1e-11)


def test_program_of_the_gloved_model():
    program = compile_program(GLOVED, ["palm", "finger"])
    assert program.n_dof == 6 and program.outputs == (2, 1)
    assert sorted(program.order) == list(range(6))
    assert compile_program(UNGLOVED, ["palm"]).n_slots < 10


@pytest.mark.parametrize(
    "X, names, message",
    [
        (np.ones((3, 2)), None, r"X must have shape \(N, 9\)"),
        (np.array([[0.0]]), ["m_g3"], "m_g3 = 0.0 in row 0 is not allowed: a mass must be finite and > 0"),
        (np.array([[1.0], [-1.0]]), ["k_6"], "k_6 = -1.0 in row 1 is not allowed"),
        (np.array([[np.nan]]), ["c_6"], "c_6 = nan in row 0"),
        (np.array([[1.0, 2.0]]), ["k_6", "k_6"], "names repeat a variable"),
        (np.array([[1.0]]), ["k_66"], "unknown parameter 'k_66'"),
    ],
)
def test_bad_designs(X, names, message):
    with pytest.raises(ParameterError, match=message):
        evaluate_designs(X, names)


def test_bad_backend():
    from avglove import AvgloveError

    with pytest.raises(AvgloveError, match="backend = 'gpu' is not allowed"):
        evaluate_designs(random_designs(2), backend="gpu")
