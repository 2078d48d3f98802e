"""
The gel glove's transmissibility
================================

The relative palm and finger transmissibility of the gel-filled glove of Table 4.1 on the
base-excited steering wheel: the gloved response over the bare hand's, at every frequency.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

from avglove import GEL_GLOVE, transmissibility, weighted_transmissibility

f_hz = np.geomspace(1.0, 1250.0, 400)
result = transmissibility(GEL_GLOVE, f_hz)

fig, ax = plt.subplots(figsize=(6, 3.6), constrained_layout=True)
ax.semilogx(f_hz, result.palm.relative, label="palm T_p")
ax.semilogx(f_hz, result.finger.relative, label="fingers T_f")
ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
ax.set(
    xlabel="frequency (Hz)",
    ylabel="relative transmissibility (-)",
    title="gel glove, Table 4.1",
)
ax.legend()

# %%
# The W_h-weighted values over the thesis's three ranges (Eqs. 5.1-5.4):
for name in ("low", "medium", "high"):
    w = weighted_transmissibility(GEL_GLOVE, name)
    print(f"{name:>6s}: T_pw = {w.T_pw:.4f}, T_fw = {w.T_fw:.4f}")
