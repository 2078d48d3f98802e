"""The options several commands share, declared once: the hand (--hand), the parameters (--set, --config), the output folder
(--out, --overwrite, --resume), the report (--json, --quiet), a range (--range) and NSGA-II's budget and stop
(--pop, --generations, --seed, --stop-tolerance, --stop-window); and reading them back.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..errors import AvgloveError
from ._common import INPUT_FILE, choice, integer, real


def add_parameter_options(parser: argparse.ArgumentParser) -> None:
    """``--set NAME=VALUE ...`` and ``--config FILE``: the parameter set used."""
    parser.add_argument(
        "--set",
        dest="assignments",
        nargs="+",
        action="extend",
        default=[],
        metavar="NAME=VALUE",
        help="change parameters of the gel-glove preset (Table 4.1), SI units (kg, N/m, N s/m), "
        "e.g. --set m_g3=0.1302 k_4=1000 (default: none)",
    )
    parser.add_argument(
        "--config",
        metavar="FILE",
        help="TOML file of NAME = value parameter pairs, applied before --set; "
        + INPUT_FILE
        + " (default: none)",
    )


def add_output_options(
    parser: argparse.ArgumentParser, *, required: bool, what: str, resume: bool = False
) -> None:
    """``--out DIR``, ``--overwrite`` and, for resumable commands, ``--resume``."""
    parser.add_argument(
        "--out",
        required=required,
        metavar="DIR",
        help=f"output folder for {what}" + ("" if required else " (default: write nothing)"),
    )
    parser.add_argument(
        "--overwrite",
        action="store_true",
        help="replace the results of a previous run in --out (default: refuse)",
    )
    if resume:
        parser.add_argument(
            "--resume",
            action="store_true",
            help="continue an interrupted run in --out from its checkpoints and skip "
            "completed parts (default: off)",
        )


def add_report_options(
    parser: argparse.ArgumentParser,
    json_help: str = "print JSON instead of a table (default: off)",
    quiet_help: str = "no progress on stderr and no table (JSON is still printed with --json)",
) -> None:
    """``--json`` and ``--quiet``, with help saying what they do for this command."""
    parser.add_argument("--json", action="store_true", help=json_help)
    parser.add_argument("--quiet", action="store_true", help=quiet_help)


def add_hand_option(parser: argparse.ArgumentParser, settable: bool = True) -> None:
    """``--hand NAME|FILE``: the hand-arm model evaluated (a preset or a hand file), the thesis's by default;
    ``settable``: the command's ``--set`` and ``--config`` change its values too."""
    from ..limits import DEFAULT_HAND, HANDS

    changed = (
        "--set and --config also change the hand's own parameters (avglove params --hand lists them) "
        if settable
        else ""
    )
    parser.add_argument(
        "--hand",
        default=DEFAULT_HAND,
        metavar="HAND",
        help=f"the hand-arm model: a preset ({', '.join(HANDS)}) or a hand file (TOML, {INPUT_FILE}); "
        f"{changed}(default: {DEFAULT_HAND})",
    )


def hand_and_parameters(args: argparse.Namespace, base: Any = None) -> tuple[Any, Any]:
    """The hand of ``--hand`` and the parameter set, each changed by ``--config`` then ``--set``."""
    from ..config import hand_parameters_from
    from ..core.hands import get_hand
    from ..core.parameters import GEL_GLOVE

    return hand_parameters_from(
        get_hand(args.hand), args.assignments, args.config, base=GEL_GLOVE if base is None else base
    )


def hand_on_wheel(args: argparse.Namespace, base: Any = None) -> tuple[Any, Any, dict[str, Any]]:
    """The hand of ``--hand``, the values its coupled models assemble from, and ``{reference, model}``.

    ``reference`` and ``model`` are the hand's ungloved and gloved models on the steering wheel, as the
    metrics take them (the thesis's hand: ``UNGLOVED`` and ``GLOVED``, its values the parameter set).
    """
    hand, params = hand_and_parameters(args, base)
    return hand, hand.values_for(params), hand.on_wheel


def with_hand(hand: Any, data: dict[str, Any], text: str) -> tuple[dict[str, Any], str]:
    """A command's output, naming the hand where it is not the thesis's (whose output stays as it was)."""
    if hand.is_thesis:
        return data, text
    return {**data, "hand": hand.name}, f"{text}\nhand: {hand.name} ({hand.title or hand.axis})"


def parameters(args: argparse.Namespace, base: Any = None) -> Any:
    """The parameter set of ``--config`` then ``--set``, on ``base`` (default the gel glove)."""
    from ..config import parameters_from
    from ..core.parameters import GEL_GLOVE

    return parameters_from(args.assignments, args.config, base=GEL_GLOVE if base is None else base)


def _record_item(text: str) -> tuple[str | None, int]:
    name, equals, number = text.rpartition("=")
    if not number.isdigit() or int(number) < 1 or (equals and not name.strip()):
        raise argparse.ArgumentTypeError(
            f"{text!r} is not allowed: COLUMN=N (a record's number, from 1), e.g. T_p=2"
        )
    return (name.strip() if equals else None), int(number)


def add_record_option(parser: argparse.ArgumentParser, columns: str, single: str | None = None) -> None:
    """``--record COLUMN=N ...``: a Universal File ``--measured``'s record of each column, by number."""
    also = f"; N alone is the {single} record" if single else ""
    parser.add_argument(
        "--record",
        dest="records",
        nargs="+",
        action="extend",
        default=[],
        type=_record_item,
        metavar="COLUMN=N",
        help=f"a Universal File --measured: the record (its number, from 1) of each column ({columns}){also} "
        "(default: the records whose first ID line names a column)",
    )


def records_of(args: argparse.Namespace, single: str | None = None) -> dict[str, int]:
    """``--record``'s items as ``{column: number}`` (a bare ``N`` for ``single``); a column given twice refused."""
    out: dict[str, int] = {}
    for name, number in args.records:
        column = name if name is not None else single
        if column is None:
            raise AvgloveError(f"--record {number} is not allowed: name its column, COLUMN={number}")
        if column in out:
            raise AvgloveError(f"--record gives {column} twice")
        out[column] = number
    return out


def add_uff_option(parser: argparse.ArgumentParser, what: str) -> None:
    """``--uff FILE`` (and ``--overwrite``): the curves written as UFF 58 FRFs (pyuff, the ``uff`` extra)."""
    parser.add_argument(
        "--uff",
        metavar="PATH",
        help=f"also write {what} as UFF 58 frequency response functions (binary, double precision; a .uff "
        "file; needs pyuff: pip install 'avglove[uff]') (default: none)",
    )
    if not any("--overwrite" in action.option_strings for action in parser._actions):
        parser.add_argument(
            "--overwrite", action="store_true", help="replace an existing --uff file (default: refuse)"
        )


def output_file(
    args: argparse.Namespace, attribute: str, option: str, suffixes: tuple[str, ...]
) -> Path | None:
    """An output file option: its suffix allowed, its folder writable, an existing file replaced only with
    ``--overwrite``; None where the option was not given. Nothing is created here."""
    from ..files import check_output_dir

    text = getattr(args, attribute)
    if text is None:
        return None
    target = Path(text)
    ends = " or ".join(suffixes)
    if target.suffix.lower() not in suffixes:
        raise AvgloveError(f"{option} {text!r} is not allowed: the file's name must end {ends}")
    if target.is_dir():
        raise AvgloveError(f"{option} {text!r} is a folder: give a file name ending {ends}")
    if target.exists() and not getattr(args, "overwrite", False):
        raise AvgloveError(f"{option} {text!r} exists: give --overwrite to replace it")
    check_output_dir(target.parent if str(target.parent) else ".", option)
    return target


def output_folder(args: argparse.Namespace) -> Path | None:
    """Check ``--out`` (writable, not a previous run unless ``--overwrite``/``--resume``); create nothing.

    A previous run is recognised by the command's :attr:`Command.finished` patterns.
    """
    if getattr(args, "out", None) is None:
        return None
    from ..files import check_output_dir

    target = check_output_dir(args.out)
    if target.is_dir() and not args.overwrite and not getattr(args, "resume", False):
        found = sorted(
            str(p.relative_to(target)) for pattern in args._command.finished for p in target.glob(pattern)
        )
        if found:
            hint = "--resume to continue it, " if hasattr(args, "resume") else ""
            raise AvgloveError(
                f"--out {args.out!r} already holds a previous run ({found[0]}): "
                f"give {hint}--overwrite to replace it, or another folder"
            )
    return target


def ranges_in_words(with_bands: bool = False, last: str = "") -> str:
    """The named ranges, as a help line lists them (with their bands; ``last`` before the last one).

    Examples
    --------
    >>> ranges_in_words()
    'low, medium, high'
    >>> ranges_in_words(last="and")
    'low, medium and high'
    >>> ranges_in_words(with_bands=True)
    'low (bands 6-14), medium (14-23), high (23-31)'
    """
    from ..limits import RANGES

    words = [
        f"{name} ({'bands ' if i == 0 else ''}{lo}-{hi})" if with_bands else name
        for i, (name, (lo, hi)) in enumerate(RANGES.items())
    ]
    if last and len(words) > 1:
        return f"{', '.join(words[:-1])} {last} {words[-1]}"
    return ", ".join(words)


def add_range_option(
    parser: Any,
    *,
    every: bool = True,
    default: str | None = None,
    shown: str | None = None,
    when: str = "",
    more: str = "",
    also: str = "",
) -> None:
    """``--range`` (``args.range_name``): one of the named ranges (:data:`~avglove.limits.RANGES`), or all.

    Parameters
    ----------
    parser : argparse.ArgumentParser or argument group
        Where the option goes.
    every : bool
        Whether ``all`` (every range) is allowed.
    default : str, optional
        The parser's default (``None``: not given).
    shown : str, optional
        The default the help states, where the command supplies it (default ``default``).
    when : str
        What the option depends on, as the help opens (``"with --optimize: "``).
    more : str
        What the help adds after the choices (``": the band centres, ..."``).
    also : str
        Another value the command allows, named in the help (``"a range of --config"``); with it the
        parser leaves the value to the command to check.

    Returns
    -------
    None

    Examples
    --------
    >>> from avglove.cli._common import Parser
    >>> parser = Parser(prog="demo")
    >>> add_range_option(parser, default="all")
    >>> parser.parse_args(["--range", "high"]).range_name
    'high'
    >>> parser.parse_args([]).range_name
    'all'
    """
    from ..limits import RANGES

    words = ranges_in_words(with_bands=not (when or also or more), last="" if every or also else "or")
    choices = [words, *([also] if also else []), *(["all"] if every else [])]
    listed = words if len(choices) == 1 else f"{', '.join(choices[:-1])} or {choices[-1]}"
    shown = shown if shown is not None else default
    parser.add_argument(
        "--range",
        dest="range_name",
        type=None if also else choice(*RANGES, *(["all"] if every else [])),
        default=default,
        metavar="RANGE",
        help=f"{when}{listed}{more}" + (f" (default: {shown})" if shown is not None else ""),
    )


def add_nsga2_options(
    parser: Any,
    defaults: Any,
    *,
    when: str = "",
    seed: str = "random seed",
    from_config: bool = False,
) -> None:
    """``--pop``, ``--generations`` and ``--seed``, then the convergence stop (:func:`add_stop_options`).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        Where the options go.
    defaults : mapping
        The command's defaults: ``pop``, ``generations`` and ``seed``.
    when : str
        What the options depend on, as the help of each but ``--seed`` opens (``"with --optimize: "``).
    seed : str
        What the seed seeds, as its help says it, whole (``""``: no ``--seed`` here).
    from_config : bool
        Whether a ``--config`` file may give them instead (the help says so).

    Returns
    -------
    None

    Examples
    --------
    >>> from avglove.cli._common import Parser
    >>> parser = Parser(prog="demo")
    >>> add_nsga2_options(parser, {"pop": 200, "generations": 500, "seed": 1})
    >>> args = parser.parse_args(["--pop", "40"])
    >>> args.pop, args.generations, args.seed
    (40, None, None)
    """
    from ..optimize.settings import LIMITS

    config = ", or the --config file's" if from_config else ""
    for option, field, words, key in (
        ("--pop", "pop_size", "population size", "pop"),
        ("--generations", "n_generations", "generations", "generations"),
        ("--seed", "seed", seed, "seed"),
    ):
        if not words:
            continue
        low, high = LIMITS[field]
        parser.add_argument(
            option,
            type=integer(low, high),
            help=f"{'' if key == 'seed' else when}{words}, {low} to {high} (default: {defaults[key]}{config})",
        )
    add_stop_options(parser, when)


def add_stop_options(parser: argparse.ArgumentParser, when: str = "") -> None:
    """``--stop-tolerance`` and ``--stop-window``: when an NSGA-II run has converged (``when``: "with X: ")."""
    from ..optimize.settings import LIMITS, STOP_TOLERANCE_LIMITS, OptimizationSettings

    defaults = OptimizationSettings()
    parser.add_argument(
        "--stop-tolerance",
        dest="stop_tolerance",
        type=real(*STOP_TOLERANCE_LIMITS),
        metavar="FRACTION",
        help=f"{when}stop once the archive's hypervolume grew by less than this fraction of itself over "
        f"--stop-window generations; 0 runs every generation, {STOP_TOLERANCE_LIMITS[0]:g} to "
        f"{STOP_TOLERANCE_LIMITS[1]:g} (default: {defaults.stop_tolerance:g})",
    )
    parser.add_argument(
        "--stop-window",
        dest="stop_window",
        type=integer(*LIMITS["stop_window"]),
        metavar="N",
        help=f"{when}the generations over which --stop-tolerance measures the growth, "
        f"{LIMITS['stop_window'][0]} to {LIMITS['stop_window'][1]} (default: {defaults.stop_window})",
    )


def stop_settings(args: argparse.Namespace) -> dict[str, Any]:
    """The convergence stop the user gave (``--stop-tolerance``, ``--stop-window``), as settings fields."""
    return {
        name: getattr(args, name)
        for name in ("stop_tolerance", "stop_window")
        if getattr(args, name) is not None
    }
