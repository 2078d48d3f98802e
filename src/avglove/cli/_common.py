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
    "table",
    "given",
    "or_default",
    "refuse_with",
]

INPUT_FILE = f"a regular file of up to {MAX_INPUT_BYTES // 2**20} MiB"
"""What an input path must be, as each reading option's help says."""


@dataclass(frozen=True)
class Command:
    """One subcommand: its name, one-line help, description, option declarations and run function.

    ``run(args)`` returns ``(data, text)``: ``data`` is printed as JSON with
    ``--json``, ``text`` otherwise. ``finished`` lists glob patterns (relative
    to ``--out``) whose presence marks a folder holding a previous run.
    ``ends_on_ctrl_c``: Ctrl-C is how the command ends (the designer's server), so its
    results are printed and it exits 0, not 130.
    """

    name: str
    help: str
    description: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], tuple[Any, str]]
    finished: tuple[str, ...] = ()
    ends_on_ctrl_c: bool = False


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


def refuse_with(args: argparse.Namespace, names: Sequence[str], reason: str) -> None:
    """Raise naming the first of ``names`` the user gave, which does not apply because ``reason``."""
    extra = given(args, *names)
    if extra:
        raise AvgloveError(f"{extra[0]} does not apply {reason}")


def table(header: Sequence[str], rows: Sequence[Sequence[Any]], left: Sequence[int] = ()) -> str:
    """A plain-text table, right-aligned but the ``left`` columns (names, header and cells alike); floats to 6
    significant digits."""
    cells = [[_fmt(v) for v in row] for row in rows]
    widths = [max(len(h), *(len(r[i]) for r in cells)) if cells else len(h) for i, h in enumerate(header)]

    def line(row: Sequence[str]) -> str:
        return "  ".join(
            c.ljust(wd) if i in left else c.rjust(wd) for i, (c, wd) in enumerate(zip(row, widths))
        )

    return "\n".join(line(row) for row in [list(header), *cells])


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def folder_name(path: os.PathLike[str] | str) -> str:
    """``path`` with a trailing separator, for messages."""
    return f"{path}{os.sep}"
