"""``avglove screen``: the model-based ISO 10819 screening estimate."""

from __future__ import annotations

import argparse
from typing import Any

from ..thesis import thesis_values
from ._common import Command
from ._options import add_hand_option, add_parameter_options, add_report_options, hand_on_wheel, with_hand

__all__ = ["COMMAND"]

_ISO = thesis_values()["iso_10819_screening"]
_DESCRIPTION = (
    f"ISO 10819 screening estimate: palm transmissibility <= {_ISO['T_M_max']:.2f} "
    f"({_ISO['medium_hz'][0]}-{_ISO['medium_hz'][1]} Hz) and <= {_ISO['T_H_max']:.2f} "
    f"({_ISO['high_hz'][0]}-{_ISO['high_hz'][1]} Hz), in the thesis's weighted form and the ISO "
    "10819:2013 band-mean form."
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_hand_option(parser)
    add_parameter_options(parser)
    add_report_options(parser)


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from ..metrics.screening import SCREENING_CENTRES_HZ, screening_estimate
    from ..metrics.transmissibility import transmissibility

    hand, values, models = hand_on_wheel(args)
    result = screening_estimate(None, response=transmissibility(values, SCREENING_CENTRES_HZ, **models))
    lines = ["ISO 10819 screening estimate (model-based, not a certification)"]
    for criterion, (m, h) in ((result.weighted, ("T_M", "T_H")), (result.band_mean, ("TR_M", "TR_H"))):
        lines.append(f"  {criterion.label}")
        for name, value, limit in (
            (m, criterion.medium, criterion.medium_max),
            (h, criterion.high, criterion.high_max),
        ):
            mark = "pass" if value <= limit else "fail"
            lines.append(f"    {name} = {value:.4f}  (limit <= {limit:.2f}: {mark})")
        lines.append(f"    -> {'pass' if criterion.passed else 'fail'}")
    lines.append(f"verdict (thesis's weighted form): {result.verdict}")
    return with_hand(hand, result.to_dict(), "\n".join(lines))


COMMAND = Command(
    "screen",
    "model-based ISO 10819 screening estimate and verdict",
    _DESCRIPTION,
    add_arguments,
    run,
)
"""The ``avglove screen`` command: its options and what it runs."""
