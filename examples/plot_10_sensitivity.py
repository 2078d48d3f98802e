"""
A sensitivity study
===================

Sobol indices (SALib) of T_pw and T_fw in the high range over the design space of Sec. 5.2:
which glove parameters matter alone (S1) and with their interactions (ST). A small base
sample keeps the example quick; ``avglove sensitivity`` doubles it until the intervals are
narrow.
"""

# %%
import numpy as np

from avglove.plotting import plot_sobol
from avglove.studies.sensitivity import glove_sensitivity

result = glove_sensitivity(
    "high", rng=np.random.default_rng(1), samples=512, max_samples=512
)
for output, values in result.indices.items():
    ranked = sorted(zip(values["ST"], result.names), reverse=True)[:3]
    print(output, "largest ST:", ", ".join(f"{n} {v:.2f}" for v, n in ranked))
plot_sobol({"high": result}, "Sobol indices, high range")
