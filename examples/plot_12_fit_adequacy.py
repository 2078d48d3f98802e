"""
When the model cannot explain the data
======================================

The "measured" glove here has a layer the 6-DOF model lacks: 100 g on a 300 Hz spring with 5%
damping, hung on its palm layer. The fit still finds the best parameters the model has, but the
adequacy test says they do not explain the data, and why: the residuals are far larger than the
stated noise and run in long stretches along frequency. Its intervals are then conditional on a
model that does not fit, and the figure's title says so.
"""

# %%
import numpy as np

from avglove import GEL_GLOVE, GLOVED, fit_glove, transmissibility
from avglove.core.absorber import AbsorberParameters, with_absorber
from avglove.metrics.weighting import band_centre_hz
from avglove.plotting import plot_fit
from avglove.studies.fit import Measurement

f = band_centre_hz(np.arange(14, 32))
true = GEL_GLOVE.replace(
    m_g3=0.05,
    k_4=1500.0,
    k_5=1500.0,
    k_6=3e5,
    k_7=5e5,
    c_4=0.01,
    c_5=0.01,
    c_6=60.0,
    c_7=40.0,
)
layer = AbsorberParameters.tuned(1.0, 0.1, 300.0, 0.05)
r = transmissibility(
    {**true.as_dict(), **layer.as_dict()},
    f,
    model=with_absorber(GLOVED, "tva", attach="z_tp"),
)
noise = np.random.default_rng(0).standard_normal((2, f.size)) * np.log10(1.03)
T_p, T_f = (
    np.ravel(r.palm.relative) * 10 ** noise[0],
    np.ravel(r.finger.relative) * 10 ** noise[1],
)
data = Measurement(f, T_p, T_f, T_p_std=0.03 * T_p, T_f_std=0.03 * T_f)

fit = fit_glove(data, predict=False)
print("model adequate:", fit.model_adequate)
print(fit.goodness.reason)

# %%
plot_fit(fit)
