"""
A nonlinear absorber: branches, folds and stability
===================================================

A hardening cubic spring in the absorber bends its resonance to higher frequency and folds the
response. Multi-harmonic balance with arclength continuation follows the branch through the
folds; Floquet multipliers mark the middle branch unstable.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

from avglove import GEL_GLOVE, GLOVED
from avglove.core.absorber import AbsorberParameters, with_absorber
from avglove.solvers.balance import balance_response

absorber = AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 10.0, 0.05, k_nl=1e8)
model = with_absorber(GLOVED, "nltva")
values = {**GEL_GLOVE.as_dict(), **absorber.as_dict()}
response = balance_response(model, values, 4.0, 40.0, 0.005)
print(
    f"H = {response.harmonics}, folds at {np.round(response.folds_hz, 2)} Hz; "
    f"{response.end_state}"
)

fig, ax = plt.subplots(figsize=(6, 3.6), constrained_layout=True)
for branch in response.branches:
    a = branch.amplitude("z_a") / response.Z_0
    ax.plot(
        branch.frequency_hz,
        np.where(branch.stable, a, np.nan),
        "C0",
        label="stable",
    )
    ax.plot(
        branch.frequency_hz,
        np.where(branch.stable, np.nan, a),
        "C3--",
        label="unstable",
    )
ax.set(xlabel="frequency (Hz)", ylabel="|z_a| / Z_0 (-)", title="Z_0 = 5 mm")
ax.legend()
