"""What every ``avglove`` command shares: the parser class, typed options, shared options, tables.

Option values are checked by the ``type`` callables below, so that every
mistake is reported by argparse as one line naming the option as typed, the
value and what is allowed (:class:`Parser` rewrites argparse's wording into
that one style).
"""

from __future__ import annotations

import argparse
import math
import os
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import AvgloveError
from ..limits import MAX_INPUT_BYTES
from ._codes import EXIT_USAGE

__all__ = [
    "INPUT_FILE",
    "EXIT_USAGE",
    "Command",
    "Parser",
    "real",
    "integer",
    "choice",
    "add_parameter_options",
    "add_output_options",
    "add_report_options",
    "parameters",
    "output_folder",
    "table",
    "given",
    "or_default",
    "refuse_with",
    "add_stop_options",
    "stop_settings",
]

INPUT_FILE = f"a regular file of up to {MAX_INPUT_BYTES // 2**20} MiB"
"""What an input path must be, as each reading option's help says."""


@dataclass(frozen=True)
class Command:
    """One subcommand: its name, one-line help, description, option declarations and run function.

    ``run(args)`` returns ``(data, text)``: ``data`` is printed as JSON with
    ``--json``, ``text`` otherwise. ``finished`` lists glob patterns (relative
    to ``--out``) whose presence marks a folder holding a previous run.
    """

    name: str
    help: str
    description: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], tuple[Any, str]]
    finished: tuple[str, ...] = ()


class _Once(argparse._StoreAction):
    """A list-valued option that may be given once: a second time would silently replace the first list."""

    def __call__(self, parser: Any, namespace: Any, values: Any, option_string: str | None = None) -> None:
        seen = namespace.__dict__.setdefault("_given_once", set())
        if self.dest in seen:
            raise argparse.ArgumentError(
                self, f"is given twice: give all its values after one {option_string}"
            )
        seen.add(self.dest)
        super().__call__(parser, namespace, values, option_string)


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr and exit code 2.

    Abbreviated options are refused (``--tun`` is not ``--tuning-hz``), so the
    option named in a message is the one the user typed; an option that takes
    several values may be given once.

    Examples
    --------
    >>> p = Parser(prog="demo")
    >>> _ = p.add_argument("--freq", nargs="+", type=float)
    >>> p.parse_args(["--freq", "10", "20"]).freq
    [10.0, 20.0]
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def add_argument(self, *args: Any, **kwargs: Any) -> argparse.Action:
        """Declare an option; one that takes several values and is not an ``append`` may be given once."""
        nargs = kwargs.get("nargs")
        if "action" not in kwargs and nargs is not None and (nargs in ("+", "*") or isinstance(nargs, int)):
            kwargs["action"] = _Once
        return super().add_argument(*args, **kwargs)

    def error(self, message: str) -> None:  # type: ignore[override]
        message = re.sub(r"^argument ([^:]+): ", r"\1 ", message)
        choices = re.search(r"invalid choice: (.*) \(choose from (.*)\)$", message)
        if choices:
            allowed = ", ".join(v.strip(" '") for v in choices.group(2).split(","))
            message = message[: choices.start()] + f"{choices.group(1)} is not allowed: one of {allowed}"
        message = " ".join(message.split())
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def inward(low: float, high: float, digits: int = 4) -> str:
    """``"LOW to HIGH"`` with ``digits`` significant digits, rounded into the range, so that both are accepted.

    Examples
    --------
    >>> inward(1.990535, 2517.85)
    '1.991 to 2517'
    """
    import math

    def rounded(x: float, up: bool) -> float:
        if x == 0 or not math.isfinite(x):
            return x
        scale = 10 ** (digits - 1 - math.floor(math.log10(abs(x))))
        return (math.ceil(x * scale) if up else math.floor(x * scale)) / scale

    return f"{rounded(low, True):.{digits}g} to {rounded(high, False):.{digits}g}"


def real(
    low: float | None = None,
    high: float | None = None,
    *,
    unit: str = "",
    low_open: bool = False,
    high_open: bool = False,
) -> Callable[[str], float]:
    """An option type: a finite number within ``[low, high]`` (ends open where asked).

    Examples
    --------
    >>> check = real(0, 1250, unit="Hz", low_open=True)
    >>> check("10")
    10.0
    >>> check("0")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: '0' is not allowed: a number > 0 and <= 1250 Hz
    """
    parts = []
    if low is not None:
        parts.append(f"{'>' if low_open else '>='} {low:g}")
    if high is not None:
        parts.append(f"{'<' if high_open else '<='} {high:g}")
    allowed = "a number" + (" " + " and ".join(parts) if parts else "") + (f" {unit}" if unit else "")

    def check(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        bad = not math.isfinite(value)
        if low is not None:
            bad |= value <= low if low_open else value < low
        if high is not None:
            bad |= value >= high if high_open else value > high
        if bad:
            raise argparse.ArgumentTypeError(f"{text!r} is not allowed: {allowed}")
        return value

    check.__name__ = "number"
    return check


def integer(low: int, high: int) -> Callable[[str], int]:
    """An option type: a whole number from ``low`` to ``high``.

    Examples
    --------
    >>> integer(2, 10)("4")
    4
    """
    allowed = f"a whole number from {low} to {high}"

    def check(text: str) -> int:
        try:
            value = int(text.strip())
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"{text!r} is not allowed: {allowed}")
        return value

    check.__name__ = "integer"
    return check


def choice(*values: str) -> Callable[[str], str]:
    """An option type: one of ``values``, reported in the same style as every other option.

    Examples
    --------
    >>> choice("low", "high")("low")
    'low'
    """
    allowed = "one of " + ", ".join(values)

    def check(text: str) -> str:
        if text not in values:
            raise argparse.ArgumentTypeError(f"{text!r} is not allowed: {allowed}")
        return text

    check.__name__ = "choice"
    return check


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


def parameters(args: argparse.Namespace, base: Any = None) -> Any:
    """The parameter set of ``--config`` then ``--set``, on ``base`` (default the gel glove)."""
    from ..config import parameters_from
    from ..core.parameters import GEL_GLOVE

    return parameters_from(args.assignments, args.config, base=GEL_GLOVE if base is None else base)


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


def given(args: argparse.Namespace, *names: str) -> list[str]:
    """The options among ``names`` (attribute names) that the user gave (not left at ``None``/off), as typed."""
    values = {name: getattr(args, name, None) for name in names}
    return [args._options[n] for n, v in values.items() if v is not None and v is not False and v != []]


def or_default(args: argparse.Namespace, name: str, defaults: dict[str, Any]) -> Any:
    """The value of option ``name``, or its documented default where the user left it out (``None``).

    Options whose defaults are ``None`` in the parser can be told apart from ones the user gave (for
    :func:`refuse_with`); this resolves them afterwards.
    """
    value = getattr(args, name)
    return defaults[name] if value is None else value


def ranges_in_words(with_bands: bool = False) -> str:
    """The named ranges, as a help line lists them: ``low, medium or high`` (with their bands).

    Examples
    --------
    >>> ranges_in_words()
    'low, medium, high'
    >>> ranges_in_words(with_bands=True)
    'low (bands 6-14), medium (14-23), high (23-31)'
    """
    from ..limits import RANGES

    words = [
        f"{name} ({'bands ' if i == 0 else ''}{lo}-{hi})" if with_bands else name
        for i, (name, (lo, hi)) in enumerate(RANGES.items())
    ]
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
    >>> parser = Parser(prog="demo")
    >>> add_range_option(parser, default="all")
    >>> parser.parse_args(["--range", "high"]).range_name
    'high'
    >>> parser.parse_args([]).range_name
    'all'
    """
    from ..limits import RANGES

    names = [ranges_in_words(with_bands=not (when or also or more))] + ([also] if also else [])
    if every:
        listed = f"{', '.join(names)} or all"
    else:
        first, _, last = ", ".join(names).rpartition(", ")
        listed = f"{first} or {last}"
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


def refuse_with(args: argparse.Namespace, names: Sequence[str], reason: str) -> None:
    """Raise naming the first of ``names`` the user gave, which does not apply because ``reason``."""
    extra = given(args, *names)
    if extra:
        raise AvgloveError(f"{extra[0]} does not apply {reason}")


def table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A right-aligned plain-text table; floats to 6 significant digits."""
    cells = [[_fmt(v) for v in row] for row in rows]
    widths = [max(len(h), *(len(r[i]) for r in cells)) if cells else len(h) for i, h in enumerate(header)]
    lines = ["  ".join(h.rjust(wd) for h, wd in zip(header, widths))]
    lines += ["  ".join(c.rjust(wd) for c, wd in zip(row, widths)) for row in cells]
    return "\n".join(lines)


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def folder_name(path: os.PathLike[str] | str) -> str:
    """``path`` with a trailing separator, for messages."""
    return f"{path}{os.sep}"
