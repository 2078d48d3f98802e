"""
An absorber design
==================

A tuned mass absorber on the steering wheel's handle: first the classical check on an
undamped 1-DOF primary (Den Hartog's tuning and damping against the exact minimum-peak optimum
of Nishihara and Asami, in the same damping convention), then an absorber of 5% of the handle
mass tuned to 10 Hz on the gloved hand, beside the same mass bolted on rigidly.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

from avglove import GEL_GLOVE, GLOVED, transmissibility
from avglove.core.absorber import (
    RIGID_MASS,
    AbsorberParameters,
    with_absorber,
    with_rigid_mass,
)
from avglove.studies.absorber import absorber_stroke, den_hartog, h_inf_optimum

for mu in (0.01, 0.1, 0.5):
    (t_dh, z_dh), (t_ex, z_ex) = den_hartog(mu), h_inf_optimum(mu)
    print(
        f"mu = {mu}: Den Hartog tuning {t_dh:.4f}, damping {z_dh:.4f}; "
        f"exact {t_ex:.4f}, {z_ex:.4f}"
    )

# %%
absorber = AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 10.0, 0.05)
values = {**GEL_GLOVE.as_dict(), **absorber.as_dict()}
f_hz = np.geomspace(2.0, 100.0, 400)
curves = {
    "gel glove": transmissibility(GEL_GLOVE, f_hz),
    "+ absorber (10 Hz, mu = 0.05)": transmissibility(
        values, f_hz, model=with_absorber(GLOVED, "tva")
    ),
    "+ the same mass, rigid": transmissibility(
        {**GEL_GLOVE.as_dict(), RIGID_MASS: absorber.m_a},
        f_hz,
        model=with_rigid_mass(GLOVED),
    ),
}
fig, ax = plt.subplots(figsize=(6, 3.6), constrained_layout=True)
for label, result in curves.items():
    ax.semilogx(f_hz, result.palm.relative, label=label)
ax.set(xlabel="frequency (Hz)", ylabel="relative palm transmissibility T_p (-)")
ax.legend(fontsize=8)

# %%
# Its stroke with each low-range band alone at the EU action value (2.5 m/s^2 weighted):
stroke = absorber_stroke(values, with_absorber(GLOVED, "tva"), "low").to_dict()
print(
    f"largest stroke {stroke['max_stroke_amplitude_m'] * 1e3:.2f} mm "
    f"at {stroke['max_at_hz']:.3g} Hz"
)
