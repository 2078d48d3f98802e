"""The options of ``avglove tool``: the force, the treatments, the optimization; each with its limits and
default (:data:`DEFAULTS`, the default of every option whose parser default is ``None``); and ``--task``
parsed (:func:`parse_tasks`)."""

from __future__ import annotations

import argparse
import math
from typing import Any

from ..errors import AvgloveError
from ..limits import (
    AXES,
    MAX_FORCE_N,
    MAX_FORCED_HARMONIC,
    MAX_FREQUENCY_HZ,
    MAX_VIBRATION_M_S2,
    VARIANTS,
)
from ._axes import add_axis_options
from ._common import INPUT_FILE, choice, integer, real
from ._options import (
    add_hand_option,
    add_nsga2_options,
    add_output_options,
    add_parameter_options,
    add_report_options,
)

EXCITATIONS = ("pulse", "unbalance", "spectrum")


DEFAULTS = {
    "tool_mass": 5.0,
    "handle_mass": 0.3,
    "mount_damping_ratio": 0.1,
    "excitation": "pulse",
    "blow_hz": 40.0,
    "peak_force_n": 800.0,
    "pulse_ms": 3.0,
    "pulse_shape": "half-sine",
    "unbalance_kg_m": 2e-4,
    "rotation_hz": 140.0,
    "harmonics": 200,
    "k_nl": 1e9,
    "glove": "gel",
    "absorber": "none",
    "absorber_on": "tool",
    "mass_ratio": 0.1,
    "damping_ratio": 0.1,
    "inertance_ratio": 0.05,
    "hours": 2.0,
    "pop": 40,
    "generations": 40,
    "seed": 1,
    "feed_force_n": 100.0,
    "max_deflection_mm": 5.0,
}
"""The documented default of every option whose parser default is ``None``."""


NONLINEAR_HARMONICS = 100
"""The harmonics of a pulse train kept by default with a nonlinear absorber."""


MAX_HARMONICS = 2000
"""The most harmonics of a pulse train (and at most what stays below 100 kHz)."""


def _option(parser: argparse.ArgumentParser, name: str, kind: Any, metavar: str, text: str) -> None:
    key = name.removeprefix("--").replace("-", "_")
    parser.add_argument(name, type=kind, metavar=metavar, help=f"{text} (default: {DEFAULTS[key]:g})")


def _add_force_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--excitation",
        type=choice(*EXCITATIONS),
        metavar="KIND",
        help="the operating force on the tool body: pulse (a percussive mechanism's blows), unbalance "
        "(a rotating unbalance) or spectrum (measured tones, --force-spectrum) (default: pulse)",
    )
    _option(parser, "--blow-hz", real(0.5, 1000, unit="Hz"), "HZ", "pulse: blow frequency in Hz, 0.5 to 1000")
    _option(
        parser,
        "--peak-force-n",
        real(0, MAX_FORCE_N, unit="N", low_open=True),
        "N",
        f"pulse: peak force of a blow in N, > 0 to {MAX_FORCE_N:g}",
    )
    _option(
        parser,
        "--pulse-ms",
        real(0, 2000, unit="ms", low_open=True),
        "MS",
        "pulse: length of a blow in ms, > 0 and at most a blow period",
    )
    parser.add_argument(
        "--pulse-shape",
        type=choice("half-sine", "rectangle"),
        metavar="SHAPE",
        help="pulse: half-sine or rectangle (default: half-sine)",
    )
    parser.add_argument(
        "--pulse-record",
        metavar="CSV",
        help="pulse: one measured period of the force instead of a shape, one column force_n, evenly "
        "sampled, repeated at --blow-hz; " + INPUT_FILE + " (default: none)",
    )
    _option(
        parser,
        "--unbalance-kg-m",
        real(0, 1, unit="kg m", low_open=True),
        "ME",
        "unbalance: m e in kg m, > 0 to 1",
    )
    _option(
        parser,
        "--rotation-hz",
        real(0.5, 2000, unit="Hz"),
        "HZ",
        "unbalance: rotation frequency in Hz, 0.5 to 2000",
    )
    parser.add_argument(
        "--force-spectrum",
        metavar="CSV",
        help="spectrum: measured force tones, columns frequency_hz,amplitude_n (peak N), or a column per axis "
        "(amplitude_x_h_n, amplitude_y_h_n, amplitude_z_h_n; a_hv over them); " + INPUT_FILE,
    )
    parser.add_argument(
        "--force-axis",
        type=choice(*AXES),
        metavar="AXIS",
        help="the axis a one-axis force acts along (the blows' feed axis, an unbalance on one axis, "
        "amplitude_n): with it the output is three-axis, a_hv (default: the --hand's axis, one-axis output)",
    )
    parser.add_argument(
        "--rotation-axis",
        type=choice(*AXES),
        metavar="AXIS",
        help="unbalance: the spindle's axis; the force turns across it, the same amplitude on the two other "
        "axes 90 degrees apart, and the output is three-axis, a_hv (default: none, the force on one axis)",
    )
    _option(
        parser,
        "--harmonics",
        integer(1, MAX_HARMONICS),
        "H",
        f"pulse: harmonics of the blow frequency kept, 1 to {MAX_HARMONICS} (and below {MAX_FREQUENCY_HZ:g} Hz), "
        f"at most {MAX_FORCED_HARMONIC} with a nonlinear absorber ({NONLINEAR_HARMONICS} by default there); "
        "the force and a_hw the rest would add are reported",
    )


def _add_treatment_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--glove",
        type=choice("gel", "none"),
        metavar="GLOVE",
        help="gel: add the configuration 'glove', the gel glove of Table 4.1 with --set/--config applied; "
        "none: bare hands only (default: gel)",
    )
    parser.add_argument(
        "--absorber",
        type=choice("none", *VARIANTS),
        metavar="VARIANT",
        help="a vibration absorber: tva, tva-inerter, or with a cubic spring (nltva, nltva-inerter; every "
        "harmonic balanced together): adds the configurations 'absorber' (and 'combined') (default: none)",
    )
    parser.add_argument(
        "--absorber-on",
        type=choice("tool", "handle"),
        metavar="PLACE",
        help="where the absorber hangs: the tool body or the handle (default: tool)",
    )
    _option(parser, "--mass-ratio", real(0.001, 1), "MU", "absorber mass / tool mass m_a/m_T, 0.001 to 1")
    parser.add_argument(
        "--tuning-hz",
        type=real(0.5, 5000, unit="Hz"),
        metavar="HZ",
        help="absorber tuning frequency in Hz, 0.5 to 5000 (default: the force's first harmonic)",
    )
    _option(parser, "--damping-ratio", real(0.001, 1), "ZETA", "absorber damping ratio, 0.001 to 1")
    _option(
        parser,
        "--k-nl",
        real(0, 1e13, unit="N/m^3"),
        "K",
        "nltva, nltva-inerter: cubic stiffness of the absorber's spring in N/m^3, 0 to 1e+13",
    )
    _option(
        parser, "--inertance-ratio", real(0, 1), "R", "tva-inerter: inertance / tool mass b_a/m_T, 0 to 1"
    )
    parser.add_argument(
        "--task",
        dest="tasks",
        nargs="+",
        action="extend",
        default=[],
        metavar="NAME=A_HV:HOURS",
        help="other tasks of the same day, each its vibration total value in m/s^2 and hours, e.g. "
        "--task grinder=3.2:1.5: the JSON's day gives each configuration's A(8) = sqrt(sum a_i^2 T_i / 8 h) "
        "with this tool's --hours and every task's exposure points (default: this tool only)",
    )
    _option(
        parser,
        "--hours",
        real(0, 24, unit="h", low_open=True),
        "H",
        "trigger time a day in hours for A(8), > 0 to 24",
    )


def _add_optimize_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--optimize",
        type=choice("mount", "absorber"),
        metavar="WHAT",
        help="NSGA-II (pymoo) over the handle's and the fingers' a_hw: the resilient mount (k_h, its damping "
        "ratio) or a tuned absorber (mass ratio, tuning, damping) on --absorber-on; its Set 2 is added as the "
        "configuration 'optimized' (default: no optimization)",
    )
    parser.add_argument(
        "--optimize-glove",
        action="store_true",
        help="with --optimize: hold the tool in the glove and optimize its nine variables (Sec. 5.2) too "
        "(default: the bare hand)",
    )

    add_nsga2_options(
        parser, DEFAULTS, when="with --optimize: ", seed="with --optimize: NSGA-II's random seed"
    )
    _option(
        parser,
        "--feed-force-n",
        real(0, 1000, unit="N", low_open=True),
        "N",
        "with --optimize mount: the operator's feed force the mount carries, > 0 to 1000 N",
    )
    _option(
        parser,
        "--max-deflection-mm",
        real(0, 100, unit="mm", low_open=True),
        "MM",
        "with --optimize mount: the most the handle may sink under the feed force, > 0 to 100 mm; "
        "with the feed force it bounds the mount's stiffness from below",
    )


def add_arguments(parser: argparse.ArgumentParser) -> None:
    _option(parser, "--tool-mass", real(0.1, 100, unit="kg"), "KG", "tool body mass m_T in kg, 0.1 to 100")
    _option(parser, "--handle-mass", real(0.01, 20, unit="kg"), "KG", "handle mass m_hd in kg, 0.01 to 20")
    parser.add_argument(
        "--mount-stiffness",
        type=real(100, 1e8, unit="N/m"),
        metavar="K",
        help="stiffness k_h of a resilient handle mount in N/m, 100 to 1e+08: adds the configurations "
        "'mount' (and 'combined') (default: no mount, the handle bolted to the body)",
    )
    _option(
        parser,
        "--mount-damping-ratio",
        real(0, 2),
        "ZETA",
        "damping of the mount as a ratio of critical for the handle mass, c_h = 2 zeta sqrt(k_h m_hd), 0 to 2",
    )
    _add_force_options(parser)
    _add_treatment_options(parser)
    _add_optimize_options(parser)
    add_output_options(
        parser,
        required=False,
        what="tool.json, tool.csv and optimization/ (pareto.csv, summary.json)",
        resume=True,
    )
    add_hand_option(parser)
    add_axis_options(parser, "the tool (an axis without one: the tool alone there, the handle only)")
    add_parameter_options(parser)
    add_report_options(parser)


def parse_tasks(texts: list[str]) -> list[tuple[str, float, float]]:
    """``--task NAME=A_HV:HOURS`` as ``(name, a_hv, hours)``."""
    out = []
    for text in texts:
        name, equals, rest = text.partition("=")
        a_text, colon, hours_text = rest.partition(":")
        try:
            a_hv, hours = float(a_text), float(hours_text)
        except ValueError:
            a_hv = hours = float("nan")
        if not (equals and colon and name.strip()) or not (
            math.isfinite(a_hv) and 0 <= a_hv <= MAX_VIBRATION_M_S2
        ):
            raise AvgloveError(
                f"--task {text!r} is not allowed: NAME=A_HV:HOURS, a_hv from 0 to {MAX_VIBRATION_M_S2:g} m/s^2, "
                "e.g. grinder=3.2:1.5"
            )
        if not (math.isfinite(hours) and 0 < hours <= 24):
            raise AvgloveError(
                f"--task {text!r}: hours {hours_text!r} is not allowed: a number > 0 and <= 24"
            )
        out.append((name.strip(), a_hv, hours))
    names = [t[0] for t in out]
    if len(set(names)) != len(names) or "this tool" in names:
        raise AvgloveError(f"--task names must differ from each other and from 'this tool'; got {names}")
    return out
