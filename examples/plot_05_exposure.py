"""
Exposure from a measured signal
===============================

A steering-wheel acceleration record (here synthetic: band-limited noise plus a 12 Hz idle
component) carried through the bare and the gloved hand: the W_h-weighted r.m.s. ``a_hw`` at
the handle, palm and fingers and the daily exposure ``A(8)`` for 8 hours, as ISO 5349-1 and
Directive 2002/44/EC define them.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

from avglove import GEL_GLOVE
from avglove.metrics.exposure import predict_exposure

fs = 5000.0
t = np.arange(0, 20.0, 1 / fs)
rng = np.random.default_rng(2)
signal = 0.8 * rng.standard_normal(t.size) + 2.0 * np.sin(2 * np.pi * 12.0 * t)
result = predict_exposure(GEL_GLOVE, signal=signal, fs_hz=fs)

print(
    f"handle: a_hw = {result.handle.a_hw:.3f} m/s^2, "
    f"A(8) = {result.handle.A8:.3f} m/s^2"
)
for site in ("palm", "finger"):
    for which, exposure in getattr(result, site).items():
        print(
            f"{site}, {which}: a_hw = {exposure.a_hw:.3f} m/s^2, "
            f"A(8) = {exposure.A8:.3f} m/s^2"
        )

fig, ax = plt.subplots(figsize=(5.5, 3.4), constrained_layout=True)
for k, which in enumerate(("ungloved", "gloved")):
    values = [
        result.handle.a_hw,
        result.palm[which].a_hw,
        result.finger[which].a_hw,
    ]
    ax.bar(np.arange(3) + 0.38 * k, values, width=0.36, label=which)
ax.set_xticks(np.arange(3) + 0.19, ["handle", "palm", "fingers"])
ax.set(ylabel="a_hw (m/s^2)", title="W_h-weighted r.m.s. acceleration")
ax.legend()
