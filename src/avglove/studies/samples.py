"""Sample input files for the commands that read measurements: made by the model, seeded, shipped.

A new user needs a file of the right shape before they have one of their own:

- ``fit``: a "measured" relative palm and finger transmissibility (``avglove fit --measured``) of the
  worked example glove of the report (:data:`~avglove.studies.fit.EXAMPLE_GLOVE`) in the 18
  one-third-octave bands 25-1250 Hz, times 3% multiplicative noise, with std columns;
- ``compare``: the same kind of curve as ``compare --measured`` names it (``palm_relative``,
  ``finger_relative``), the gel glove of Table 4.1 in the bands 4-1250 Hz, times 3% noise;
- ``exposure``: a one-third-octave acceleration spectrum of a handle (``exposure --spectrum``):
  the thesis's flat random excitation (``random_excitation_psd_m2_s4_per_hz``) as band r.m.s.
  values in the bands 4-1250 Hz;
- ``exposure-3axis``: a triaxial acceleration record of a handle (``exposure --signal``), 1 s at
  3200 Hz: band-limited Gaussian noise (4-1250 Hz, seeded) on each axis, a flat PSD of 0.16, 0.08 and
  0.04 times the thesis's (``z_h``, ``x_h``, ``y_h``; :data:`TRIAXIAL_LEVELS`), to 0.1 mm/s^2;
- ``impedance-x``, ``impedance-y``, ``impedance-z``: a driving-point impedance (``fit-hand --measured``):
  the ISO 10068:2012 reference mean of that axis at its 18 centres, 10-500 Hz (not made by the model:
  read from the shipped reference, :data:`~avglove.metrics.impedance.ISO10068_SOURCE`).

The files ship in ``avglove/data/samples``; :func:`sample_path` finds them and ``avglove sample NAME``
prints the path. :func:`sample_columns` makes each from the model, and a test checks the shipped files
are exactly what it makes.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import AvgloveError

__all__ = ["SAMPLES", "sample_columns", "sample_path", "write_samples"]

SAMPLES = {
    "fit": "a measured relative palm and finger transmissibility with std columns (avglove fit --measured)",
    "compare": "a measured relative palm and finger transmissibility (avglove compare --measured)",
    "exposure": "a one-third-octave acceleration spectrum of a handle (avglove exposure --spectrum)",
    "exposure-3axis": "a triaxial acceleration record of a handle, x_h, y_h, z_h (avglove exposure --signal)",
    **{
        f"impedance-{axis[0]}": f"the ISO 10068 mean driving-point impedance, {axis} (avglove fit-hand --measured)"
        for axis in ("x_h", "y_h", "z_h")
    },
}
"""The samples by name, with what each is for."""

SEED = 1
"""The seed of the samples' noise."""


def sample_columns(name: str) -> dict[str, np.ndarray]:
    """The columns of sample ``name``, made by the model (seeded).

    Parameters
    ----------
    name : {"fit", "compare", "exposure", "exposure-3axis", "impedance-x", "impedance-y", "impedance-z"}
        The sample.

    Returns
    -------
    dict of str to ndarray
        Its columns, in order.

    Examples
    --------
    >>> list(sample_columns("exposure"))
    ['frequency_hz', 'acceleration_rms_m_s2']
    """
    from ..core.parameters import GEL_GLOVE
    from ..metrics.transmissibility import transmissibility
    from ..metrics.weighting import band_centre_hz
    from .fit import EXAMPLE_GLOVE, synthetic_measurement

    if name not in SAMPLES:
        raise AvgloveError(f"sample {name!r} is not one of {', '.join(SAMPLES)}")
    if name.startswith("impedance-"):
        from ..metrics.impedance import iso10068_range

        reference = iso10068_range(f"{name[-1]}_h")
        return {
            "frequency_hz": reference.frequency_hz,
            "modulus": reference.modulus_mean,
            "phase_deg": reference.phase_mean_deg,
        }
    if name == "exposure-3axis":
        return _triaxial_record()
    if name == "fit":
        m = synthetic_measurement(
            GEL_GLOVE.replace(**EXAMPLE_GLOVE),
            band_centre_hz(np.arange(14, 32)),
            noise=0.03,
            rng=SEED,
            std=True,
        )
        return {
            "frequency_hz": m.frequency_hz,
            "T_p": m.T_p,
            "T_f": m.T_f,
            "T_p_std": m.T_p_std,
            "T_f_std": m.T_f_std,
        }
    f = band_centre_hz(np.arange(6, 32))
    if name == "compare":
        r = transmissibility(GEL_GLOVE, f)
        noise = np.random.default_rng(SEED).standard_normal((2, f.size)) * np.log10(1.03)
        return {
            "frequency_hz": f,
            "palm_relative": np.ravel(r.palm.relative) * 10 ** noise[0],
            "finger_relative": np.ravel(r.finger.relative) * 10 ** noise[1],
        }
    from ..excitation import DEFAULT_PSD

    width = f * (10 ** (1 / 20) - 10 ** (-1 / 20))  # the one-third-octave bands' widths (base 10)
    return {"frequency_hz": f, "acceleration_rms_m_s2": np.sqrt(DEFAULT_PSD * width)}


TRIAXIAL_RATE_HZ = 3200.0
"""The sample rate of ``exposure-3axis`` (Hz): above twice 1250 Hz, and its sample times exact in decimals."""

TRIAXIAL_LEVELS = {"x_h": 0.08, "y_h": 0.04, "z_h": 0.16}
"""The PSD of each axis of ``exposure-3axis``, as a fraction of the thesis's flat random excitation."""


def _triaxial_record() -> dict[str, np.ndarray]:
    from ..excitation import DEFAULT_PSD, band_limited_noise
    from ..io import AXIS_COLUMNS

    rng = np.random.default_rng(SEED)
    out = {"time_s": np.arange(int(TRIAXIAL_RATE_HZ)) / TRIAXIAL_RATE_HZ}
    for axis, level in TRIAXIAL_LEVELS.items():
        noise = band_limited_noise(1.0, TRIAXIAL_RATE_HZ, DEFAULT_PSD * level, rng=rng)
        out[AXIS_COLUMNS[axis]] = np.round(noise.acceleration_m_s2, 4)
    return out


def sample_path(name: str) -> Path:
    """The shipped file of sample ``name``.

    Parameters
    ----------
    name : {"fit", "compare", "exposure"}
        The sample.

    Returns
    -------
    Path
        The CSV file.

    Examples
    --------
    >>> sample_path("fit").name
    'fit.csv'
    """
    if name not in SAMPLES:
        raise AvgloveError(f"sample {name!r} is not one of {', '.join(SAMPLES)}")
    return Path(str(resources.files("avglove").joinpath("data", "samples", f"{name}.csv")))


def write_samples(folder: Any) -> list[Path]:
    """Write every sample into ``folder`` (how the shipped files are made).

    Parameters
    ----------
    folder : path
        The folder written.

    Returns
    -------
    list of Path
        The files.

    Examples
    --------
    >>> import tempfile
    >>> [p.name for p in write_samples(tempfile.mkdtemp())][:4]
    ['fit.csv', 'compare.csv', 'exposure.csv', 'exposure-3axis.csv']
    """
    from ..results import write_csv

    return [write_csv(sample_columns(name), Path(folder) / f"{name}.csv") for name in SAMPLES]
