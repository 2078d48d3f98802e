"""NSGA-II checkpoints as data: arrays and plain JSON, never pickle.

A checkpoint is one ``.npz`` file (written atomically) holding

- ``pop_X`` (n, k), ``pop_F`` (n, 2), ``pop_CV`` (n, 1): the population NSGA-II
  continues from, with ``pop_rank``, ``pop_crowding`` (its survival state:
  non-dominated rank and crowding distance, ``inf`` at a front's ends) and
  ``pop_n_gen`` (the generation each individual was born in);
- ``archive_X``, ``archive_F``: the non-dominated archive;
- ``hypervolume``: the archive's hypervolume after each generation done (what
  the convergence stop reads; one fewer than pymoo's ``generation`` counter);
- ``meta``: a JSON text with ``format`` (:data:`FORMAT`), ``format_version``,
  ``generation`` (completed iterations of pymoo's counter), ``n_eval``,
  ``wall_time_s``, ``fingerprint`` (every setting that shapes the front) and
  its ``settings_sha256``, the ``avglove`` and ``pymoo`` versions, and
  ``rng`` (the ``numpy.random.Generator``'s ``bit_generator.state``, plain data).

It is read with ``numpy.load(..., allow_pickle=False)``: a file that is
anything else (a pickle included) is refused, never executed. Everything is
validated before use: shapes, dtypes, finite values, bounds, the format and
versions, and the settings, whose first difference is named.
"""

from __future__ import annotations

import hashlib
import io
import json
import time
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .._version import __version__
from ..errors import AvgloveError
from ..files import atomic_write_bytes

__all__ = ["FORMAT", "FORMAT_VERSION", "Checkpoint", "save_checkpoint", "load_checkpoint", "restore_nsga2"]

FORMAT = "avglove-nsga2-checkpoint"
"""The format name a checkpoint file carries."""
FORMAT_VERSION = 2
"""The checkpoint format version this avglove writes and reads."""

_ARRAYS = (
    "pop_X",
    "pop_F",
    "pop_CV",
    "pop_rank",
    "pop_crowding",
    "pop_n_gen",
    "archive_X",
    "archive_F",
    "hypervolume",
)


def _pymoo_version() -> str:
    from importlib.metadata import version

    return version("pymoo")


def settings_sha256(fingerprint: Mapping[str, Any]) -> str:
    """The SHA-256 of the fingerprint's canonical JSON (sorted keys, no spaces)."""
    text = json.dumps(fingerprint, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


@dataclass(frozen=True, eq=False)
class Checkpoint:
    """The state of an NSGA-II run between two generations, as arrays and plain data.

    Attributes
    ----------
    generation : int
        The generations done.
    n_eval : int
        Evaluations so far.
    wall_time_s : float
        Seconds spent so far, over every run that wrote the checkpoint.
    rng_state : dict
        The PCG64 generator's state.
    arrays : dict of str to ndarray
        The population (``pop_*``), the archive (``archive_X``, ``archive_F``) and its
        ``hypervolume`` after each generation.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from pymoo.algorithms.moo.nsga2 import NSGA2
    >>> from avglove.optimize import GloveProblem, ParetoArchive
    >>> problem = GloveProblem("high")
    >>> algorithm = NSGA2(pop_size=10, seed=1)
    >>> _ = algorithm.setup(problem, termination=("n_gen", 4), verbose=False)
    >>> algorithm.next(); algorithm.next()
    >>> archive = ParetoArchive(problem.n_var)
    >>> archive.add(algorithm.pop.get("X"), algorithm.pop.get("F"))
    >>> path = save_checkpoint(pathlib.Path(tempfile.mkdtemp()) / "run.npz", algorithm, archive, {"run": 1}, 0.5,
    ...                        [0.1, 0.2])
    >>> c = load_checkpoint(path, {"run": 1}, n_var=9, pop_size=10, lower=problem.xl, upper=problem.xu,
    ...                     n_generations=4)
    >>> c.generation, c.wall_time_s, c.arrays["pop_X"].shape
    (3, 0.5, (10, 9))
    """

    generation: int
    n_eval: int
    wall_time_s: float
    rng_state: dict[str, Any]
    arrays: dict[str, np.ndarray]


def save_checkpoint(
    path: str | Path,
    algorithm: Any,
    archive: Any,
    fingerprint: Mapping[str, Any],
    wall_time_s: float,
    hypervolume: np.ndarray,
) -> Path:
    """Write the state of a pymoo NSGA-II ``algorithm`` and the ``archive`` to ``path`` atomically.

    Parameters
    ----------
    path : path
        The file written (``.npz``).
    algorithm : pymoo.algorithms.moo.nsga2.NSGA2
        The running algorithm, between two generations.
    archive : ParetoArchive
        The archive of non-dominated designs (``X``, ``F``).
    fingerprint : mapping
        The run's settings, stored with their hash.
    wall_time_s : float
        Seconds spent so far.
    hypervolume : ndarray
        The archive's hypervolume after each generation done (one value per generation).

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from pymoo.algorithms.moo.nsga2 import NSGA2
    >>> from avglove.optimize import GloveProblem, ParetoArchive
    >>> problem = GloveProblem("high")
    >>> algorithm = NSGA2(pop_size=10, seed=1)
    >>> _ = algorithm.setup(problem, termination=("n_gen", 4), verbose=False)
    >>> algorithm.next(); algorithm.next()
    >>> archive = ParetoArchive(problem.n_var)
    >>> archive.add(algorithm.pop.get("X"), algorithm.pop.get("F"))
    >>> path = save_checkpoint(pathlib.Path(tempfile.mkdtemp()) / "run.npz", algorithm, archive, {"run": 1}, 0.5,
    ...                        [0.1, 0.2])
    >>> c = load_checkpoint(path, {"run": 1}, n_var=9, pop_size=10, lower=problem.xl, upper=problem.xu,
    ...                     n_generations=4)
    >>> path.suffix, c.n_eval
    ('.npz', 20)
    """
    pop = algorithm.pop
    arrays = {
        "pop_X": np.asarray(pop.get("X"), dtype=float),
        "pop_F": np.asarray(pop.get("F"), dtype=float),
        "pop_CV": np.asarray(pop.get("CV"), dtype=float).reshape(len(pop), -1),
        "pop_rank": np.asarray(pop.get("rank"), dtype=np.int64),
        "pop_crowding": np.asarray(pop.get("crowding"), dtype=float),
        "pop_n_gen": np.asarray(pop.get("n_gen"), dtype=np.int64),
        "archive_X": np.asarray(archive.X, dtype=float),
        "archive_F": np.asarray(archive.F, dtype=float),
        "hypervolume": np.asarray(hypervolume, dtype=float),
    }
    meta = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "generation": int(algorithm.n_iter),
        "n_eval": int(algorithm.evaluator.n_eval),
        "wall_time_s": float(wall_time_s),
        "fingerprint": dict(fingerprint),
        "settings_sha256": settings_sha256(fingerprint),
        "avglove_version": __version__,
        "pymoo_version": _pymoo_version(),
        "rng": algorithm.random_state.bit_generator.state,
    }
    buffer = io.BytesIO()
    np.savez(buffer, meta=np.array(json.dumps(meta, allow_nan=False)), **arrays)
    return atomic_write_bytes(path, buffer.getvalue())


def _fail(path: Path, problem: str) -> AvgloveError:
    return AvgloveError(f"checkpoint {str(path)!r} {problem}; rerun without --resume (or with --overwrite)")


def load_checkpoint(
    path: str | Path,
    fingerprint: Mapping[str, Any],
    *,
    n_var: int,
    pop_size: int,
    lower: np.ndarray,
    upper: np.ndarray,
    n_generations: int,
) -> Checkpoint | None:
    """Read and validate a checkpoint; ``None`` where there is none.

    Parameters
    ----------
    path : path
        The checkpoint file.
    fingerprint : mapping
        The settings of the run resumed (:func:`~avglove.optimize.nsga2.run_fingerprint`): they
        must equal the checkpoint's.
    n_var, pop_size : int
        The problem's variables and the population size.
    lower, upper : ndarray
        The variables' bounds: every stored design must lie within them.
    n_generations : int
        The run's generations: the checkpoint's must not exceed them.

    Returns
    -------
    Checkpoint or None
        The state, validated.

    Raises
    ------
    AvgloveError
        One line naming the problem: not a checkpoint of this format (a pickle,
        a truncated or foreign file), another format or software version,
        other settings (the first that differs), wrong shapes or dtypes,
        values that are not finite or outside the bounds.

    Examples
    --------
    >>> load_checkpoint("no-such-file.npz", {}, n_var=9, pop_size=10, lower=None, upper=None, n_generations=4) is None
    True
    """
    file = Path(path)
    if not file.exists():
        return None
    try:
        with file.open("rb") as handle:
            data = np.load(handle, allow_pickle=False)
            if not isinstance(data, np.lib.npyio.NpzFile):
                raise ValueError("a single array, not an .npz archive")
            with data:
                contents = {name: data[name] for name in data.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as error:
        reason = " ".join(str(error).split())[:120] or type(error).__name__
        raise _fail(file, f"is not an avglove checkpoint ({reason})") from None
    if not isinstance(contents, dict) or "meta" not in contents:
        raise _fail(file, "is not an avglove checkpoint (no meta entry)")
    meta_array = contents.pop("meta")
    if meta_array.dtype.kind != "U" or meta_array.shape != ():
        raise _fail(file, "is not an avglove checkpoint (meta is not text)")
    try:
        meta = json.loads(str(meta_array))
    except ValueError:
        raise _fail(file, "is not an avglove checkpoint (meta is not JSON)") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise _fail(
            file,
            f"is not an avglove checkpoint (format {meta.get('format') if isinstance(meta, dict) else None!r})",
        )
    if meta.get("format_version") != FORMAT_VERSION:
        raise _fail(
            file, f"has format version {meta.get('format_version')!r}; this avglove reads {FORMAT_VERSION}"
        )
    for key, current in (("avglove_version", __version__), ("pymoo_version", _pymoo_version())):
        if meta.get(key) != current:
            raise _fail(file, f"was written by {key.split('_')[0]} {meta.get(key)!r}; this is {current!r}")
    stored = meta.get("fingerprint")
    if not isinstance(stored, dict) or meta.get("settings_sha256") != settings_sha256(stored):
        raise _fail(file, "has settings that do not match their hash")
    if stored != dict(fingerprint):
        differ = sorted(k for k in set(fingerprint) | set(stored) if stored.get(k) != fingerprint.get(k))
        raise AvgloveError(
            f"checkpoint {str(file)!r} was written with other settings ({', '.join(differ)}); "
            "rerun with the same settings or without --resume"
        )
    missing = [name for name in _ARRAYS if name not in contents]
    extra = sorted(set(contents) - set(_ARRAYS))
    if missing or extra:
        raise _fail(file, f"has entries missing {missing} or unknown {extra}")
    generation, n_eval = meta.get("generation"), meta.get("n_eval")
    for name, value, top in (("generation", generation, n_generations), ("n_eval", n_eval, None)):
        if (
            isinstance(value, bool)
            or not isinstance(value, int)
            or value < 1
            or (top is not None and value > top)
        ):
            raise _fail(file, f"has {name} = {value!r}")
    wall = meta.get("wall_time_s")
    if isinstance(wall, bool) or not isinstance(wall, (int, float)) or not np.isfinite(wall) or wall < 0:
        raise _fail(file, f"has wall_time_s = {wall!r}")
    rng = meta.get("rng")
    if not (
        isinstance(rng, dict) and rng.get("bit_generator") == "PCG64" and isinstance(rng.get("state"), dict)
    ):
        raise _fail(file, "has no PCG64 generator state")
    _check_arrays(
        file, contents, n_var=n_var, pop_size=pop_size, lower=lower, upper=upper, generation=generation
    )
    return Checkpoint(
        generation=generation,
        n_eval=n_eval,
        wall_time_s=float(wall),
        rng_state=rng,
        arrays={k: np.array(v) for k, v in contents.items()},
    )


def _check_arrays(
    file: Path,
    contents: dict[str, np.ndarray],
    *,
    n_var: int,
    pop_size: int,
    lower: np.ndarray,
    upper: np.ndarray,
    generation: int,
) -> None:
    """Raise where an array of the checkpoint has the wrong shape or dtype, or values it cannot have."""
    done = generation - 1  # pymoo's counter is one ahead of the generations done
    if contents["hypervolume"].size != done:
        raise _fail(
            file,
            f"has {contents['hypervolume'].size} hypervolume values; expected one per generation done ({done})",
        )
    n_archive = len(contents["archive_X"])
    shapes = {
        "pop_X": (pop_size, n_var),
        "pop_F": (pop_size, 2),
        "pop_CV": (pop_size, 1),
        "pop_rank": (pop_size,),
        "pop_crowding": (pop_size,),
        "pop_n_gen": (pop_size,),
        "archive_X": (n_archive, n_var),
        "archive_F": (n_archive, 2),
        "hypervolume": (contents["hypervolume"].size,),
    }
    for name, shape in shapes.items():
        array = contents[name]
        kind = "i" if name in ("pop_rank", "pop_n_gen") else "f"
        if array.dtype.kind != kind or array.shape != shape:
            raise _fail(
                file,
                f"has {name} of shape {array.shape} and dtype {array.dtype}; expected {shape}, "
                f"{'integers' if kind == 'i' else 'floats'}",
            )
        finite = np.isfinite(array) if name != "pop_crowding" else ~np.isnan(array) & (array >= 0)
        if not np.all(finite):
            raise _fail(file, f"has {name} values that are not finite")
    for name in ("pop_X", "archive_X"):
        X = contents[name]
        if np.any(X < np.asarray(lower)) or np.any(X > np.asarray(upper)):
            raise _fail(file, f"has {name} outside the variables' bounds")
    if (
        np.any(contents["pop_rank"] < 0)
        or np.any(contents["pop_n_gen"] < 1)
        or np.any(contents["pop_CV"] < 0)
        or np.any(contents["hypervolume"] < 0)
    ):
        raise _fail(file, "has negative ranks, generations, constraint violations or hypervolumes")


def restore_nsga2(algorithm: Any, checkpoint: Checkpoint) -> None:
    """Put a freshly set-up pymoo NSGA-II ``algorithm`` in the state the checkpoint holds.

    Parameters
    ----------
    algorithm : pymoo.algorithms.moo.nsga2.NSGA2
        Set up on the same problem and settings, not yet run.
    checkpoint : Checkpoint
        The state (:func:`load_checkpoint`).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from pymoo.algorithms.moo.nsga2 import NSGA2
    >>> from avglove.optimize import GloveProblem, ParetoArchive
    >>> problem = GloveProblem("high")
    >>> algorithm = NSGA2(pop_size=10, seed=1)
    >>> _ = algorithm.setup(problem, termination=("n_gen", 4), verbose=False)
    >>> algorithm.next(); algorithm.next()
    >>> archive = ParetoArchive(problem.n_var)
    >>> archive.add(algorithm.pop.get("X"), algorithm.pop.get("F"))
    >>> path = save_checkpoint(pathlib.Path(tempfile.mkdtemp()) / "run.npz", algorithm, archive, {"run": 1}, 0.5,
    ...                        [0.1, 0.2])
    >>> c = load_checkpoint(path, {"run": 1}, n_var=9, pop_size=10, lower=problem.xl, upper=problem.xu,
    ...                     n_generations=4)
    >>> fresh = NSGA2(pop_size=10, seed=1)
    >>> _ = fresh.setup(problem, termination=("n_gen", 4), verbose=False)
    >>> restore_nsga2(fresh, c)
    >>> fresh.n_iter, len(fresh.pop)
    (3, 10)
    """
    from pymoo.core.population import Population

    a = checkpoint.arrays
    try:
        algorithm.random_state.bit_generator.state = checkpoint.rng_state
    except (TypeError, ValueError, KeyError) as error:
        raise AvgloveError(f"checkpoint generator state is not valid: {error}") from None
    pop = Population.new("X", a["pop_X"])
    pop.set("F", a["pop_F"], "CV", a["pop_CV"])
    n = len(pop)
    pop.set("G", np.zeros((n, 0)), "H", np.zeros((n, 0)))
    for individual, rank, crowding, n_gen in zip(pop, a["pop_rank"], a["pop_crowding"], a["pop_n_gen"]):
        individual.evaluated = {"F", "G", "H"}
        individual.set("n_gen", int(n_gen))
        individual.set("n_iter", int(n_gen))
        individual.set("rank", int(rank))
        individual.set("crowding", np.float64(crowding))
    algorithm.pop = pop
    algorithm.off = None
    algorithm.n_iter = checkpoint.generation
    algorithm.evaluator.n_eval = checkpoint.n_eval
    algorithm.is_initialized = True
    algorithm.start_time = time.time()
    algorithm._set_optimum()
