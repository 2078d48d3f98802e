"""Decision making on a front: the thesis's Sets 1-3 (Sec. 5.2)."""

from __future__ import annotations

import numpy as np

__all__ = ["choose_sets"]


def choose_sets(F: np.ndarray) -> dict[str, int]:
    """Pick Sets 1-3 on a front ``F`` (shape (n, 2)): row indices.

    Set 1 has the least ``T_pw``, Set 3 the least ``T_fw`` (ties broken by the
    other objective), Set 2 is nearest the ideal point after normalising both
    objectives to ``[0, 1]`` over the front.

    Parameters
    ----------
    F : ndarray, shape (n, 2)
        A non-dominated front.

    Returns
    -------
    dict of str to int
        ``{"set1", "set2", "set3"}``: row indices.

    Examples
    --------
    >>> import numpy as np
    >>> choose_sets(np.array([[0.1, 0.9], [0.4, 0.35], [0.5, 0.3], [0.9, 0.1]]))
    {'set1': 0, 'set2': 1, 'set3': 3}
    """
    F = np.asarray(F, dtype=float)
    set1 = int(np.lexsort((F[:, 1], F[:, 0]))[0])
    set3 = int(np.lexsort((F[:, 0], F[:, 1]))[0])
    ideal, nadir = F.min(axis=0), F.max(axis=0)
    span = np.where(nadir > ideal, nadir - ideal, 1.0)
    distance = np.linalg.norm((F - ideal) / span, axis=1)
    set2 = int(np.lexsort((F[:, 0], distance))[0])
    return {"set1": set1, "set2": set2, "set3": set3}
