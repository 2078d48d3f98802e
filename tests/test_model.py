"""Assembly from masses and links, checked against Appendix A (misprints corrected),
the energy expressions of Eqs. 3.1b/3.6b, and 1-DOF / 2-DOF closed forms."""

import numpy as np
import pytest

from avglove import (
    BASE,
    GEL_GLOVE,
    GLOVED,
    GROUND,
    PARAMETER_NAMES,
    UNGLOVED,
    Dof,
    Model,
    ModelError,
    ParameterError,
    SpringDamper,
    harmonic_response,
)


@pytest.fixture
def distinct():
    """Distinct, generic parameter values, so any misplaced symbol shows."""
    rng = np.random.default_rng(12345)
    return {name: float(v) for name, v in zip(PARAMETER_NAMES, rng.uniform(1.0, 10.0, len(PARAMETER_NAMES)))}


def appendix_a_ungloved(p):
    m = np.diag([p["m_0"], p["m_f"], p["m_p"], p["m_tf"] + p["m_tp"] + p["m_H"]])

    def block(x):
        return np.array(
            [
                [x["0"] + x["w"], 0, -x["w"], 0],
                [0, x["1"] + x["2"], -x["1"], -x["2"]],
                [-x["w"], -x["1"], x["w"] + x["1"] + x["3"], -x["3"]],
                [0, -x["2"], -x["3"], x["2"] + x["3"] + x["s"]],
            ]
        )

    k = block({s: p[f"k_{s}"] for s in "0w123s"})
    c = block({s: p[f"c_{s}"] for s in "0w123s"})
    return m, c, k


def appendix_a_gloved(p):
    m = np.diag(
        [
            p["m_0"],
            p["m_f"] + p["m_g1"],
            p["m_p"] + p["m_g2"],
            p["m_tp"] + p["m_g4"],
            p["m_tf"] + p["m_g3"],
            p["m_g5"] + p["m_g6"] + p["m_H"],
        ]
    )

    def full(x):
        b1 = np.array(
            [
                [x["0"] + x["w"], 0, -x["w"]],
                [0, x["1"] + x["4"] + x["2"], -x["1"] - x["4"]],
                [-x["w"], -x["1"] - x["4"], x["1"] + x["4"] + x["3"] + x["w"]],
            ]
        )
        b2 = np.array([[0, 0, 0], [0, -x["2"], 0], [-x["3"], 0, 0]])
        b3 = np.array(
            [  # C3's last entry is printed with c_8: it is c_s
                [x["3"] + x["5"] + x["7"], -x["5"], -x["7"]],
                [-x["5"], x["2"] + x["5"] + x["6"], -x["6"]],
                [-x["7"], -x["6"], x["6"] + x["7"] + x["s"]],
            ]
        )
        return np.block([[b1, b2], [b2.T, b3]])

    k = full({s: p[f"k_{s}"] for s in "0w1234567s"})
    c = full({s: p[f"c_{s}"] for s in "0w1234567s"})
    return m, c, k


@pytest.mark.parametrize(
    "model, reference, n", [(UNGLOVED, appendix_a_ungloved, 4), (GLOVED, appendix_a_gloved, 6)]
)
def test_assembly_matches_appendix_a(model, reference, n, distinct):
    system = model.assemble(distinct)
    m, c, k = reference(distinct)
    assert system.M.shape == (n, n)
    np.testing.assert_array_equal(system.M, m, err_msg="M")
    np.testing.assert_allclose(system.C, c, rtol=1e-15, err_msg="C")
    np.testing.assert_allclose(system.K, k, rtol=1e-15, err_msg="K")
    expected_base = np.zeros(n)
    expected_base[-1] = 1.0
    np.testing.assert_array_equal(system.k_base, distinct["k_s"] * expected_base)
    np.testing.assert_array_equal(system.c_base, distinct["c_s"] * expected_base)
    np.testing.assert_array_equal(system.m_base, np.zeros(n))


def test_gloved_stiffness_is_the_potential_energy_of_eq_3_6b(distinct):
    p = distinct
    rng = np.random.default_rng(7)
    z0, zf, zp, ztp, ztf, zH = x = rng.normal(size=6)
    z = rng.normal()
    U = 0.5 * (
        p["k_0"] * z0**2
        + p["k_w"] * (z0 - zp) ** 2
        + p["k_1"] * (zp - zf) ** 2
        + p["k_2"] * (ztf - zf) ** 2
        + p["k_3"] * (zp - ztp) ** 2
        + p["k_4"] * (zp - zf) ** 2
        + p["k_5"] * (ztp - ztf) ** 2
        + p["k_6"] * (zH - ztf) ** 2
        + p["k_7"] * (ztp - zH) ** 2
        + p["k_s"] * (zH - z) ** 2
    )
    s = GLOVED.assemble(p)
    quadratic = 0.5 * x @ s.K @ x - z * s.k_base @ x + 0.5 * p["k_s"] * z**2
    assert quadratic == pytest.approx(U, rel=1e-13)


def test_one_dof_base_excitation_matches_closed_form():
    m, k, c = 2.5, 4.0e4, 30.0
    model = Model("1-DOF", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    f = np.linspace(0.0, 100.0, 401)
    w = 2 * np.pi * f
    response = harmonic_response(model.assemble({"m": m, "k": k, "c": c}), f)
    closed = np.abs(k + 1j * w * c) / np.abs(k - w**2 * m + 1j * w * c)
    np.testing.assert_allclose(
        response.amplitude[:, 0], closed, rtol=1e-12, atol=0, err_msg="1-DOF base transmissibility"
    )


def test_two_dof_chain_matches_cramer_rule():
    """base -(k1, c1)- m1 -(k2, c2)- m2, solved by Cramer's rule by hand."""
    m1, m2, k1, k2, c1, c2 = 1.2, 0.4, 5.0e4, 2.0e4, 20.0, 8.0
    model = Model(
        "2-DOF",
        [Dof("x1", "m1"), Dof("x2", "m2")],
        [SpringDamper(BASE, "x1", k="k1", c="c1"), SpringDamper("x1", "x2", k="k2", c="c2")],
    )
    f = np.geomspace(1.0, 500.0, 200)
    w = 2 * np.pi * f
    r = harmonic_response(model.assemble(dict(m1=m1, m2=m2, k1=k1, k2=k2, c1=c1, c2=c2)), f, Z_0=0.003)
    z1, z2 = k1 + 1j * w * c1, k2 + 1j * w * c2
    d11, d22, d12 = z1 + z2 - w**2 * m1, z2 - w**2 * m2, -z2
    det = d11 * d22 - d12**2
    x1 = 0.003 * z1 * d22 / det
    x2 = -0.003 * z1 * d12 / det
    np.testing.assert_allclose(r.X[:, 0], x1, rtol=1e-11, err_msg="x1")
    np.testing.assert_allclose(r.X[:, 1], x2, rtol=1e-11, err_msg="x2")


def test_ground_link_enters_only_the_diagonal():
    model = Model("g", [Dof("x", "m")], [SpringDamper(GROUND, "x", k="k", c="c")])
    s = model.assemble({"m": 1.0, "k": 3.0, "c": 0.5})
    assert s.K[0, 0] == 3.0 and s.C[0, 0] == 0.5 and s.k_base[0] == 0.0


def test_batched_assembly_shapes_and_shared_reference():
    batch = GEL_GLOVE.replace(k_6=np.linspace(1e5, 1e6, 5), c_7=np.linspace(10, 200, 5))
    assert GLOVED.assemble(batch).M.shape == (5, 6, 6)
    assert UNGLOVED.assemble(batch).batch_shape == ()  # no glove symbol: assembled once
    assert "k_6" not in UNGLOVED.symbols and "k_6" in GLOVED.symbols


@pytest.mark.parametrize(
    "build, message",
    [
        (lambda: Model("m", [Dof("x", "a"), Dof("x", "b")], []), "repeats DOF names"),
        (
            lambda: Model("m", [Dof("x", "a")], [SpringDamper("x", "y", k="k")]),
            "names 'y', which is not a DOF",
        ),
        (lambda: Model("m", [Dof("x", "a")], [SpringDamper(GROUND, BASE, k="k")]), "joins no DOF"),
        (lambda: Model("m", [Dof("x", "a")], [SpringDamper("x", "x", k="k")]), "to itself"),
        (lambda: Model("m", [Dof("x", "a")], [], outputs={"palm": "z"}), "output 'palm' reads 'z'"),
        (lambda: Model("m", [], []), "has no DOFs"),
        (lambda: Model("m", [Dof(GROUND, "a")], []), "is reserved"),
        (lambda: Dof("x", ()), "has no mass symbols"),
    ],
)
def test_model_definition_errors(build, message):
    with pytest.raises(ModelError, match=message):
        build()


def test_assembly_input_errors():
    model = Model("m", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    with pytest.raises(ParameterError, match="needs parameter 'c', which is not given"):
        model.assemble({"m": 1.0, "k": 1.0})
    with pytest.raises(ParameterError, match="mass of x"):
        model.assemble({"m": 0.0, "k": 1.0, "c": 1.0})
    with pytest.raises(ParameterError, match="k of link base-x must be >= 0"):
        model.assemble({"m": 1.0, "k": -1.0, "c": 1.0})
    with pytest.raises(ParameterError, match="is not finite"):
        model.assemble({"m": 1.0, "k": np.nan, "c": 1.0})
    with pytest.raises(ModelError, match="not a DOF or output"):
        UNGLOVED.index("z_tf")
    assert GLOVED.index("palm") == GLOVED.index("z_p") == 2


NO_GLOVE = {name: 0.0 for name in ("k_4", "k_5", "k_6", "k_7", "c_4", "c_5", "c_6", "c_7")}


def test_a_hand_the_glove_does_not_connect_to_the_handle_is_a_model_error():
    from avglove import GEL_GLOVE, GLOVED, ModelError, transmissibility

    with pytest.raises(
        ModelError,
        match=r"z_0, z_f, z_p, z_tp, z_tf are not tied to the base: .*"
        r"\(c_6, c_7, k_6, k_7\)",
    ):
        GLOVED.assemble(GEL_GLOVE.replace(**NO_GLOVE))
    with pytest.raises(ModelError, match="not tied to the base"):
        transmissibility(GEL_GLOVE.replace(k_6=0.0, k_7=0.0, c_6=0.0, c_7=0.0), [10.0])
    GLOVED.assemble(GEL_GLOVE.replace(k_6=0.0, c_6=0.0))  # the palm side still holds the hand


def test_the_disconnected_design_of_a_batch_is_named():
    from avglove import GEL_GLOVE, GLOVED, ModelError

    with pytest.raises(ModelError, match=r"for design \(2,\)"):
        GLOVED.assemble(GEL_GLOVE.replace(k_6=[1e5, 1e5, 0.0], k_7=[1e5, 1e5, 0.0], c_6=0.0, c_7=0.0))


def test_cli_refuses_a_glove_that_is_not_there(capsys):
    from avglove.cli import main

    for command in ("screen", "weighted", "transmissibility"):
        argv = [command, "--set", *(f"{k}=0" for k in NO_GLOVE)] + (
            ["--freq", "10"] if command == "transmissibility" else []
        )
        assert main(argv) == 2
        out, err = capsys.readouterr()
        assert out == "" and err.count("\n") == 1 and "not tied to the base" in err and "pass" not in err
