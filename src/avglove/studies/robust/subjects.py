"""Populations of subjects: hand-arm parameters drawn lognormal, or read from a CSV, and checked."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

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
    hand : Hand or None
        The hand whose parameters these are (None: the thesis's).

    Examples
    --------
    >>> import numpy as np
    >>> subjects = lognormal_subjects(20, rng=np.random.default_rng(1))
    >>> subjects.n, subjects.values.shape[1] == len(subjects.names)
    (20, True)
    """

    names: tuple[str, ...]
    values: np.ndarray
    hand: Any = None

    def __post_init__(self) -> None:
        if self.hand is not None and self.hand.is_thesis:
            object.__setattr__(self, "hand", None)

    @property
    def n(self) -> int:
        return self.values.shape[0]

    @property
    def sha256(self) -> str:
        """The SHA-256 of the values (and of another hand's file): what a checkpoint or a finished run checks it
        was made with."""
        import hashlib
        import json

        digest = hashlib.sha256(np.ascontiguousarray(self.values).tobytes())
        if self.hand is not None:
            digest.update(
                json.dumps([self.hand.describe(), dict(self.hand.values or {})], sort_keys=True).encode()
            )
        return digest.hexdigest()

    def on_hand(self, base: Any) -> tuple[Any, dict[str, Any], dict[str, tuple[float, str]]]:
        """The values the models assemble from, ``{reference, model}`` and the subjects' kinds (``extra`` of
        :func:`~avglove.metrics.designs.evaluate_designs`) on this population's hand."""
        if self.hand is None:
            return base, {}, {}
        values = self.hand.values_for(base)
        return values, self.hand.on_wheel, {n: (values[n], self.hand.kinds[n]) for n in self.names}


def lognormal_subjects(
    n: int,
    *,
    rng: np.random.Generator,
    cv: float = 0.2,
    correlation: float | np.ndarray = 0.0,
    base: Parameters = GEL_GLOVE,
    names: Sequence[str] | None = None,
    hand: Any = None,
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
    names : sequence of str, optional
        The parameters that vary (default every hand-arm parameter of the hand).
    hand : Hand, optional
        The hand whose parameters vary (default the thesis's); its values are the medians.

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
    other = hand is not None and not hand.is_thesis
    names = tuple((hand.symbols if other else HAND_ARM_NAMES) if names is None else names)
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
    medians = hand.values_for(base) if other else base
    nominal = np.array([medians[name] for name in names])
    normals = rng.standard_normal((int(n), k)) @ L.T
    return Subjects(names, nominal * np.exp(sigma * normals), hand if other else None)


def subjects_from_csv(path: str | Path, base: Parameters = GEL_GLOVE, hand: Any = None) -> Subjects:
    """Read subjects from a CSV whose columns are hand-arm parameter symbols (others rejected).

    Parameters
    ----------
    path : path
        The CSV file: one column per hand-arm parameter, one row per subject.
    base : Parameters
        The glove and every parameter the file does not give.
    hand : Hand, optional
        The hand whose parameters the columns are (default the thesis's).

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
    other = hand is not None and not hand.is_thesis
    names, nominal = (hand.symbols, hand.values_for(base)) if other else (HAND_ARM_NAMES, base)
    columns = read_csv_columns(path, names, option="--samples")
    for name, values in columns.items():
        if np.any(values <= 0):
            raise AvgloveError(f"--samples {str(path)!r}: {name} must be > 0 in every row")
    n = len(next(iter(columns.values())))
    values = np.column_stack([columns.get(name, np.full(n, nominal[name])) for name in names])
    return Subjects(tuple(names), values, hand if other else None)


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
    values, models, extra = subjects.on_hand(base)
    from ...core.handarm import GLOVED

    models.get("model", GLOVED).assemble(values)  # a glove that leaves the hand loose is a ModelError for all
    names = list(subjects.names)
    for bands in RANGES.values():
        T = evaluate_designs(
            subjects.values, names, bands, base=values, extra=extra, check_finite=False, **models
        )
        ok = np.isfinite(T.T_pw) & np.isfinite(T.T_fw)
        if not np.all(ok):
            i = int(np.argmin(ok))
            shown = ", ".join(
                f"{n} = {subjects.values[i, j]:.6g}"
                for j, n in enumerate(names)
                if subjects.values[i, j] != values[n]
            )
            raise AvgloveError(
                f"{where} {i + 1} gives a non-finite response ({shown or 'nominal values'}): "
                "check its hand-arm parameters"
            )
