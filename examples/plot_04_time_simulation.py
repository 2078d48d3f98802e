"""
A time simulation
=================

The gloved hand under 5 s of band-limited random base acceleration (4-1250 Hz), simulated by
exact discretization of the state-space model, and the harmonic solution checked against a
time integration at one frequency (the thesis's Fig. 4.1).
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

from avglove import GEL_GLOVE, GLOVED, time_domain_check
from avglove.excitation import band_limited_noise
from avglove.solvers.timeseries import simulate

system = GLOVED.assemble(GEL_GLOVE)
excitation = band_limited_noise(5.0, 5000.0, rng=np.random.default_rng(1))
response = simulate(
    system, excitation.acceleration_m_s2, fs_hz=excitation.fs_hz
)

fig, ax = plt.subplots(figsize=(6, 3.4), constrained_layout=True)
window = response.t_s < 0.5
ax.plot(
    response.t_s[window],
    response.dof("z_H")[window] * 1e6,
    lw=0.8,
    label="handle z_H",
)
ax.plot(
    response.t_s[window],
    response.dof("palm")[window] * 1e6,
    lw=0.8,
    label="palm z_p",
)
ax.set(xlabel="time (s)", ylabel="displacement (um)")
ax.legend()

# %%
# The harmonic steady state against a time integration at 40 rad/s:
check = time_domain_check(system, 40.0)
for dof in ("palm", "finger"):
    print(
        f"{dof}: largest difference / amplitude {check.relative_error(dof):.2e}"
    )
