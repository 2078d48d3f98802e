"""``avglove fit``: identify a glove's model from its measured transmissibility, then predict it on the wheel."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import AvgloveError
from ._common import INPUT_FILE, Command, folder_name, table
from ._fit_options import add_fit_options, checked_space, enough_values, fit_value, parameter_table, run_fit
from ._options import (
    add_hand_option,
    add_output_options,
    add_parameter_options,
    add_record_option,
    add_report_options,
    hand_and_parameters,
    output_folder,
    records_of,
    with_hand,
)

__all__ = ["COMMAND"]

FINISHED = ("fit.json",)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from ..limits import HAND_BOUND_FACTOR

    parser.add_argument(
        "--measured",
        required=True,
        metavar="CSV",
        help="the measured relative transmissibility: columns frequency_hz, T_p (palm, gloved over "
        "bare hand, the ISO 10819 quantity), optionally T_f (fingers) and T_p_std, T_f_std "
        "(standard deviations, used as weights); compare's names palm_relative, finger_relative (and "
        "their _std) are read as the same; increasing frequencies, narrow band or band centres; or a "
        "Universal File (.uff, .unv) of FRF records named T_p, T_f (their moduli); " + INPUT_FILE,
    )
    add_record_option(parser, "T_p, T_f")
    parser.add_argument(
        "--params",
        nargs="+",
        metavar="NAME",
        help="the parameters fitted (default: the nine glove variables of Sec. 5.2, m_g3 k_4 k_5 "
        f"k_6 k_7 c_4 c_5 c_6 c_7, within its bounds; another parameter spans its value / "
        f"{HAND_BOUND_FACTOR:g} to x {HAND_BOUND_FACTOR:g} unless --bounds gives it)",
    )
    add_fit_options(parser, seed="the sample, the bootstrap and the prediction", example="k_6=1e5,5e5")
    add_output_options(parser, required=True, what="fit.json, fit.csv, fit.png and prediction.png")
    add_hand_option(parser)
    add_parameter_options(parser)
    add_report_options(parser)


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    import json

    from ..core.parameters import GEL_GLOVE
    from ..limits import HAND_ARM_NAMES
    from ..studies.fit import Measurement, fit_glove, fit_space

    measurement = Measurement.from_csv(args.measured, "--measured", records_of(args))
    space, bounds = checked_space(args, fit_space, "k_6=1e5,5e5")
    hand, params = hand_and_parameters(args)
    foreign = [n for n in space.names if n in HAND_ARM_NAMES and not hand.takes_parameter_set]
    if foreign:
        raise AvgloveError(
            f"--params {foreign[0]} does not apply: hand {hand.name!r} does not use it (on another hand, fit "
            "names glove parameters; fit-hand identifies a hand)"
        )
    fixed = [n for n in space.names if params[n] != GEL_GLOVE[n]]
    if fixed:
        raise AvgloveError(
            f"--set/--config {fixed[0]} does not apply: {fixed[0]} is fitted (leave it out of "
            "--params to fix it)"
        )
    enough_values(args, measurement.n_values, len(space.names))
    out = output_folder(args)
    fit = run_fit(
        args,
        "fit",
        len(space.names),
        lambda **settings: fit_glove(
            measurement, params=space.names, bounds=bounds, base=params, hand=hand, **settings
        ),
    )
    data = fit.to_dict()
    if not hand.is_thesis:
        data["hand"] = hand.name
    data["settings"]["measured"] = args.measured
    data["settings"]["seed"] = fit_value(args, "seed")
    goodness = data["goodness_of_fit"]
    if not goodness["model_adequate"]:
        import sys

        print(
            f"avglove fit: warning: the model does not explain the data ({goodness['reason']}); the intervals "
            "and identifiability are conditional on it",
            file=sys.stderr,
        )
    _, text = with_hand(hand, {}, _text(fit, data))
    from ..files import atomic_write_text
    from ..plotting import save_figure

    fit.to_csv(out / "fit.csv")
    save_figure(fit.plot(), out / "fit.png")
    save_figure(fit.plot_prediction(), out / "prediction.png")
    atomic_write_text(out / "fit.json", json.dumps(data, indent=2, allow_nan=False) + "\n")
    text += f"\nwritten to {folder_name(out)}"
    return data, text


def _text(fit: Any, data: dict[str, Any]) -> str:
    """The table a person reads: parameters, residual, adequacy, outliers, prediction and screening."""
    measurement = fit.measurement
    goodness = data["goodness_of_fit"]
    text = parameter_table(data["parameters"], fit.bootstrap)
    text += (
        f"\nresidual RMS {fit.residual_rms_log10:.4g} in log10 ({fit.residual_rms_percent:.3g}%) over "
        f"{measurement.n_values} values ({', '.join(measurement.curves)})"
    )
    text += "\n" + "\n".join(
        f"{n}: {r}" for n, r, ok in zip(fit.names, fit.reasons, fit.identifiable) if not ok
    )
    text += f"\nmodel adequate: {'yes' if goodness['model_adequate'] else 'no'}: {goodness['reason']}"
    if data["outlier_bands"]:
        text += "\noutliers: " + ", ".join(
            f"{o['site']} at {o['frequency_hz']:.4g} Hz (standardized residual {o['standardized_residual']:+.3g})"
            for o in data["outlier_bands"]
        )
        without = data["without_outlier_bands"]
        if "goodness_of_fit" in without:
            text += f"; without them: {without['goodness_of_fit']['reason']}"
    if data["identifiability_note"]:
        text += "\n" + data["identifiability_note"]
    text += "\n\n" + table(
        ["range", "T_pw", "T_pw 95%", "T_fw", "T_fw 95%"],
        [
            [
                name,
                v["T_pw"],
                f"{v['T_pw_ci95'][0]:.4g}-{v['T_pw_ci95'][1]:.4g}",
                v["T_fw"],
                f"{v['T_fw_ci95'][0]:.4g}-{v['T_fw_ci95'][1]:.4g}",
            ]
            for name, v in fit.performance.items()
        ],
    )
    outside = [name for name, v in fit.performance.items() if v["extrapolated"]]
    if outside:
        low, high = next(iter(fit.performance.values()))["measured_hz"]
        text += (
            f"\nextrapolated: the {', '.join(outside)} range{'s have' if len(outside) > 1 else ' has'} bands outside "
            f"the measured {low:.4g}-{high:.4g} Hz"
        )
    text += "\n" + "\n".join(
        f"screening, {s['label']}: medium {s['medium']:.4g} ({s['medium_ci95'][0]:.4g}-{s['medium_ci95'][1]:.4g}, "
        f"limit {s['medium_max']:g}), high {s['high']:.4g} ({s['high_ci95'][0]:.4g}-{s['high_ci95'][1]:.4g}, limit "
        f"{s['high_max']:g}): {'pass' if s['passed'] else 'fail'} (passes in {s['pass_probability']:.0%} of the "
        "parameter sets)"
        for s in fit.screening.values()
    )
    return text


COMMAND = Command(
    "fit",
    "identify a glove's model from its measured transmissibility, then predict it on the steering wheel",
    "Weighted least squares on log transmissibility (scipy least_squares, stiffness and damping in log10) from a "
    "seeded Sobol sample screened with the batched kernel, the best --starts refined; standard errors, 95% "
    "intervals (Jacobian, or a residual bootstrap), correlations and which parameters the data cannot identify; "
    "then T_pw, T_fw per range and the ISO 10819 screening estimate of the fitted glove with 95% intervals.",
    add_arguments,
    run,
    FINISHED,
)
"""The ``avglove fit`` command: its options and what it runs."""
