"""
Fitting a measured glove
========================

A "measured" glove, here made by the model plus 3% multiplicative noise in the 18
one-third-octave bands 25-1250 Hz, is fitted back: the nine glove parameters, their 95%
intervals, which ones the data cannot identify, and the prediction on the steering wheel.
"""

# %%
import numpy as np

from avglove import GEL_GLOVE, fit_glove
from avglove.metrics.weighting import band_centre_hz
from avglove.plotting import plot_fit, plot_prediction
from avglove.studies.fit import synthetic_measurement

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
data = synthetic_measurement(
    true, band_centre_hz(np.arange(14, 32)), noise=0.03, rng=1, std=True
)
fit = fit_glove(data, rng=1)
for name, value, (lo, hi), ok in zip(
    fit.names, fit.values, fit.ci95, fit.identifiable
):
    print(
        f"{name:5s} {value:11.4g}  95% {lo:10.4g} - {hi:<10.4g} "
        f"{'identified' if ok else 'not identified'}"
        f"  (true {true[name]:g})"
    )

# %%
plot_fit(fit)

# %%
plot_prediction(fit)
