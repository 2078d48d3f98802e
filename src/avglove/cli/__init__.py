"""The ``avglove`` command line: one module per command, one contract for all.

Every command either exits 0 with complete output (a table, or with
``--json`` JSON that parses with NaN and Infinity forbidden; files written
atomically), or prints one line on stderr naming the option as typed, its
value and what is allowed, exits 2 and leaves nothing new on disk. An
interruption (Ctrl-C) exits 130 and keeps checkpoints for ``--resume``.

Each command module declares a :class:`~avglove.cli._common.Command`: its
options (``add_arguments``) and its work (``run``); the options every command
shares (parameters, output folder, JSON, quiet) are declared once in
:mod:`avglove.cli._options`.
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import json
import os
import signal
import sys
import threading
import warnings
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .._version import __version__
from ..errors import AvgloveError, CompileCacheWarning
from ._codes import EXIT_INTERNAL, EXIT_INTERRUPTED, EXIT_USAGE

if TYPE_CHECKING:
    from ._common import Command

__all__ = ["main", "build_parser", "COMMANDS", "EXIT_USAGE", "EXIT_INTERNAL", "EXIT_INTERRUPTED"]


@functools.cache
def _commands() -> dict[str, Command | tuple[str, str, dict[str, Command]]]:
    """Every command by name; a group (``simulate``, ``robust``) is ``(dest, help, {name: Command})``.

    The command modules load here, on the first call, not when :mod:`avglove.cli` is imported (which
    loads no numpy): a Ctrl-C while they load (numpy, scipy, numba) is answered like any other."""
    from . import (
        absorber,
        compare,
        export,
        exposure,
        fit,
        fit_hand,
        impedance,
        optimize,
        params,
        power,
        reproduce,
        robust,
        sample,
        screen,
        sensitivity,
        serve,
        simulate,
        tool,
        transmissibility,
        weighted,
    )

    return {
        "transmissibility": transmissibility.COMMAND,
        "weighted": weighted.COMMAND,
        "screen": screen.COMMAND,
        "optimize": optimize.COMMAND,
        "simulate": (
            "simulation",
            "time simulation of the models under base excitation",
            {"random": simulate.COMMAND},
        ),
        "exposure": exposure.COMMAND,
        "compare": compare.COMMAND,
        "absorber": absorber.COMMAND,
        "power": power.COMMAND,
        "sensitivity": sensitivity.COMMAND,
        "fit": fit.COMMAND,
        "robust": (
            "mode",
            "glove design across hand-arm variability (populations of subjects), optionally on Dask",
            {"evaluate": robust.EVALUATE, "optimize": robust.OPTIMIZE},
        ),
        "serve": serve.COMMAND,
        "reproduce": reproduce.COMMAND,
        "params": params.COMMAND,
        "sample": sample.COMMAND,
        "tool": tool.COMMAND,
        "impedance": impedance.COMMAND,
        "fit-hand": fit_hand.COMMAND,
        "export": (
            "what",
            "the model for another tool: a state-space system or an FMU",
            {"state-space": export.STATE_SPACE, "fmu": export.FMU},
        ),
    }


def __getattr__(name: str) -> Any:
    if name == "COMMANDS":
        return _commands()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _add(commands: Any, command: Command, prog: str) -> None:
    parser = commands.add_parser(command.name, help=command.help, description=command.description)
    command.add_arguments(parser)
    options = {action.dest: action.option_strings[-1] for action in parser._actions if action.option_strings}
    parser.set_defaults(_command=command, _label=f"{prog} {command.name}", _options=options)


def build_parser() -> argparse.ArgumentParser:
    """Return the ``avglove`` argument parser, built from every command's own declarations.

    Returns
    -------
    argparse.ArgumentParser
        The parser of every command and its options.

    Examples
    --------
    >>> parser = build_parser()
    >>> parser.parse_args(["weighted", "--range", "low"]).range_name
    'low'
    """
    from ._common import Command, Parser

    parser = Parser(
        prog="avglove",
        description="Analyse and design anti-vibration gloves on a base-excited steering wheel (the thesis's Dong "
        "et al. hand-arm model, 4 DOF without and 6 DOF with a glove, or another published hand with --hand) and "
        "on force-driven hand-held tools (tool).",
    )
    parser.add_argument(
        "--version", action="version", version=f"avglove {__version__}", help="print the version and exit"
    )
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, entry in _commands().items():
        if isinstance(entry, Command):
            _add(commands, entry, "avglove")
            continue
        dest, help_text, members = entry
        group = commands.add_parser(name, help=help_text, description=help_text)
        kinds = group.add_subparsers(dest=dest, metavar=dest.upper(), required=True)
        for command in members.values():
            _add(kinds, command, f"avglove {name}")
    return parser


def _one_line(error: BaseException) -> str:
    return " ".join(str(error).split()) or type(error).__name__


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``avglove`` command line; return the exit code (0, 2 for a usage error, 130 interrupted).

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after ``avglove`` (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code.

    Examples
    --------
    >>> main(["weighted", "--range", "nope"])
    2
    """
    arguments = list(sys.argv[1:] if argv is None else argv)
    if arguments == ["--version"]:  # answered before the command modules load
        print(f"avglove {__version__}")
        return 0
    _one_blas_thread()
    with warnings.catch_warnings(), _interrupts() as interrupted:
        warnings.showwarning = _show_note
        _notes_shown()
        return _run(arguments, interrupted)


def _one_blas_thread() -> None:
    """One BLAS thread for the command's process, as for its worker processes, unless the environment says.

    Set before numpy loads (the command line loads it only when a command runs): the solves are small
    and batched, where OpenBLAS's threads cost more than they give (the test suite ran 2.6x slower
    small-solve work with them), and a process and its workers then compute alike, to the last bit
    (``reproduce`` with and without ``--processes 1``)."""
    from ..parallel.processes import CHILD_THREADS

    if "numpy" not in sys.modules:
        for name, value in CHILD_THREADS.items():
            os.environ.setdefault(name, value)


@contextlib.contextmanager
def _interrupts() -> Iterator[list[int]]:
    """Ctrl-C raises :class:`KeyboardInterrupt` as usual and is also recorded in the list yielded.

    Python drops an exception raised inside a weakref callback or a ``__del__`` ("Exception ignored
    in ..."): a Ctrl-C that lands while importlib releases a module lock would be lost and the command
    would go on to exit 0. The record is how :func:`_run` still answers it, and Python's report of the
    dropped exception is not printed (the one line that :func:`_run` prints says it). Outside the main
    thread (where no handler can be installed) the list stays empty and Python's own handling applies."""
    seen: list[int] = []

    def record(signum: int, frame: Any) -> None:
        seen.append(signum)
        raise KeyboardInterrupt

    def report(unraisable: Any) -> None:
        if not (seen and isinstance(unraisable.exc_value, KeyboardInterrupt)):
            previous_hook(unraisable)

    if threading.current_thread() is not threading.main_thread():
        yield seen
        return
    previous, previous_hook = signal.signal(signal.SIGINT, record), sys.unraisablehook
    sys.unraisablehook = report
    try:
        yield seen
    finally:
        signal.signal(signal.SIGINT, previous)
        sys.unraisablehook = previous_hook


def _notes_shown() -> None:
    """Show :class:`~avglove.CompileCacheWarning` as a note once; it never stops a run."""
    warnings.filterwarnings("once", category=CompileCacheWarning)


def _show_note(message: Warning | str, category: type[Warning], *_: Any, **__: Any) -> None:
    """One line on standard error for a warning the command line lets through (a note, not an error)."""
    print(f"avglove: note: {_one_line(Exception(str(message)))}", file=sys.stderr)


def _run(arguments: list[str], interrupted: list[int]) -> int:
    """:func:`main` after ``--version``: parse, run the command, print its results.

    ``interrupted`` fills when a Ctrl-C comes (:func:`_interrupts`), even one that Python dropped."""
    try:
        from ..files import output_lock

        parser = build_parser()
        args = parser.parse_args(arguments)  # --help ends here, before numpy loads with the results
        from ..files import WrittenPaths, recording_writes
        from ..results import first_non_finite

        if interrupted:
            raise KeyboardInterrupt
    except SystemExit as stop:
        return stop.code if isinstance(stop.code, int) else EXIT_USAGE
    except KeyboardInterrupt:  # while the command modules load: nothing was started
        print("\navglove: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    command: Command = args._command
    label: str = args._label
    written = WrittenPaths()
    try:
        with (
            warnings.catch_warnings(),
            recording_writes(written),
            output_lock(getattr(args, "out", None), label),
        ):
            warnings.simplefilter("error")
            _notes_shown()
            data, text = command.run(args)
            if interrupted and not command.ends_on_ctrl_c:  # a Ctrl-C that Python dropped: it went on
                raise KeyboardInterrupt
        where = first_non_finite(data)
        if where is not None:
            raise AvgloveError(
                f"{where} is not finite for these inputs: the model is singular or overflows there"
            )
        payload = json.dumps(data, indent=2, allow_nan=False) if args.json else None
    except AvgloveError as error:
        written.remove()
        print(f"{label}: error: {_one_line(error)}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        written.remove_empty_folders()  # an --out made and left empty (Ctrl-C before anything was written)
        hint = "; the last checkpoint is kept: rerun with --resume" if _checkpoint_kept(args) else ""
        print(f"\n{label}: interrupted{hint}", file=sys.stderr)
        return EXIT_INTERRUPTED
    except OSError as error:
        written.remove()
        name = f" {str(error.filename)!r}" if error.filename else ""
        print(f"{label}: error:{name} {error.strerror or _one_line(error)}", file=sys.stderr)
        return EXIT_USAGE
    except Exception as error:  # noqa: BLE001 - the contract: never a traceback
        written.remove()
        if os.environ.get("AVGLOVE_DEBUG"):
            raise
        print(
            f"{label}: internal error: {type(error).__name__}: {_one_line(error)[:300]} "
            "(a bug: please report it with the command line; AVGLOVE_DEBUG=1 shows the traceback)",
            file=sys.stderr,
        )
        return EXIT_INTERNAL
    try:
        if sys.stdout is None:  # started with standard output closed (>&-)
            raise OSError(9, "it is closed")
        if payload is not None:
            print(payload)
        elif text and not args.quiet:
            print(text)
        sys.stdout.flush()
    except BrokenPipeError:  # the reader (| head) left: the results are written; say nothing more
        _silence_stdout()
    except KeyboardInterrupt:  # while the results print: they are written, the output may be cut
        print(f"\n{label}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except OSError as error:  # a full disk (>/dev/full), a closed descriptor
        _silence_stdout()
        why = error.strerror or _one_line(error)
        if getattr(args, "resume", False) or getattr(args, "overwrite", False):
            # the run consumed its checkpoint or replaced the results before it: removing what it wrote
            # would leave neither, so its whole results stay
            where = next((v for k in ("out", "out_file", "uff") if (v := getattr(args, k, None))), "")
            print(
                f"{label}: error: standard output: {why} (the results are written: {where})", file=sys.stderr
            )
        else:
            written.remove()
            print(f"{label}: error: standard output: {why}", file=sys.stderr)
        return EXIT_USAGE
    return 0


def _checkpoint_kept(args: argparse.Namespace) -> bool:
    """Whether an interrupted run left a checkpoint to ``--resume`` from (in its ``--out``)."""
    out = getattr(args, "out", None)
    if not hasattr(args, "resume") or not out:
        return False
    try:
        return any(Path(out).rglob("*checkpoint*"))
    except OSError:
        return False


def _silence_stdout() -> None:
    """Point standard output at the null device, so that nothing more is written (or fails) at exit."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, AttributeError, ValueError):  # no descriptor to redirect: nothing more can be written
        pass
