"""The NSGA-II loop (pymoo): one generator per range, the archive and its hypervolume after each
generation, the convergence stop, checkpoints and resume."""

from __future__ import annotations

__all__ = ["run_nsga2", "range_generator", "run_fingerprint"]

import os
import time
import zlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.indicators.hv import HV

from .._version import __version__
from ..errors import AvgloveError
from .checkpoint import load_checkpoint, restore_nsga2, save_checkpoint
from .convergence import ParetoArchive, has_converged
from .problem import GloveProblem
from .result import OptimizationResult
from .settings import OptimizationSettings


def range_generator(seed: int, range_key: str) -> np.random.Generator:
    """The generator of one range: a ``SeedSequence`` of the seed, keyed by the range.

    Parameters
    ----------
    seed : int
        The run's seed.
    range_key : str
        The range's name.

    Returns
    -------
    numpy.random.Generator
        Its own stream.

    Examples
    --------
    >>> a = range_generator(1, "low").random()
    >>> a == range_generator(1, "low").random() != range_generator(1, "high").random()
    True
    """
    key = zlib.crc32(range_key.encode("utf-8"))
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(key,)))


def run_fingerprint(problem: GloveProblem, settings: OptimizationSettings, range_name: str) -> dict[str, Any]:
    """What a checkpoint must match to be resumed: everything that shapes the front.

    Parameters
    ----------
    problem : GloveProblem
        The problem (its :meth:`~GloveProblem.fingerprint`).
    settings : OptimizationSettings
        NSGA-II's settings.
    range_name : str
        The range's name.

    Returns
    -------
    dict
        JSON-ready: the range, the problem, the settings that shape the front, avglove's version.

    Examples
    --------
    >>> from avglove.optimize import GloveProblem, OptimizationSettings
    >>> sorted(run_fingerprint(GloveProblem("high"), OptimizationSettings(), "high"))[:4]
    ['avglove_version', 'bands', 'base', 'n_generations']
    """
    return {
        "range": range_name,
        **problem.fingerprint(),
        "pop_size": int(settings.pop_size),
        "n_generations": int(settings.n_generations),
        "seed": int(settings.seed),
        "stop_tolerance": float(settings.stop_tolerance),
        "stop_window": int(settings.stop_window),
        "avglove_version": __version__,
    }


def run_nsga2(
    problem: GloveProblem,
    settings: OptimizationSettings = OptimizationSettings(),
    *,
    range_name: str | None = None,
    reference_point: tuple[float, float] | None = None,
    checkpoint: str | os.PathLike[str] | None = None,
    resume: bool = False,
    on_generation: Callable[[int, int], None] | None = None,
    track_hypervolume: bool = False,
) -> OptimizationResult:
    """Run NSGA-II on a :class:`GloveProblem` and return the front.

    Parameters
    ----------
    problem : GloveProblem
    settings : OptimizationSettings
    range_name : str, optional
        Names the range (for the generator and the reference point); default
        the problem's range name, else ``"bands_<first>_<last>"``.
    reference_point : (float, float), optional
        Hypervolume reference; default :data:`REFERENCE_POINTS` for the range,
        else :data:`DEFAULT_REFERENCE_POINT`.
    checkpoint : path, optional
        Where to write the state every ``settings.checkpoint_every``
        generations (atomically), as data (:mod:`avglove.optimize.checkpoint`:
        ``.npz``, no pickle). Deleted when the run completes.
    resume : bool
        Continue from ``checkpoint`` if it exists (it must match the settings).
    on_generation : callable, optional
        Called as ``on_generation(generation, n_generations)`` after each one.
    track_hypervolume : bool
        Return the archive's hypervolume after every generation (convergence
        evidence; :attr:`OptimizationResult.hypervolume_history`, NaN after a convergence stop).

    Notes
    -----
    The run stops at ``settings.n_generations`` or, before, when :func:`has_converged` says so of the
    archive's hypervolume after each generation (from ``reference_point``).

    Returns
    -------
    OptimizationResult

    Examples
    --------
    >>> result = run_nsga2(GloveProblem("high"), OptimizationSettings(pop_size=20, n_generations=5))
    >>> result.F.shape[1], result.n_evaluations
    (2, 100)
    """
    name = range_name or problem.range_name or f"bands_{problem.bands[0]}_{problem.bands[-1]}"
    fingerprint = run_fingerprint(problem, settings, name)
    path = Path(checkpoint) if checkpoint is not None else None
    algorithm = NSGA2(pop_size=settings.pop_size, seed=range_generator(settings.seed, name))
    algorithm.setup(problem, termination=("n_gen", settings.n_generations), verbose=False)
    archive = ParetoArchive(problem.n_var)
    spent, progress = 0.0, []  # seconds so far; the archive's hypervolume after each generation
    if resume and path is not None:
        spent, progress = _resume(path, algorithm, archive, problem, settings, fingerprint)
    if reference_point is None:
        reference_point = problem.default_reference_point(name)
    reference = tuple(float(r) for r in reference_point)
    indicator = HV(ref_point=np.asarray(reference, dtype=float))
    start = time.perf_counter()
    stop_reason = "generation limit"
    while algorithm.has_next():
        algorithm.next()
        archive.add(algorithm.off.get("X"), algorithm.off.get("F"))
        generation = int(algorithm.n_gen) - 1  # pymoo's n_gen counts the generation to come
        progress.append(float(indicator(archive.F)) if archive.F.size else 0.0)
        done = has_converged(progress, settings.stop_tolerance, settings.stop_window)
        if done:
            stop_reason = "converged"
        elif path is not None and generation % settings.checkpoint_every == 0 and algorithm.has_next():
            save_checkpoint(
                path, algorithm, archive, fingerprint, spent + time.perf_counter() - start, np.array(progress)
            )
        if on_generation is not None:
            on_generation(generation, settings.n_generations)
        if done:
            break
    wall = spent + time.perf_counter() - start
    history = None
    if track_hypervolume:
        history = np.full(settings.n_generations, np.nan)
        history[: len(progress)] = progress

    result = OptimizationResult.from_front(
        problem,
        settings,
        archive.X,
        archive.F,
        range_name=name,
        reference_point=reference,
        n_evaluations=int(algorithm.evaluator.n_eval),
        wall_time_s=wall,
        hypervolume_history=history,
        generations=len(progress),
        stop_reason=stop_reason,
    )
    if path is not None:
        path.unlink(missing_ok=True)
    return result


def _resume(
    path: Path,
    algorithm: Any,
    archive: ParetoArchive,
    problem: GloveProblem,
    settings: OptimizationSettings,
    fingerprint: dict[str, Any],
) -> tuple[float, list[float]]:
    """Put ``algorithm`` and ``archive`` in the state of the checkpoint at ``path``, where there is one.

    Returns the seconds spent so far and the archive's hypervolume after each generation done."""
    if path.with_suffix(".pkl").exists():
        raise AvgloveError(
            f"checkpoint {str(path.with_suffix('.pkl'))!r} is a pickle of an older avglove and is "
            "not read (unpickling can run code); rerun without --resume, or with --overwrite"
        )
    restored = load_checkpoint(
        path,
        fingerprint,
        n_var=problem.n_var,
        pop_size=settings.pop_size,
        lower=problem.xl,
        upper=problem.xu,
        n_generations=settings.n_generations,
    )
    if restored is None:
        return 0.0, []
    restore_nsga2(algorithm, restored)
    archive.X, archive.F = restored.arrays["archive_X"], restored.arrays["archive_F"]
    return restored.wall_time_s, [float(v) for v in restored.arrays["hypervolume"]]
