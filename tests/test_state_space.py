"""The models as state-space systems: their frequency response against the harmonic solution and closed forms."""

import json

import numpy as np
import pytest

from avglove import GEL_GLOVE, GLOVED, UNGLOVED, AvgloveError, harmonic_response
from avglove.cli import main
from avglove.core.absorber import AbsorberParameters, with_absorber
from avglove.core.model import BASE, Dof, Model, SpringDamper
from avglove.core.state_space import state_space
from avglove.core.tool import ToolParameters, tool_model
from avglove.studies.export import export_state_space, exported_system
from avglove.studies.tool import tool_values

F_HZ = np.geomspace(0.5, 2000.0, 80)
OMEGA = 2 * np.pi * F_HZ
PER_UNIT = {
    "base_acceleration": -(OMEGA**2),
    "base_velocity": 1j * OMEGA,
    "base_displacement": np.ones_like(OMEGA),
}


def _absorber_model():
    model = with_absorber(GLOVED, "tva-inerter", attach="z_H")
    absorber = AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.1, 20.0, 0.1, b_a=0.05 * GEL_GLOVE.m_H)
    return model, {**GEL_GLOVE.as_dict(), **absorber.as_dict()}


def _expected(system, r, output):
    """The harmonic solution per unit base displacement of an output."""
    if output == "base_force":
        kb, cb, mb = system.k_base, system.c_base, system.m_base
        stiffness = kb + 1j * OMEGA[:, None] * cb - OMEGA[:, None] ** 2 * mb
        return np.sum(stiffness * (1.0 - r.X), axis=1)
    what, name = output.split(":")
    return {"displacement": 1.0, "velocity": 1j * OMEGA, "acceleration": -(OMEGA**2)}[what] * r.dof(name)


@pytest.mark.parametrize("which", ["gloved", "ungloved", "absorber"])
@pytest.mark.parametrize("kind", list(PER_UNIT))
def test_the_frequency_response_is_the_harmonic_solution(which, kind):
    model, values = {"gloved": (GLOVED, GEL_GLOVE), "ungloved": (UNGLOVED, GEL_GLOVE)}.get(
        which
    ) or _absorber_model()
    system = model.assemble(values)
    r = harmonic_response(system, F_HZ)
    outputs = [
        "displacement:palm",
        "velocity:finger",
        "acceleration:palm",
        "acceleration:finger",
        "base_force",
    ]
    if kind == "base_displacement":
        outputs.remove("base_force")  # the pad's damper makes it follow the input's derivative
    ss = model.state_space(values, [kind], outputs)
    H = ss.frequency_response(F_HZ)[:, :, 0]
    for i, output in enumerate(outputs):
        expected = _expected(system, r, output) / PER_UNIT[kind]
        np.testing.assert_allclose(H[:, i], expected, rtol=1e-10, atol=0, err_msg=f"{which} {kind} {output}")


def test_a_force_on_the_tool_and_on_a_hand_mass_together():
    model = tool_model(GLOVED)
    values = tool_values(GEL_GLOVE.as_dict(), ToolParameters(5.0, 0.4, 3e4, 50.0))
    system = model.assemble(values)
    ss = state_space(system, ["force:tool", "force:z_p"], ["acceleration:handle", "velocity:palm"])
    H = ss.frequency_response(F_HZ)
    for j, dof in enumerate(["tool", "z_p"]):
        r = harmonic_response(system, F_HZ, force={dof: 1.0})
        np.testing.assert_allclose(H[:, 0, j], -(OMEGA**2) * r.dof("handle"), rtol=1e-10, atol=0)
        np.testing.assert_allclose(H[:, 1, j], 1j * OMEGA * r.dof("palm"), rtol=1e-10, atol=0)


def test_one_dof_on_a_moving_base_in_closed_form():
    """x / z = (k + i c w) / (k - m w^2 + i c w), from every base input."""
    one = Model("1-DOF", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    m, k, c = 2.0, 800.0, 4.0
    closed = (k + 1j * c * OMEGA) / (k - m * OMEGA**2 + 1j * c * OMEGA)
    for kind, per_unit in PER_UNIT.items():
        ss = one.state_space({"m": m, "k": k, "c": c}, [kind], ["displacement:x"])
        np.testing.assert_allclose(
            ss.frequency_response(F_HZ)[:, 0, 0], closed / per_unit, rtol=1e-12, atol=0
        )
    # the force the base applies is what accelerates the mass: m x''
    ss = one.state_space({"m": m, "k": k, "c": c}, ["base_acceleration"], ["base_force"])
    np.testing.assert_allclose(ss.frequency_response(F_HZ)[:, 0, 0], m * closed, rtol=1e-12, atol=0)


def test_scipy_simulates_the_steady_state():
    """scipy.signal.lsim of a 40 Hz base acceleration: after the transient, the harmonic solution's palm."""
    from scipy.signal import lsim

    ss = GLOVED.state_space(GEL_GLOVE, ["base_acceleration"], ["acceleration:palm"])
    t = np.arange(0, 2.0, 1 / 20000)
    start = np.zeros(ss.A.shape[0])
    start[ss.states.index("base_velocity")] = -1 / (
        2 * np.pi * 40.0
    )  # z' = -cos / omega: no drift of the base
    _, y, _ = lsim(ss.to_scipy(), np.sin(2 * np.pi * 40.0 * t), t, X0=start)
    h = harmonic_response(GLOVED.assemble(GEL_GLOVE), [40.0]).dof("palm")[0]
    late = t > 1.5
    expected = np.imag(h * np.exp(2j * np.pi * 40.0 * t[late]))
    # lsim holds the input linear between samples: an error of about (omega dt)^2 / 12 = 1.3e-5
    error = np.max(np.abs(y[late] - expected)) / np.abs(h)
    assert error < 3e-5, error


def test_python_control_keeps_the_names():
    control = pytest.importorskip(
        "control", reason="python-control is an optional extra (pip install 'avglove[control]')"
    )
    ss = GLOVED.state_space(GEL_GLOVE, ["base_acceleration"], ["acceleration:palm", "base_force"])
    system = ss.to_control()
    assert system.output_labels == ["acceleration_palm", "base_force"]
    h = control.evalfr(system, 2j * np.pi * 31.5)
    np.testing.assert_allclose(h[:, 0], ss.frequency_response([31.5])[0, :, 0], rtol=1e-10)


def test_written_and_read_back(tmp_path):
    ss = GLOVED.state_space(GEL_GLOVE, ["base_acceleration", "force:z_H"], ["acceleration:palm"])
    data = json.loads(ss.save(tmp_path / "ss.json").read_text())
    np.testing.assert_array_equal(np.array(data["A"]), ss.A)
    assert data["inputs"] == ["base_acceleration", "force:z_H"] and data["input_units"] == ["m/s2", "N"]
    npz = np.load(ss.save(tmp_path / "ss.npz"))
    np.testing.assert_array_equal(npz["B"], ss.B)
    assert list(npz["outputs"]) == ["acceleration:palm"] and str(npz["name"]) == "gloved"
    with pytest.raises(AvgloveError, match="must be .json or .npz"):
        ss.save(tmp_path / "ss.txt")


@pytest.mark.parametrize(
    "inputs, outputs, message",
    [
        (["base_displacement"], ["acceleration:z_H"], "follows the input's derivative"),
        (["force:z_H"], ["base_force"], "needs a base input"),
        (["base_velocity", "base_acceleration"], ["displacement:palm"], "one base input at most"),
        (["torque"], ["displacement:palm"], "input 'torque' is not allowed"),
        (["base_acceleration"], ["jerk:palm"], "output 'jerk:palm' is not allowed"),
        (["base_acceleration"], ["displacement:nose"], "'nose' is not a DOF or output"),
        ([], ["displacement:palm"], "at least one input and one output"),
    ],
)
def test_what_has_no_state_space_form_is_refused(inputs, outputs, message):
    with pytest.raises(AvgloveError, match=message):
        GLOVED.state_space(GEL_GLOVE, inputs, outputs)


def test_a_batch_and_a_cubic_spring_are_refused():
    batch = GLOVED.assemble({**GEL_GLOVE.as_dict(), "k_4": np.array([900.0, 1000.0])})
    with pytest.raises(AvgloveError, match="needs one design"):
        state_space(batch, ["base_acceleration"], ["acceleration:palm"])
    model, values = with_absorber(GLOVED, "nltva", attach="z_H"), _absorber_model()[1]
    with pytest.raises(AvgloveError, match="not linear"):
        model.state_space({**values, "k_nl": 1e9}, ["base_acceleration"], ["acceleration:palm"])


def _export(capsys, tmp_path, *argv):
    code = main(["export", "state-space", *argv, "--json"])
    out, err = capsys.readouterr()
    return code, (json.loads(out) if code == 0 else None), err


def test_export_state_space_writes_what_the_api_gives(capsys, tmp_path):
    path = tmp_path / "wheel.npz"
    code, data, err = _export(capsys, tmp_path, "--out", str(path))
    assert code == 0, err
    ss = export_state_space(exported_system())
    stored = np.load(path)
    np.testing.assert_array_equal(stored["A"], ss.A)
    assert data["inputs"] == ["base_acceleration"] and data["outputs"] == list(ss.outputs)
    # the modes are the gloved model's damped modes: as many as DOFs, the lowest first
    assert len(data["modes"]) == GLOVED.n_dof
    assert data["modes"][0]["frequency_hz"] < data["modes"][-1]["frequency_hz"]
    tool = tmp_path / "tool.json"
    argv = ["--system", "tool", "--mount-stiffness", "3e4", "--absorber", "tva-inerter", "--tuning-hz", "40"]
    code, data, err = _export(capsys, tmp_path, *argv, "--output", "acceleration:handle", "--out", str(tool))
    assert code == 0, err
    assert json.loads(tool.read_text())["inputs"] == ["force:tool"] and "displacement:z_a" in data["states"]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--out", "{tmp}/ss.txt"], "must end .json or .npz"),
        (["--out", "{tmp}/ss.json", "--tool-mass", "3"], "--tool-mass does not apply to --system wheel"),
        (["--out", "{tmp}/ss.json", "--absorber", "tva"], "--absorber tva needs --tuning-hz"),
        (["--out", "{tmp}/ss.json", "--output", "jerk:palm"], "output 'jerk:palm' is not allowed"),
        (
            ["--out", "{tmp}/ss.json", "--input", "base_displacement", "--output", "acceleration:z_H"],
            "derivative",
        ),
        (["--out", "{tmp}/ss.json", "--system", "hand", "--glove", "none"], "--glove does not apply"),
        (["--out", "{tmp}/ss.json", "--input", "a,,b"], "none empty"),
    ],
)
def test_export_errors_write_nothing(capsys, tmp_path, argv, message):
    code, _, err = _export(capsys, tmp_path, *(a.replace("{tmp}", str(tmp_path)) for a in argv))
    assert code == 2 and err.count("\n") == 1 and message in err, err
    assert list(tmp_path.iterdir()) == []


def test_an_existing_file_needs_overwrite(capsys, tmp_path):
    path = tmp_path / "ss.json"
    path.write_text("keep")
    code, _, err = _export(capsys, tmp_path, "--out", str(path))
    assert code == 2 and "exists: give --overwrite" in err and path.read_text() == "keep"
    code, _, _ = _export(capsys, tmp_path, "--out", str(path), "--overwrite")
    assert code == 0 and json.loads(path.read_text())["outputs"][0] == "acceleration:palm"
