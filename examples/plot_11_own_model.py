"""
A model of one's own from masses and links
==========================================

Any lumped model is a list of DOFs (masses) and links: here a 2-DOF base-excited chain, its
diagram drawn from the model data, and its transmissibility checked against the closed form.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

from avglove import BASE, Dof, Model, SpringDamper, harmonic_response
from avglove.plotting import plot_model

model = Model(
    "two-mass",
    [Dof("x1", "m1"), Dof("x2", "m2")],
    [
        SpringDamper(BASE, "x1", k="k1", c="c1"),
        SpringDamper("x1", "x2", k="k2", c="c2"),
    ],
)
values = {"m1": 1.0, "m2": 0.5, "k1": 4e4, "c1": 20.0, "k2": 1e4, "c2": 5.0}
plot_model(model)

# %%
f_hz = np.geomspace(1.0, 200.0, 400)
x2 = harmonic_response(model.assemble(values), f_hz).dof("x2")
w = 2 * np.pi * f_hz
z1 = values["k1"] + 1j * w * values["c1"]
z2 = values["k2"] + 1j * w * values["c2"]
closed = (
    z1
    * z2
    / ((z1 + z2 - values["m1"] * w**2) * (z2 - values["m2"] * w**2) - z2**2)
)
largest = np.max(np.abs(x2 / closed - 1))
print(f"largest difference from the closed form: {largest:.1e}")

fig, ax = plt.subplots(figsize=(6, 3.4), constrained_layout=True)
ax.loglog(f_hz, np.abs(x2), label="avglove")
ax.loglog(f_hz, np.abs(closed), "--", label="closed form")
ax.set(xlabel="frequency (Hz)", ylabel="|x2 / z| (-)")
ax.legend()
