"""The model as an FMU: FMPy validates it, compiles it with the machine's C compiler and simulates it."""

import ctypes
import json
import shutil
import zipfile

import numpy as np
import pytest

from avglove import GEL_GLOVE, GLOVED, harmonic_response
from avglove.cli import main
from avglove.studies.export import export_state_space, exported_system
from avglove.studies.fmu import write_fmu

fmpy = pytest.importorskip("fmpy", reason="FMPy is an optional extra (pip install 'avglove[fmi]')")

COMPILER = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
needs_compiler = pytest.mark.skipif(
    COMPILER is None or shutil.which("cmake") is None,
    reason="compiling an FMU needs a C compiler and CMake on PATH (FMPy builds with them); none here",
)
OUTPUTS = ["acceleration:palm", "acceleration:finger", "base_force"]
F_HZ = 40.0


@pytest.fixture(scope="module")
def wheel_fmu(tmp_path_factory):
    from avglove.studies.fmu import compile_fmu

    if COMPILER is None or shutil.which("cmake") is None:
        pytest.skip(
            "compiling an FMU needs a C compiler and CMake on PATH (FMPy builds with them); none here"
        )
    path = write_fmu(exported_system(), tmp_path_factory.mktemp("fmu") / "wheel.fmu", outputs=OUTPUTS)
    return compile_fmu(path)


def test_the_model_description_passes_fmpys_validation(tmp_path):
    from fmpy import read_model_description
    from fmpy.validation import validate_fmu

    path = write_fmu(exported_system(), tmp_path / "wheel.fmu", outputs=OUTPUTS)
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    parameters = {v.name: v for v in md.modelVariables if v.causality == "parameter"}
    assert set(parameters) == GLOVED.symbols
    assert float(parameters["m_p"].start) == GEL_GLOVE.m_p and parameters["m_p"].unit == "kg"
    assert parameters["k_4"].unit == "N/m" and parameters["c_4"].unit == "N.s/m"
    names = [v.name for v in md.modelVariables if v.causality in ("input", "output")]
    assert names == ["base_acceleration", "acceleration_palm", "acceleration_finger", "base_force"]
    assert md.modelExchange is not None and md.coSimulation is not None


def _me_run(path, t_eval, x0):
    """Integrate the FMU's Model Exchange interface with solve_ivp, the base acceleration sin(2 pi f t) exact."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Model
    from scipy.integrate import solve_ivp

    md = read_model_description(str(path))
    fmu = FMU2Model(
        guid=md.guid,
        unzipDirectory=extract(str(path)),
        modelIdentifier=md.modelExchange.modelIdentifier,
        instanceName="test",
    )
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.enterContinuousTimeMode()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    nx = len(md.derivatives)
    x, dx = np.zeros(nx), np.zeros(nx)
    px, pdx = (a.ctypes.data_as(ctypes.POINTER(ctypes.c_double)) for a in (x, dx))

    def rhs(t, state):
        fmu.setTime(t)
        fmu.setReal([vr["base_acceleration"]], [np.sin(2 * np.pi * F_HZ * t)])
        x[:] = state
        fmu.setContinuousStates(px, nx)
        fmu.getDerivatives(pdx, nx)
        return dx.copy()

    solution = solve_ivp(rhs, (0.0, t_eval[-1]), x0, method="DOP853", t_eval=t_eval, rtol=1e-12, atol=1e-18)
    palm = []
    for t, state in zip(solution.t, solution.y.T, strict=True):
        rhs(t, state)
        palm.append(fmu.getReal([vr["acceleration_palm"]])[0])
    fmu.terminate()
    fmu.freeInstance()
    return np.array(palm)


@needs_compiler
def test_model_exchange_gives_the_harmonic_solution_to_1e_6(wheel_fmu):
    """2 s of a 40 Hz base acceleration from the steady state: the palm's is Im(T e^{i omega t})."""
    omega = 2 * np.pi * F_HZ
    response = harmonic_response(GLOVED.assemble(GEL_GLOVE), [F_HZ])
    X = response.X[0] * (-1 / omega**2)  # per unit base acceleration: Z_0 = -1 / omega^2
    x0 = np.concatenate([X.imag, (1j * omega * X).imag, [0.0, -1 / omega]])
    t = np.linspace(0.0, 2.0, 801)
    palm = _me_run(wheel_fmu, t, x0)
    T = response.dof("palm")[0]
    expected = np.imag(T * np.exp(1j * omega * t))
    assert np.max(np.abs(palm - expected)) < 1e-6 * abs(T), np.max(np.abs(palm - expected)) / abs(T)


def _cosimulated(path, stop_s, params=GEL_GLOVE, **start_values):
    """FMPy's Co-Simulation of a 40 Hz base acceleration beside scipy's lsim of the same model's state space, the
    input held over each step of 1e-4 s as FMPy holds it: ``(fmpy's result, lsim's outputs)``."""
    from scipy.signal import lsim

    dt = 1e-4
    t = np.arange(0.0, stop_s + dt / 2, dt)
    a = np.sin(2 * np.pi * F_HZ * t)
    signal = np.array(list(zip(t, a, strict=True)), dtype=[("time", float), ("base_acceleration", float)])
    result = fmpy.simulate_fmu(
        str(path),
        fmi_type="CoSimulation",
        stop_time=stop_s,
        input=signal,
        output=["acceleration_palm", "base_force"],
        output_interval=dt,
        start_values=start_values,
    )
    ss = export_state_space(exported_system(params=params), None, OUTPUTS)
    return result, lsim(ss.to_scipy(), a, t, interp=False)[1]


@needs_compiler
def test_co_simulation_through_fmpy_gives_the_state_spaces_time_solution(wheel_fmu):
    """2 s: the FMU's palm acceleration and base force are scipy's to 1e-6 of their amplitude."""
    result, y = _cosimulated(wheel_fmu, 2.0)
    for column, name in ((0, "acceleration_palm"), (2, "base_force")):
        amplitude = np.max(np.abs(y[:, column]))
        assert np.max(np.abs(result[name] - y[:, column])) < 1e-6 * amplitude, name


@needs_compiler
def test_a_parameter_set_before_initialization_changes_the_model(wheel_fmu):
    """Set k_4 in the FMU: its response is the model's with that k_4, not the preset's."""
    result, y = _cosimulated(wheel_fmu, 0.5, GEL_GLOVE.replace(k_4=2000.0), k_4=2000.0)
    assert np.max(np.abs(result["acceleration_palm"] - y[:, 0])) < 1e-6 * np.max(np.abs(y[:, 0]))
    _, preset = _cosimulated(wheel_fmu, 0.5)
    assert np.max(np.abs(result["acceleration_palm"] - preset[:, 0])) > 1e-3 * np.max(np.abs(preset[:, 0]))


def test_export_fmu_on_the_command_line(capsys, tmp_path):
    path = tmp_path / "tool.fmu"
    argv = ["export", "fmu", "--system", "tool", "--mount-stiffness", "3e4", "--out", str(path), "--json"]
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["file"] == str(path) and data["inputs"] == ["force:tool"] and data["compiled"] is False
    assert "sources/tool.c" in zipfile.ZipFile(path).namelist()
    assert main(["export", "fmu", "--input", "base_velocity", "--out", str(tmp_path / "v.fmu")]) == 2
    assert "the FMU takes the base's motion as base_acceleration" in capsys.readouterr().err
    assert not (tmp_path / "v.fmu").exists()
