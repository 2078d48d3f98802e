"""When a run has converged (the archive's hypervolume has stopped growing) and the archive of every
non-dominated design seen."""

from __future__ import annotations

import numpy as np
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

__all__ = ["has_converged", "ParetoArchive"]


def has_converged(hypervolumes: np.ndarray, tolerance: float, window: int) -> bool:
    """Whether the last ``window`` generations grew the hypervolume by less than ``tolerance`` of it.

    Parameters
    ----------
    hypervolumes : array_like
        The archive's hypervolume after each generation so far (non-decreasing).
    tolerance : float
        The relative growth below which the run has converged; 0 never converges.
    window : int
        The generations over which the growth is measured.

    Returns
    -------
    bool
        ``True`` when there are more than ``window`` values, the last is positive, and
        ``last - hypervolumes[-1 - window] < tolerance * last``.

    Examples
    --------
    >>> has_converged([1.0, 1.5, 1.99999, 2.0], 1e-4, 2)
    False
    >>> has_converged([1.0, 1.99999, 2.0, 2.0], 1e-4, 2)
    True
    >>> has_converged([0.0, 0.0, 0.0], 1e-4, 1)  # nothing inside the reference point yet
    False
    """
    values = np.asarray(hypervolumes, dtype=float)
    if tolerance <= 0 or values.size <= window:
        return False
    last, before = values[-1], values[-1 - window]
    return bool(last > 0 and last - before < tolerance * last)


class ParetoArchive:
    """The non-dominated designs among all evaluated so far (pymoo's non-dominated sorting).

    NSGA-II's population keeps at most ``pop_size`` points of the front; the
    archive keeps every non-dominated design it has seen, so the front
    reported is denser and never loses a point to crowding truncation.
    Rows are kept sorted by ``T_pw``, then ``T_fw``; exact duplicates are dropped.

    Parameters
    ----------
    n_var : int
        The design variables (the columns of :attr:`X`).

    Attributes
    ----------
    X : ndarray, shape (n, n_var)
        The archived designs.
    F : ndarray, shape (n, 2)
        Their objectives.

    Examples
    --------
    >>> import numpy as np
    >>> archive = ParetoArchive(1)
    >>> archive.add(np.array([[0.0], [1.0], [2.0]]), np.array([[1.0, 2.0], [2.0, 1.0], [2.0, 2.0]]))
    >>> archive.F.tolist()
    [[1.0, 2.0], [2.0, 1.0]]
    """

    def __init__(self, n_var: int) -> None:
        self.X = np.empty((0, n_var))
        self.F = np.empty((0, 2))

    def add(self, X: np.ndarray, F: np.ndarray) -> None:
        """Merge designs ``X`` (n, k) with objectives ``F`` (n, 2) into the archive."""
        X = np.concatenate([self.X, np.asarray(X, dtype=float)])
        F = np.concatenate([self.F, np.asarray(F, dtype=float)])
        front = NonDominatedSorting().do(F, only_non_dominated_front=True)
        X, F = X[front], F[front]
        _, unique = np.unique(np.hstack([F, X]), axis=0, return_index=True)
        X, F = X[unique], F[unique]
        order = np.lexsort((F[:, 1], F[:, 0]))
        self.X, self.F = X[order], F[order]
