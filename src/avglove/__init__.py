"""avglove: analysis and design of anti-vibration gloves for steering wheels and handles.

The Dong et al. lumped hand-arm model without (4 DOF) and with (6 DOF) a
glove, coupled to a base-excited steering wheel; its harmonic steady state and
a time-domain check; unweighted, relative and ISO 5349-1 W_h-weighted
transmissibility at the palm and fingers; and the ISO 10819 screening estimate.

Examples
--------
>>> import avglove as av
>>> w = av.weighted_transmissibility(av.GEL_GLOVE.replace(k_6=1e6), "low")
>>> round(w.T_fw, 3) < 1.1
True
"""

from ._version import __version__
from .errors import (
    AvgloveError,
    CompileCacheWarning,
    ConfigError,
    FrequencyError,
    ModelError,
    ParameterError,
    SingularSystemError,
)

_LAZY = {
    **dict.fromkeys(("GLOVED", "OUTPUTS", "UNGLOVED"), "core.handarm"),
    **dict.fromkeys(("BASE", "GROUND", "Dof", "LinearSystem", "Model", "SpringDamper"), "core.model"),
    **dict.fromkeys(
        ("GEL_GLOVE", "PARAMETER_NAMES", "TIES", "Parameters", "parameter_kind"), "core.parameters"
    ),
    **dict.fromkeys(("ScreeningResult", "screening_estimate"), "metrics.screening"),
    **dict.fromkeys(
        (
            "TransmissibilityResult",
            "WeightedTransmissibility",
            "transmissibility",
            "weighted_ratio",
            "weighted_transmissibility",
        ),
        "metrics.transmissibility",
    ),
    **dict.fromkeys(
        ("band_centre_hz", "band_numbers", "nominal_band_centre_hz", "wh_filter", "wh_weighting"),
        "metrics.weighting",
    ),
    "RANGES": "limits",
    **dict.fromkeys(("HarmonicResponse", "harmonic_response"), "solvers.harmonic"),
    **dict.fromkeys(("TimeDomainCheck", "time_domain_check"), "solvers.time"),
    **dict.fromkeys(("fit_glove", "Measurement"), "studies.fit"),
}
"""Where each public name lives: its module loads on first use, so ``import avglove`` (and the command line's
start, ``avglove --version``) does not wait for numpy, scipy, numba or pymoo."""


def __getattr__(name: str):  # noqa: ANN202 - module attribute hook
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


__all__ = [
    "__version__",
    "AvgloveError",
    "Measurement",
    "fit_glove",
    "BASE",
    "CompileCacheWarning",
    "ConfigError",
    "Dof",
    "FrequencyError",
    "GEL_GLOVE",
    "GLOVED",
    "GROUND",
    "HarmonicResponse",
    "LinearSystem",
    "Model",
    "ModelError",
    "OUTPUTS",
    "PARAMETER_NAMES",
    "ParameterError",
    "Parameters",
    "RANGES",
    "ScreeningResult",
    "SingularSystemError",
    "SpringDamper",
    "TIES",
    "TimeDomainCheck",
    "TransmissibilityResult",
    "UNGLOVED",
    "WeightedTransmissibility",
    "band_centre_hz",
    "band_numbers",
    "harmonic_response",
    "nominal_band_centre_hz",
    "parameter_kind",
    "screening_estimate",
    "time_domain_check",
    "transmissibility",
    "weighted_ratio",
    "weighted_transmissibility",
    "wh_filter",
    "wh_weighting",
]
