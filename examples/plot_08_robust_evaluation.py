"""
A robust evaluation
===================

One glove across a population of subjects: the hand-arm parameters drawn lognormal around
Table 4.1 (coefficient of variation 0.2, seeded), the glove's T_pw in each range for every
subject.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

from avglove.optimize import DesignSpace
from avglove.studies.robust import evaluate_population, lognormal_subjects

space = DesignSpace.thesis()
glove = np.clip(
    [[0.1302, 2417, 1000, 1e5, 1e5, 1.0, 1.0, 10.0, 54.9]],
    space.lower,
    space.upper,
)
subjects = lognormal_subjects(500, rng=np.random.default_rng(1))
result = evaluate_population(glove, space.names, subjects)

fig, ax = plt.subplots(figsize=(6, 3.4), constrained_layout=True)
for name in ("low", "medium", "high"):
    values = result.F[name][0, :, 0]
    ax.hist(
        values,
        bins=40,
        alpha=0.6,
        label=f"{name}: median {np.median(values):.3f}",
    )
ax.set(xlabel="T_pw of one glove over 500 subjects (-)", ylabel="subjects")
ax.legend(fontsize=8)
