"""Figures of avglove results, a module per family. Every function returns the matplotlib figure.

matplotlib is imported only when a figure is drawn; scripts and tests select a
non-GUI backend (``MPLBACKEND=Agg``) as usual.

- :mod:`~avglove.plotting.base`: saving, log axes, panels;
- :mod:`~avglove.plotting.transmissibility`: curves, sweeps, the damping study, random excitation;
- :mod:`~avglove.plotting.optimization`: Pareto fronts;
- :mod:`~avglove.plotting.measured`: model against measurement, fits and predictions;
- :mod:`~avglove.plotting.time`: time histories;
- :mod:`~avglove.plotting.absorber`: absorbers and attractors;
- :mod:`~avglove.plotting.power`: vibration power shares;
- :mod:`~avglove.plotting.sensitivity`: Sobol indices;
- :mod:`~avglove.plotting.model`: a model's diagram;
- :mod:`~avglove.plotting.impedance`: driving-point impedance against ISO 10068.
"""

from __future__ import annotations

from .absorber import plot_absorber, plot_attractors
from .base import CI95_Z, save_figure, tidy_log_axes
from .impedance import plot_impedance
from .measured import plot_fit, plot_measured_errors, plot_measured_overlay, plot_prediction
from .model import model_layout, plot_model
from .optimization import plot_pareto_front
from .power import plot_power_shares
from .sensitivity import plot_sobol, plot_sobol_heatmap
from .time import plot_time_histories
from .transmissibility import (
    plot_curves,
    plot_damping,
    plot_random_transmissibility,
    plot_relative_comparison,
    plot_sweeps,
    plot_transmissibility,
)

__all__ = [
    "CI95_Z",
    "save_figure",
    "tidy_log_axes",
    "plot_impedance",
    "plot_transmissibility",
    "plot_relative_comparison",
    "plot_random_transmissibility",
    "plot_sweeps",
    "plot_damping",
    "plot_curves",
    "plot_pareto_front",
    "plot_measured_overlay",
    "plot_measured_errors",
    "plot_fit",
    "plot_prediction",
    "plot_time_histories",
    "plot_absorber",
    "plot_attractors",
    "plot_power_shares",
    "plot_sobol",
    "plot_sobol_heatmap",
    "model_layout",
    "plot_model",
]
