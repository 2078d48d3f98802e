"""The options of the three axes, shared by ``exposure`` and ``tool``: a hand per axis (``--hand-x``,
``--hand-y``, ``--hand-z``) and the axes the glove's model applies on (``--glove-axes``); read back as the
hands of each axis, and what is assumed on each said in words."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import AvgloveError
from ..limits import AXES, DEFAULT_HAND, HANDS
from ._common import INPUT_FILE

__all__ = ["add_axis_options", "axis_option", "axis_hands", "axis_notes", "axes_given"]


def axis_option(axis: str) -> str:
    """``--hand-x`` for ``x_h``."""
    return f"--hand-{axis[0]}"


def _axes_list(text: str) -> tuple[str, ...]:
    items = [item.strip() for item in text.split(",")]
    if not all(item in AXES for item in items) or len(set(items)) != len(items):
        raise argparse.ArgumentTypeError(
            f"{text!r} is not allowed: axes from {', '.join(AXES)}, comma-separated, each once"
        )
    return tuple(axis for axis in AXES if axis in items)


def add_axis_options(parser: argparse.ArgumentParser, what: str) -> None:
    """``--hand-x``, ``--hand-y``, ``--hand-z`` and ``--glove-axes``; ``what``: what the axes are of."""
    for axis in AXES:
        parser.add_argument(
            axis_option(axis),
            metavar="HAND",
            help=f"the hand-arm model on {axis} for {what}: a preset ({', '.join(HANDS)}) or a hand file "
            f"(TOML, {INPUT_FILE}); --set and --config change --hand's values only (default: --hand where "
            f"its axis is {axis}, else none: the handle only on {axis})",
        )
    parser.add_argument(
        "--glove-axes",
        type=_axes_list,
        metavar="AXES",
        help="the axes on which the glove's model applies, comma-separated (x_h,y_h,z_h): its parameters "
        "describe it there; on the others the gloved hand is the bare one (default: --hand's axis)",
    )


def axes_given(args: argparse.Namespace) -> bool:
    """Whether a hand per axis or ``--glove-axes`` was given."""
    return args.glove_axes is not None or any(getattr(args, f"hand_{axis[0]}") for axis in AXES)


def axis_hands(args: argparse.Namespace, hand: Any) -> tuple[dict[str, Any], tuple[str, ...]]:
    """The hand of each axis (``--hand`` on its own axis, ``--hand-x`` ... on theirs) and the glove's axes.

    Returns
    -------
    (dict of str to Hand, tuple of str)
        The hands by axis (an axis without one left out) and the axes the glove applies on.
    """
    from ..core.hands import get_hand

    hands = {hand.axis: hand}
    for axis in AXES:
        name = getattr(args, f"hand_{axis[0]}")
        if name is None:
            continue
        if axis == hand.axis and args.hand != DEFAULT_HAND:
            raise AvgloveError(
                f"--hand {args.hand!r} and {axis_option(axis)} {name!r} both name the hand on {axis}: give one"
            )
        hands[axis] = get_hand(name, axis_option(axis))
    glove = args.glove_axes if args.glove_axes is not None else (hand.axis,)
    return {axis: hands[axis] for axis in AXES if axis in hands}, glove


def axis_notes(
    axes: tuple[str, ...], hands: dict[str, Any], glove: tuple[str, ...], gloved: bool
) -> list[str]:
    """What is assumed on each of ``axes``, one line each: no hand there, a hand made for another axis,
    the glove's model not applied there (``gloved``: a glove is in the comparison)."""
    notes = []
    for axis in axes:
        hand = hands.get(axis)
        if hand is None:
            notes.append(
                f"{axis}: no hand-arm model ({axis_option(axis)}): the handle only, no palm or finger value"
            )
            continue
        if hand.axis != axis:
            notes.append(f"{axis}: hand {hand.name} is a model of {hand.axis}, used here for {axis}")
        if gloved and axis not in glove:
            notes.append(f"{axis}: the glove's model does not apply here (--glove-axes): the bare hand")
    return notes
