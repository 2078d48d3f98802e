"""
The model in another tool: a state-space system and an FMU
==========================================================

The gloved hand on the steering wheel as ``x' = A x + B u``, ``y = C x + D u`` (its input the base
acceleration, its outputs the palm's and the fingers' accelerations), its frequency response against
the harmonic solution, and the same model as an FMI 2.0 FMU simulated by FMPy, where FMPy (the ``fmi``
extra), CMake and a C compiler are installed.
"""

# %%
import shutil
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from scipy.signal import lsim

from avglove import GEL_GLOVE, GLOVED, harmonic_response
from avglove.studies.export import export_state_space, exported_system

outputs = ["acceleration:palm", "acceleration:finger"]
ss = GLOVED.state_space(GEL_GLOVE, ["base_acceleration"], outputs)
print(f"{len(ss.states)} states; inputs {ss.inputs}; outputs {ss.outputs}")

f_hz = np.geomspace(1.0, 1250.0, 300)
H = ss.frequency_response(f_hz)[:, :, 0]
r = harmonic_response(GLOVED.assemble(GEL_GLOVE), f_hz)
error = max(
    np.max(np.abs(H[:, i] / r.dof(site) - 1))
    for i, site in enumerate(("palm", "finger"))
)
print(f"largest relative difference from harmonic_response: {error:.1e}")

fig, ax = plt.subplots(figsize=(6, 3.4), constrained_layout=True)
ax.loglog(f_hz, np.abs(H[:, 0]), label="palm (state space)")
ax.loglog(f_hz, np.abs(H[:, 1]), label="fingers (state space)")
ax.loglog(
    f_hz[::15], np.abs(r.dof("palm"))[::15], "k.", label="harmonic_response"
)
ax.set(
    xlabel="frequency (Hz)",
    ylabel="acceleration per base acceleration (-)",
    title="gloved hand, Table 4.1",
)
ax.legend()

# %%
# The FMU: written as C sources, compiled with FMPy and simulated for 2 s of a 40 Hz base acceleration,
# beside scipy's simulation of the state space with the same input held over each step.
try:
    import fmpy
except ImportError:
    fmpy = None
if fmpy is None or shutil.which("cmake") is None or shutil.which("cc") is None:
    print(
        "FMPy, CMake or a C compiler is missing here: pip install 'avglove[fmi]' to simulate the FMU"
    )
else:
    from avglove.studies.fmu import compile_fmu, write_fmu

    path = compile_fmu(
        write_fmu(
            exported_system(),
            Path(tempfile.mkdtemp()) / "wheel.fmu",
            outputs=outputs,
        )
    )
    dt = 1e-4
    t = np.arange(0.0, 2.0 + dt / 2, dt)
    a = np.sin(2 * np.pi * 40.0 * t)
    signal = np.array(
        list(zip(t, a)), dtype=[("time", float), ("base_acceleration", float)]
    )
    result = fmpy.simulate_fmu(
        str(path),
        fmi_type="CoSimulation",
        stop_time=2.0,
        input=signal,
        output=["acceleration_palm"],
        output_interval=dt,
    )
    _, y, _ = lsim(
        export_state_space(exported_system(), None, outputs).to_scipy(),
        a,
        t,
        interp=False,
    )
    print(
        f"FMU against scipy: {np.max(np.abs(result['acceleration_palm'] - y[:, 0])) / np.max(np.abs(y[:, 0])):.1e}"
    )
    fig, ax = plt.subplots(figsize=(6, 3.0), constrained_layout=True)
    ax.plot(
        result["time"],
        result["acceleration_palm"],
        label="FMU (FMPy, co-simulation)",
    )
    ax.plot(t[::40], y[::40, 0], "k.", ms=3, label="state space (scipy lsim)")
    ax.set(xlabel="time (s)", ylabel="palm acceleration (m/s^2)", xlim=(0, 0.5))
    ax.legend()
