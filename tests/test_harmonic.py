import numpy as np
import pytest

from avglove import (
    BASE,
    GEL_GLOVE,
    GLOVED,
    UNGLOVED,
    AvgloveError,
    Dof,
    FrequencyError,
    Model,
    SingularSystemError,
    SpringDamper,
    harmonic_response,
)
from avglove.errors import ModelError

F_HZ = np.concatenate([[0.0], np.geomspace(1.0, 1250.0, 120)])


@pytest.mark.parametrize("model", [UNGLOVED, GLOVED], ids=lambda m: m.name)
def test_undetermined_coefficients_agree_with_complex_solution(model):
    system = model.assemble(GEL_GLOVE)
    complex_ = harmonic_response(system, F_HZ, Z_0=0.7, method="complex")
    real = harmonic_response(system, F_HZ, Z_0=0.7, method="real")
    scale = np.max(np.abs(complex_.X), axis=-1, keepdims=True)
    np.testing.assert_allclose(real.A / scale, complex_.A / scale, atol=1e-12, err_msg="A")
    np.testing.assert_allclose(real.B / scale, complex_.B / scale, atol=1e-12, err_msg="B")


@pytest.mark.parametrize("model", [UNGLOVED, GLOVED], ids=lambda m: m.name)
def test_coefficients_satisfy_eq_3_17(model):
    """Substitute A cos + B sin back into M x'' + C x' + K x = k_s z + c_s z'."""
    s = model.assemble(GEL_GLOVE)
    r = harmonic_response(s, F_HZ)
    w = r.omega_rad_s[:, None]
    A, B = r.A, r.B
    cos_terms = A @ s.K.T - w**2 * A @ s.M.T + w * B @ s.C.T
    sin_terms = B @ s.K.T - w**2 * B @ s.M.T - w * A @ s.C.T
    force_scale = np.max(np.abs(s.K)) * np.max(np.abs(r.X))
    np.testing.assert_allclose(
        cos_terms, np.broadcast_to(s.k_base, cos_terms.shape), atol=1e-12 * force_scale
    )
    np.testing.assert_allclose(sin_terms, -w * s.c_base, atol=1e-12 * force_scale)


def test_batch_equals_design_by_design():
    k6 = np.array([1e5, 4.5e5, 1e6])
    c7 = np.array([[10.0], [200.0]])
    batch = GEL_GLOVE.replace(k_6=k6, c_7=c7)
    r = harmonic_response(GLOVED.assemble(batch), F_HZ)
    assert r.X.shape == (2, 3, F_HZ.size, 6)
    for i in range(2):
        for j in range(3):
            one = harmonic_response(GLOVED.assemble(GEL_GLOVE.replace(k_6=k6[j], c_7=c7[i, 0])), F_HZ)
            np.testing.assert_allclose(r.X[i, j], one.X, rtol=1e-13, err_msg=f"design {(i, j)}")


def test_response_at_zero_frequency_is_static():
    s = GLOVED.assemble(GEL_GLOVE)
    r = harmonic_response(s, [0.0])
    static = np.linalg.solve(s.K, s.k_base)
    np.testing.assert_allclose(r.X[0].real, static, rtol=1e-12)
    np.testing.assert_array_equal(r.X[0].imag, 0.0)


def test_time_functions_reproduce_coefficients():
    r = harmonic_response(UNGLOVED.assemble(GEL_GLOVE), [5.0])
    period = 0.2
    np.testing.assert_allclose(r.displacement([0.0])[0, :, 0], r.A[0], rtol=1e-14)
    np.testing.assert_allclose(r.displacement([period / 4])[0, :, 0], r.B[0], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(r.velocity([0.0])[0, :, 0], r.omega_rad_s[0] * r.B[0], rtol=1e-14)


def test_undamped_resonance_is_reported_as_singular():
    m, k = 2.0, 800.0
    model = Model("undamped", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    f_n = np.sqrt(k / m) / (2 * np.pi)
    with pytest.raises(SingularSystemError, match=r"the undamped model is singular at f = .* Hz"):
        harmonic_response(model.assemble({"m": m, "k": k, "c": 0.0}), [1.0, f_n])
    free = Model("free", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    with pytest.raises(ModelError, match="model 'free': x is not tied to ground or the base"):
        free.assemble({"m": 1.0, "k": 0.0, "c": 0.0})  # a free mass: refused before any solve


def test_singular_design_in_a_batch_is_named():
    model = Model("spring", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    with pytest.raises(SingularSystemError, match=r"for design \(1,\)"):
        harmonic_response(model.assemble({"m": 1.0, "k": np.array([1.0, 4.0]), "c": 0.0}), [1 / np.pi])


@pytest.mark.parametrize(
    "f, message",
    [
        ([-1.0], "= -1.0 is not allowed: frequencies must be from 0 to 100000 Hz"),
        ([np.nan], "= nan is not allowed"),
        ([], "non-empty 1-D"),
        ([[1.0, 2.0]], "non-empty 1-D"),
        ("abc", "is not a number"),
    ],
)
def test_bad_frequencies(f, message):
    with pytest.raises(FrequencyError, match=message):
        harmonic_response(UNGLOVED.assemble(GEL_GLOVE), f)


def test_bad_method():
    with pytest.raises(AvgloveError, match="method = 'lu' is not allowed"):
        harmonic_response(UNGLOVED.assemble(GEL_GLOVE), [1.0], method="lu")


def test_csv_export(tmp_path):
    r = harmonic_response(GLOVED.assemble(GEL_GLOVE.replace(k_6=[1e5, 1e6])), [10.0, 20.0])
    path = r.to_csv(tmp_path / "h.csv")
    lines = path.read_text().splitlines()
    assert lines[0].startswith("design,frequency_hz,z_0_A,z_0_B,z_0_amplitude")
    assert len(lines) == 1 + 4
    row = lines[3].split(",")
    assert float(row[1]) == 10.0 and int(row[0]) == 1
    assert float(row[lines[0].split(",").index("z_p_amplitude")]) == np.abs(r.X[1, 0, 2])
