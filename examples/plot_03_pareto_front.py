"""
A Pareto front and a chosen design
==================================

NSGA-II (pymoo) minimises the weighted palm and finger transmissibility over the high range
(200-1250 Hz) within the design space of Sec. 5.2; Set 2 is the front's balanced design. A
small population keeps the example quick; ``avglove optimize`` runs 200 x 500 by default.
"""

# %%
import matplotlib.pyplot as plt

from avglove.optimize import GloveProblem, OptimizationSettings, run_nsga2

result = run_nsga2(
    GloveProblem("high"),
    OptimizationSettings(pop_size=60, n_generations=60, seed=1),
    range_name="high",
)
set2 = result.sets["set2"]

fig, ax = plt.subplots(figsize=(5, 4), constrained_layout=True)
ax.plot(
    result.F[:, 0],
    result.F[:, 1],
    ".",
    ms=4,
    label=f"front ({len(result.F)} points)",
)
ax.plot(*result.F[set2], "r*", ms=12, label="Set 2")
ax.set(
    xlabel="T_pw (-)", ylabel="T_fw (-)", title="high range, 60 x 60 NSGA-II"
)
ax.legend()

# %%
# The chosen glove:
print(
    {
        name: f"{value:.4g}"
        for name, value in zip(result.space.names, result.X[set2])
    }
)
