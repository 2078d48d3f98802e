"""The options the two fitting commands share (``fit``, ``fit-hand``): the search's budget, the intervals, the
adequacy test, the loss, the outliers and the seed; and the ``--bounds`` they both parse."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from ..errors import AvgloveError
from ._common import choice, integer, or_default, real

__all__ = [
    "DEFAULTS",
    "add_fit_options",
    "fit_value",
    "parse_bounds",
    "checked_space",
    "enough_values",
    "run_fit",
    "parameter_table",
]

DEFAULTS = {
    "starts": 8,
    "bootstrap": 0,
    "seed": 1,
    "candidates": 4096,
    "alpha": 0.01,
    "loss": "linear",
    "outlier_threshold": 3.5,
    "bootstrap_method": "studentized",
}
MAX_STARTS = 1000
MAX_BOOTSTRAP = 10000
MAX_CANDIDATES = 2**20


def add_fit_options(parser: argparse.ArgumentParser, seed: str, example: str) -> None:
    """``--bounds`` (``example`` shows one) to ``--seed`` (``seed`` says what the seed seeds)."""
    from ..limits import BOOTSTRAP_METHODS, LOSSES

    parser.add_argument(
        "--bounds",
        nargs="+",
        action="extend",
        default=[],
        metavar="NAME=LO,HI",
        help=f"bounds of a fitted parameter in SI units, e.g. --bounds {example} (default: as --params says)",
    )
    parser.add_argument(
        "--starts",
        type=integer(1, MAX_STARTS),
        help=f"best screened candidates refined by least squares (default: {DEFAULTS['starts']})",
    )
    parser.add_argument(
        "--candidates",
        type=integer(1, MAX_CANDIDATES),
        help=f"Sobol candidates screened with the batched kernel, rounded up to a power of 2 "
        f"(default: {DEFAULTS['candidates']})",
    )
    parser.add_argument(
        "--bootstrap",
        type=integer(0, MAX_BOOTSTRAP),
        metavar="B",
        help="residual-bootstrap refits for the intervals, 400 or more for studentized intervals that hold the "
        "truth as often as they say (default: 0, intervals from the Jacobian)",
    )
    parser.add_argument(
        "--bootstrap-method",
        type=choice(*BOOTSTRAP_METHODS),
        metavar="METHOD",
        help="how the bootstrap's intervals are formed from its refits of leverage-corrected residuals: "
        f"{' or '.join(BOOTSTRAP_METHODS)} (default: {DEFAULTS['bootstrap_method']})",
    )
    parser.add_argument(
        "--alpha",
        type=real(0, 1, low_open=True, high_open=True),
        metavar="A",
        help="level of the test whether the model explains the data (chi-square with std columns, else the "
        f"residuals' runs and largest value), above 0 and below 1 (default: {DEFAULTS['alpha']:g})",
    )
    parser.add_argument(
        "--loss",
        type=choice(*LOSSES),
        metavar="LOSS",
        help=f"least squares' loss, {', '.join(LOSSES)}: a robust one gives outlying values less weight "
        f"(default: {DEFAULTS['loss']})",
    )
    parser.add_argument(
        "--outlier-threshold",
        type=real(1, 1e6),
        metavar="Z",
        help="a value whose standardized residual exceeds this is named an outlier and the fit repeated "
        f"without it, 1 to 1e6 (default: {DEFAULTS['outlier_threshold']:g})",
    )
    parser.add_argument(
        "--seed",
        type=integer(0, 2**63 - 1),
        help=f"random seed of {seed} (default: {DEFAULTS['seed']})",
    )


def fit_value(args: argparse.Namespace, name: str) -> Any:
    return or_default(args, name, DEFAULTS)


def parse_bounds(items: list[str], example: str = "k_6=1e5,5e5") -> dict[str, tuple[float, float]]:
    out: dict[str, tuple[float, float]] = {}
    for item in items:
        name, eq, rest = item.partition("=")
        parts = rest.split(",")
        try:
            if not eq or len(parts) != 2:
                raise ValueError
            lo, hi = float(parts[0]), float(parts[1])
        except ValueError:
            raise AvgloveError(f"--bounds {item!r} is not allowed: give NAME=LO,HI, e.g. {example}") from None
        name = name.strip()
        if name in out:
            raise AvgloveError(f"--bounds {item!r} is not allowed: {name} is given twice")
        out[name] = (lo, hi)
    return out


def checked_space(
    args: argparse.Namespace, space_of: Callable[[Any, dict[str, tuple[float, float]]], Any], example: str
) -> tuple[Any, dict[str, tuple[float, float]]]:
    """``--params`` and ``--bounds`` checked through ``space_of(names, bounds)``; the space and the bounds.

    ``space_of`` is the study's space (the glove's ``fit_space``, the hand's ``hand_fit_space``); each of its
    errors is given back naming the option and the value typed.
    """
    if args.bootstrap_method is not None and not args.bootstrap:
        raise AvgloveError(
            f"--bootstrap-method {args.bootstrap_method} does not apply without --bootstrap B > 0 (no bootstrap "
            "runs: the intervals are the Jacobian's)"
        )
    bounds = parse_bounds(args.bounds, example)
    try:
        space = space_of(args.params, {})
    except AvgloveError as error:
        raise AvgloveError(f"--params {' '.join(args.params or [])}: {error}") from None
    for item, (name, pair) in zip(args.bounds, bounds.items()):
        try:
            space_of(space.names, {name: pair})
        except AvgloveError as error:
            message = str(error).removeprefix(f"variable {name}: ")
            raise AvgloveError(f"--bounds {item!r} is not allowed: {message}") from None
    return space, bounds


def enough_values(args: argparse.Namespace, n_values: int, p: int) -> None:
    """Refuse a measurement with no more values than fitted parameters, naming ``--measured``."""
    if n_values <= p:
        raise AvgloveError(
            f"--measured {args.measured!r}: {n_values} measured values for {p} fitted parameters: need more "
            "values than parameters (fit fewer with --params, or measure more)"
        )


def run_fit(args: argparse.Namespace, command: str, p: int, fit: Callable[..., Any]) -> Any:
    """``fit(**settings)`` with the options' budget, intervals, test, loss, outliers and seed, and a progress bar."""
    import numpy as np

    from ..progress import Progress
    from ..studies.fit import PROFILE_FRACTIONS

    total = fit_value(args, "starts") + p * len(PROFILE_FRACTIONS) + fit_value(args, "bootstrap")
    bar = Progress(total, command, "refits", enabled=False if args.quiet else None)
    try:
        return fit(
            starts=fit_value(args, "starts"),
            candidates=fit_value(args, "candidates"),
            bootstrap=fit_value(args, "bootstrap"),
            bootstrap_method=fit_value(args, "bootstrap_method"),
            alpha=fit_value(args, "alpha"),
            loss=fit_value(args, "loss"),
            outlier_threshold=fit_value(args, "outlier_threshold"),
            rng=np.random.default_rng(fit_value(args, "seed")),
            on_progress=lambda done, _total, stage: bar.update(done, stage),
        )
    finally:
        bar.close()


def parameter_table(parameters: dict[str, dict[str, Any]], bootstrap: int) -> str:
    """The fitted parameters as a person reads them, the interval's source named in its header."""
    from ._common import table

    source = f"bootstrap, {bootstrap} refits" if bootstrap else "Jacobian"
    rows = [
        [n, v["value"], v["stderr"], v["ci95"][0], v["ci95"][1], "yes" if v["identifiable"] else "no"]
        for n, v in parameters.items()
    ]
    return table(
        ["parameter", "value", "stderr", f"95% low ({source})", f"95% high ({source})", "identifiable"], rows
    )
