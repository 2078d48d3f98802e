"""
A percussive power tool, held five ways
=======================================

A tool body driven by half-sine blows: its handle bolted on or on a resilient mount, held by the bare
hand or in the gel glove, with or without a tuned absorber on the body. The response is the sum over the
blows' harmonics; what the hand receives is the W_h-weighted acceleration ``a_hw`` at the handle, the palm
and the fingers, and the daily exposure ``A(8)`` from the handle's value.
"""

# %%
import numpy as np

from avglove import GEL_GLOVE
from avglove.metrics.weighting import wh_weighting
from avglove.plotting import plot_curves
from avglove.studies.tool import PERCUSSIVE_TOOL, compare_configurations

tool = PERCUSSIVE_TOOL
print(tool.description)
results = compare_configurations(
    tool.configurations(),
    GEL_GLOVE.as_dict(),
    tool.tool,
    tool.forcing(),
    absorber=tool.absorber(),
    blow_hz=tool.blow_hz,
)
for name, r in results.items():
    sites = ", ".join(f"{site} {value:.3g}" for site, value in r.a_hw.items())
    print(
        f"{name:>9}: a_hw (m/s^2) {sites}; "
        f"A(8) {r.A8(tool.hours):.3g} m/s^2 for {tool.hours:g} h"
    )

# %%
# The fingers, harmonic by harmonic: which of the blows' harmonics each way of holding the tool
# passes on.
f = tool.forcing().f_hz
plot_curves(
    [
        {
            "x": f,
            "lines": {
                name: np.abs(wh_weighting(f) * r.acceleration("fingers"))
                / np.sqrt(2)
                for name, r in results.items()
            },
            "logx": True,
            "logy": True,
            "xlabel": "harmonic frequency (Hz)",
            "ylabel": "W_h-weighted finger acceleration, r.m.s. (m/s^2)",
            "title": "percussive tool",
        }
    ]
)
