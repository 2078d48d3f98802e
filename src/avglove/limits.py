"""The limits, choices and defaults that the command line states before anything runs.

Each is defined here once and re-exported by the module it belongs to (``RANGES`` by
:mod:`avglove.metrics.weighting`, ``MAX_FREQUENCY_HZ`` by :mod:`avglove.core.checks`, ...), so the
two names are the same object. This module imports no numerical library (only the thesis's tables,
read from JSON): ``avglove --help`` and ``avglove COMMAND --help`` build every parser from it
without loading numpy, scipy, numba, pymoo, Dask or matplotlib.

Examples
--------
>>> from avglove.limits import RANGES
>>> RANGES["medium"]
(14, 23)
"""

from __future__ import annotations

from collections.abc import Mapping
from importlib import resources
from typing import Any

from .thesis import thesis_values

__all__ = [
    "MAX_INPUT_BYTES",
    "MAX_FREQUENCY_HZ",
    "VARIANTS",
    "HAND_ARM_NAMES",
    "RANGES",
    "RANGES_SPAN",
    "SITES",
    "MAX_HARMONIC",
    "MAX_FORCED_HARMONIC",
    "RANDOM_STARTS",
    "MIN_SIGNAL_RATE_HZ",
    "MIN_FREQUENCY_HZ",
    "SPECTRA",
    "DEFAULT_PSD",
    "RANDOM_DEFAULTS",
    "HAND_BOUND_FACTOR",
    "LOSSES",
    "BOOTSTRAP_METHODS",
    "DEFAULT_SAMPLES",
    "DEFAULT_TOLERANCE",
    "MAX_SAMPLES",
    "ABSORBER_LIMITS",
    "MIN_DAMPING_RATIO",
    "EU_ACTION_VALUE_M_S2",
    "EU_LIMIT_VALUE_M_S2",
    "OBJECTIVE_SETS",
    "AXES",
    "EXPORT_SYSTEMS",
    "LINEAR_ABSORBERS",
    "EXPORT_IO",
    "HANDS",
    "DEFAULT_HAND",
    "ISO10068_SPAN_HZ",
    "MAX_FORCE_N",
    "MAX_VIBRATION_M_S2",
]

_TABLE = thesis_values()

MAX_INPUT_BYTES = 64 * 2**20
"""The largest input file avglove reads (64 MiB): a measurement or a configuration is far smaller."""

MAX_FREQUENCY_HZ = 1e5
"""The highest frequency accepted (Hz): 80 times the top of the W_h band, far past the lumped model's range."""

VARIANTS = ("tva", "tva-inerter", "nltva", "nltva-inerter")
"""The absorber variants: with an inerter, a cubic spring, both or neither."""

_GLOVE_STIFFNESS = {f"{kind}_{i}" for kind in "kc" for i in (4, 5, 6, 7)}
_HANDLE = ("m_H", "k_s", "c_s")

HAND_ARM_NAMES: tuple[str, ...] = tuple(
    name
    for name in _TABLE["table_4_1_gel_glove"]
    if not name.startswith("m_g") and name not in _GLOVE_STIFFNESS and name not in _HANDLE
)
"""The hand-arm system's parameters (not the glove, not the steering wheel), in Table 4.1's order."""

RANGES: Mapping[str, tuple[int, int]] = {
    name: (int(lo), int(hi)) for name, (lo, hi) in _TABLE["optimization"]["ranges_band_numbers"].items()
}
"""The thesis's named band ranges (inclusive band numbers): low 6..14, medium 14..23, high 23..31."""

RANGES_SPAN: tuple[int, int] = (min(lo for lo, _ in RANGES.values()), max(hi for _, hi in RANGES.values()))
"""The first and the last band of the named ranges taken together: 6 and 31."""


SITES = ("palm", "finger")
"""The measured sites: the outputs ``palm`` (``z_p``) and ``finger`` (``z_f``)."""

MAX_HARMONIC = 25
"""The highest harmonic the balance takes (odd)."""

MAX_FORCED_HARMONIC = 120
"""The most harmonics of a periodic force the forced balance takes (its Jacobian is dense)."""

RANDOM_STARTS = 8
"""Seeded random starts per band of the basin check (besides the start from rest)."""

MIN_SIGNAL_RATE_HZ = 2500.0
"""The lowest sample rate of an acceleration record (Hz): W_h weights content up to 1250 Hz."""

MIN_FREQUENCY_HZ = 0.01
"""The lowest frequency of a power (Hz): per unit acceleration the base moves 1 / omega^2 (2.5 km at 0.01 Hz)."""

SPECTRA = ("flat", "wh")
"""Named band spectra: 1 m/s^2 rms per band, and the same W_h-weighted."""

DEFAULT_PSD = float(_TABLE["random_excitation_psd_m2_s4_per_hz"])
"""The thesis's flat PSD of the random base acceleration, 3.0 (m/s^2)^2/Hz."""

RANDOM_DEFAULTS: Mapping[str, Any] = {
    "duration_s": 60.0,
    "fs_hz": 5000.0,
    "psd": DEFAULT_PSD,
    "band_hz": (4.0, 1250.0),
    "resolution_hz": 1.25,
    "settle_s": 2.0,
}
"""The documented defaults of :func:`avglove.studies.random_excitation.random_transmissibility`."""


HAND_BOUND_FACTOR = 3.0
"""A fitted parameter outside the nine glove variables, named without ``bounds``, spans its value / 3 to x 3."""

LOSSES = ("linear", "soft_l1", "huber")
"""The losses of :func:`scipy.optimize.least_squares` a fit may use."""

BOOTSTRAP_METHODS = ("studentized", "percentile")
"""How the bootstrap's intervals are formed from its refits of leverage-corrected residuals."""

DEFAULT_SAMPLES = 1024
"""The first base sample N of a Sobol study (Saltelli's N; the model runs N (2k + 2) times)."""

DEFAULT_TOLERANCE = 0.02
"""A Sobol study's doubling of N stops once every ST_conf is below this."""

MAX_SAMPLES = 32768
"""The largest base sample N a Sobol study's doubling reaches by default."""


def _band_centre_hz(band: int) -> float:
    """The exact centre of one-third-octave band ``band`` (Hz), as :func:`~avglove.metrics.weighting.band_centre_hz`."""
    return 10.0 ** (band / 10.0)


ABSORBER_LIMITS: Mapping[str, tuple[float, float]] = {
    "mass_ratio": (1e-3, 1.0),
    "f_a_hz": (
        _band_centre_hz(RANGES_SPAN[0]) / 2,
        _band_centre_hz(RANGES_SPAN[1]) * 2,
    ),
    "zeta_a": (0.01, 0.5),
    "inertance_ratio": (0.0, 0.5),
}
"""The widest absorber a design may have, as the optimizer bounds it (any range):
mass ratio ``m_a / m_H`` up to 1 (:func:`~avglove.studies.absorber.absorber_space` caps it lower by
``max_mass_ratio``), tuning frequency from half the lowest range's first band
centre to twice the highest range's last (Hz), damping ratio, inertance ratio
``b_a / m_H``."""


MIN_DAMPING_RATIO = 0.05
"""The least absorber damping ratio a design may have by default: an elastomer's loss factor ``eta = 2 zeta``
is seldom below 0.1, and a fluid damper reaches more (the optimizer's default lower bound)."""

EU_ACTION_VALUE_M_S2 = 2.5
"""The daily exposure action value for hand-arm vibration of Directive 2002/44/EC, ``A(8)`` (m/s^2, W_h-weighted)."""

EU_LIMIT_VALUE_M_S2 = 5.0
"""The daily exposure limit value for hand-arm vibration of Directive 2002/44/EC, ``A(8)`` (m/s^2, W_h-weighted)."""

OBJECTIVE_SETS = ("weighted", "vpa")
"""The objectives ``optimize --objectives`` offers, by name (:data:`avglove.optimize.problem.PROBLEMS`)."""

AXES = ("x_h", "y_h", "z_h")
"""The translational axes of the basicentric coordinate system of ISO 5349-1 (the hand's axes)."""

DEFAULT_HAND = "thesis"
"""The hand every command evaluates unless ``--hand`` names another: the thesis's Table 4.1 model."""

HANDS: tuple[str, ...] = (DEFAULT_HAND,) + tuple(
    sorted(
        entry.name.removesuffix(".toml")
        for entry in resources.files("avglove").joinpath("data/hands").iterdir()
        if entry.name.endswith(".toml") and entry.name != f"{DEFAULT_HAND}.toml"
    )
)
"""The published hand-arm models shipped as presets (``data/hands/NAME.toml``), the thesis's first."""

ISO10068_SPAN_HZ = (10.0, 500.0)
"""The frequencies the reference impedance of ISO 10068:2012 covers (Hz): its first and last one-third-octave centre."""

MAX_FORCE_N = 1e6
"""The largest force amplitude a tool's force may have (N): a blow's peak, a measured tone, a record's sample."""

MAX_VIBRATION_M_S2 = 1e4
"""The largest vibration total value a task of the day may have (m/s^2): far above any tool's, a typo beyond."""

EXPORT_SYSTEMS = ("wheel", "hand", "tool")
"""What ``avglove export`` hands to other tools: the hand on the steering wheel (base-excited), the hand alone
at its driving point (the handle's motion the base), the hand holding a force-driven tool."""

LINEAR_ABSORBERS = ("tva", "tva-inerter")
"""The absorbers a state space can hold (a cubic spring has no state-space form)."""

EXPORT_IO = {
    "wheel": (("base_acceleration",), ("acceleration:palm", "acceleration:finger", "acceleration:z_H")),
    "hand": (("base_acceleration",), ("acceleration:palm", "acceleration:finger", "base_force")),
    "tool": (("force:tool",), ("acceleration:handle", "acceleration:palm", "acceleration:finger")),
}
"""Each exported system's inputs and outputs where none are named."""
