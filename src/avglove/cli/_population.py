"""The population ``robust`` evaluates a glove on: subjects drawn or read (``--subjects``, ``--cv``,
``--correlation``, ``--samples``), or several hands (``robust optimize --hands``)."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from ..errors import AvgloveError
from ._common import refuse_with

__all__ = ["population"]


def population(
    args: argparse.Namespace, params: Any, value: Callable[[argparse.Namespace, str], Any], hand: Any = None
) -> Any:
    """The :class:`~avglove.studies.robust.Subjects` (of ``hand``'s parameters) or the
    :class:`~avglove.studies.hands.HandSet` of the options; ``value(args, name)`` reads an option or its
    default."""
    if getattr(args, "hands", None) is not None:
        if hand is not None and not hand.is_thesis:
            raise AvgloveError("--hand does not apply with --hands (the population is the hands)")
        return _hands(args)
    return _subjects(args, params, value, hand)


def _hands(args: argparse.Namespace) -> Any:
    refuse_with(
        args,
        ("subjects", "cv", "correlation", "samples", "scheduler", "workers"),
        "with --hands (the population is the hands, evaluated in this process)",
    )
    from ..studies.hands import HandSet

    names = [name.strip() for name in args.hands.split(",")]
    if not all(names):
        raise AvgloveError(
            f"--hands {args.hands!r} is not allowed: give hand names or files separated by commas"
        )
    try:
        return HandSet.from_names(names)
    except AvgloveError as error:
        message = str(error)
        raise AvgloveError(
            message if message.startswith("--hands") else f"--hands {args.hands!r}: {message}"
        ) from None


def _subjects(
    args: argparse.Namespace, params: Any, value: Callable[[argparse.Namespace, str], Any], hand: Any
) -> Any:
    import numpy as np

    from ..studies.robust import check_subjects, lognormal_subjects, subjects_from_csv

    if args.samples is not None:
        refuse_with(
            args, ("subjects", "cv", "correlation"), "with --samples (the subjects are read, not drawn)"
        )
        if args.mode == "evaluate":
            refuse_with(args, ("seed",), "with --samples (nothing is drawn)")
        subjects = subjects_from_csv(args.samples, params, hand=hand)
        where = "--samples row"
    else:
        subjects = lognormal_subjects(
            value(args, "subjects"),
            rng=np.random.default_rng(value(args, "seed")),
            cv=value(args, "cv"),
            correlation=value(args, "correlation"),
            base=params,
            hand=hand,
        )
        where = "drawn subject"
    check_subjects(subjects, params, where=where)
    return subjects
