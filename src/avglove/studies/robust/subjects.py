"""Populations of subjects: hand-arm parameters drawn lognormal, or read from a CSV, and checked."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...core.parameters import GEL_GLOVE, HAND_ARM_NAMES, Parameters
from ...errors import AvgloveError
from ...io import read_csv_columns
from ...metrics.designs import evaluate_designs
from ...metrics.weighting import RANGES

__all__ = ["Subjects", "lognormal_subjects", "subjects_from_csv", "check_subjects"]


@dataclass(frozen=True, eq=False)
class Subjects:
    """A population: ``values`` (S, k) of the hand-arm parameters ``names``.

    Attributes
    ----------
    names : tuple of str
        Hand-arm parameter symbols.
    values : ndarray, shape (S, k)
        One row per subject.

    Examples
    --------
    >>> import numpy as np
    >>> subjects = lognormal_subjects(20, rng=np.random.default_rng(1))
    >>> subjects.n, subjects.values.shape[1] == len(subjects.names)
    (20, True)
    """

    names: tuple[str, ...]
    values: np.ndarray

    @property
    def n(self) -> int:
        return self.values.shape[0]

    @property
    def sha256(self) -> str:
        """The SHA-256 of the values: what a checkpoint or a finished run checks it was made with."""
        import hashlib

        return hashlib.sha256(np.ascontiguousarray(self.values).tobytes()).hexdigest()


def lognormal_subjects(
    n: int,
    *,
    rng: np.random.Generator,
    cv: float = 0.2,
    correlation: float | np.ndarray = 0.0,
    base: Parameters = GEL_GLOVE,
    names: Sequence[str] = HAND_ARM_NAMES,
) -> Subjects:
    """Draw ``n`` subjects: lognormal hand-arm parameters, median the nominal value.

    Parameters
    ----------
    n : int
        Number of subjects.
    rng : numpy.random.Generator
        The source of randomness.
    cv : float, default 0.2
        Coefficient of variation of each parameter; ``sigma = sqrt(ln(1 + cv^2))``
        of its logarithm.
    correlation : float or ndarray, default 0
        One coefficient between every pair of log-parameters, or a (k, k)
        correlation matrix.
    base : Parameters
        The nominal values.
    names : sequence of str
        The parameters that vary (default every hand-arm parameter).

    Returns
    -------
    Subjects
        The population.

    Examples
    --------
    >>> import numpy as np
    >>> s = lognormal_subjects(20000, rng=np.random.default_rng(0))
    >>> cv = s.values.std(axis=0) / s.values.mean(axis=0)
    >>> bool(np.all(np.abs(cv - 0.2) < 0.01))
    True
    """
    if not isinstance(rng, np.random.Generator):
        raise AvgloveError(f"rng = {rng!r} is not a numpy.random.Generator")
    if int(n) < 1:
        raise AvgloveError(f"subjects = {n!r} is not allowed: it must be an integer >= 1")
    if not (np.isfinite(cv) and cv >= 0):
        raise AvgloveError(f"cv = {cv!r} is not allowed: it must be finite and >= 0")
    names = tuple(names)
    k = len(names)
    R = np.full((k, k), float(correlation)) if np.ndim(correlation) == 0 else np.asarray(correlation, float)
    np.fill_diagonal(R, 1.0)
    if R.shape != (k, k) or not np.allclose(R, R.T):
        raise AvgloveError(f"correlation must be a number or a symmetric ({k}, {k}) matrix")
    try:
        L = np.linalg.cholesky(R)
    except np.linalg.LinAlgError:
        raise AvgloveError(
            "correlation is not positive definite (for one coefficient: need -1/(k-1) < r < 1)"
        ) from None
    sigma = np.sqrt(np.log1p(float(cv) ** 2))
    nominal = np.array([base[name] for name in names])
    normals = rng.standard_normal((int(n), k)) @ L.T
    return Subjects(names, nominal * np.exp(sigma * normals))


def subjects_from_csv(path: str | Path, base: Parameters = GEL_GLOVE) -> Subjects:
    """Read subjects from a CSV whose columns are hand-arm parameter symbols (others rejected).

    Parameters
    ----------
    path : path
        The CSV file: one column per hand-arm parameter, one row per subject.
    base : Parameters
        The glove and every parameter the file does not give.

    Returns
    -------
    Subjects
        The population over every hand-arm parameter: the file's columns, ``base`` for the others.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "s.csv"
    >>> _ = path.write_text("k_3,m_p\\n55000,1.4\\n60000,1.5\\n")
    >>> s = subjects_from_csv(path)
    >>> s.n, s.values[:, s.names.index("k_3")].tolist()
    (2, [55000.0, 60000.0])
    """
    columns = read_csv_columns(path, HAND_ARM_NAMES, option="--samples")
    for name, values in columns.items():
        if np.any(values <= 0):
            raise AvgloveError(f"--samples {str(path)!r}: {name} must be > 0 in every row")
    n = len(next(iter(columns.values())))
    values = np.column_stack([columns.get(name, np.full(n, base[name])) for name in HAND_ARM_NAMES])
    return Subjects(HAND_ARM_NAMES, values)


def check_subjects(subjects: Subjects, base: Parameters = GEL_GLOVE, *, where: str = "subject") -> None:
    """Check that the gel glove's response is finite for every subject, before any long run.

    Parameters
    ----------
    subjects : Subjects
        The population.
    base : Parameters
        The glove and every other parameter.
    where : str, default "subject"
        What a row is called in the message (``"row"`` of a CSV, say).

    Raises
    ------
    ModelError
        If the glove of ``base`` does not tie the hand to the handle.
    AvgloveError
        Naming the first subject (1-based, as ``where`` counts them) whose
        hand-arm parameters give a non-finite or singular response.

    Examples
    --------
    >>> import numpy as np
    >>> subjects = lognormal_subjects(20, rng=np.random.default_rng(1))
    >>> check_subjects(subjects)
    """
    from ...core.handarm import GLOVED

    GLOVED.assemble(base)  # a glove that leaves the hand loose is a ModelError for every subject
    names = list(subjects.names)
    for bands in RANGES.values():
        T = evaluate_designs(subjects.values, names, bands, base=base, check_finite=False)
        ok = np.isfinite(T.T_pw) & np.isfinite(T.T_fw)
        if not np.all(ok):
            i = int(np.argmin(ok))
            shown = ", ".join(
                f"{n} = {subjects.values[i, j]:.6g}"
                for j, n in enumerate(names)
                if subjects.values[i, j] != base[n]
            )
            raise AvgloveError(
                f"{where} {i + 1} gives a non-finite response ({shown or 'nominal values'}): "
                "check its hand-arm parameters"
            )
