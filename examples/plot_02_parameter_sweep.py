"""
A parameter sweep
=================

How the palm-side glove stiffness ``k_7`` shapes the relative palm transmissibility
(cf. the thesis's Fig. 4.4e). The sweep solves every value at once with the batched kernel.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

from avglove.studies.parametric import sweep

f_hz = np.geomspace(1.0, 500.0, 300)
values = np.geomspace(1e4, 1e6, 5)
result = sweep("k_7", values, f_hz)

fig, ax = plt.subplots(figsize=(6, 3.6), constrained_layout=True)
for k, value in enumerate(values):
    ax.semilogx(f_hz, result.palm.relative[k], label=f"k_7 = {value:.3g} N/m")
ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
ax.set(xlabel="frequency (Hz)", ylabel="relative palm transmissibility T_p (-)")
ax.legend(fontsize=8)
