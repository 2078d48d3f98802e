"""A model drawn from its data: DOFs as boxes, links as lines, placed by their distance from the base."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["model_layout", "plot_model"]


def model_layout(model: Any) -> tuple[dict[str, tuple[float, float]], int]:
    """Where :func:`plot_model` places each node of ``model``: ``({node: (x, y)}, top)``.

    A DOF's row ``y`` is its link distance from the base (the base at 0, the ground above the highest
    DOF); within a row, nodes are ordered by where their neighbours below sit (fewer crossings) and
    spread evenly over ``0 < x < 1``. ``top`` is the highest DOF row.

    Parameters
    ----------
    model : Model
        The model drawn.

    Returns
    -------
    place : dict of str to (float, float)
        Every DOF, and the base and ground where a link reaches them.
    top : int
        The highest row of a DOF.

    Examples
    --------
    >>> from avglove import UNGLOVED
    >>> place, top = model_layout(UNGLOVED)
    >>> place["base"][1], place["ground"][1], top
    (0, 4, 3)
    """
    from ..core.model import BASE, GROUND

    names = [d.name for d in model.dofs]
    ends = [(link.a, link.b) for link in model.links]
    level = {BASE: 0}
    frontier = [BASE]
    while frontier:
        nxt = []
        for node in frontier:
            for a, b in ends:
                for here, there in ((a, b), (b, a)):
                    if here == node and there not in level and there != GROUND:
                        level[there] = level[node] + 1
                        nxt.append(there)
        frontier = nxt
    top = max(level.values(), default=0)
    for n in names:
        level.setdefault(n, top + 1)
    top = max(level.values())
    level[GROUND] = top + 1
    rows: dict[int, list[str]] = {}
    for node in [BASE, *names, GROUND]:
        if node in level and (node in names or any(node in e for e in ends)):
            rows.setdefault(level[node], []).append(node)
    place: dict[str, tuple[float, float]] = {}
    for y in sorted(rows):
        row = rows[y]
        if y > 0:  # order a row by where its neighbours below sit (fewer crossings)

            def below(node: str, y: int = y) -> float:
                xs = [
                    place[o][0]
                    for a, b in ends
                    for here, o in ((a, b), (b, a))
                    if here == node and o in place and place[o][1] < y
                ]
                return float(np.mean(xs)) if xs else 0.5

            row = sorted(row, key=below)
        for i, node in enumerate(row):
            place[node] = ((i + 1) / (len(row) + 1), y)
    return place, top


def plot_model(model: Any, title: str = "") -> Any:
    """A diagram of a model drawn from its data: every DOF a box (name and masses), every link a line
    labelled with its symbols, the ground and the moving base as their own nodes.

    The DOFs are placed in rows by their link distance from the base (the base at the bottom), so a
    base-excited chain reads upwards from the excitation (:func:`model_layout`).

    Parameters
    ----------
    model : Model
        The model drawn.
    title : str, optional
        The figure's title (by default the model's name, DOFs and links).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from avglove import GLOVED
    >>> fig = plot_model(GLOVED)
    >>> len(fig.axes)
    1
    """
    import dataclasses

    import matplotlib.pyplot as plt

    from ..core.model import BASE

    place, top = model_layout(model)
    names = [d.name for d in model.dofs]
    masses = {d.name: " + ".join(d.mass) for d in model.dofs}
    ends = [(link.a, link.b) for link in model.links]
    width, height = 7.5, 1.2 + 1.1 * (top + 2)
    span = top + 2.2  # the y range drawn
    fig, ax = plt.subplots(figsize=(width, height), constrained_layout=True)
    pairs: dict[frozenset[str], list[int]] = {}
    for i, (a, b) in enumerate(ends):
        pairs.setdefault(frozenset((a, b)), []).append(i)
    for link, (a, b) in zip(model.links, ends):
        (xa, ya), (xb, yb) = place[a], place[b]
        group = pairs[frozenset((a, b))]
        # links between the same two ends side by side: offsets across the line, in inches
        shift = (group.index(model.links.index(link)) - (len(group) - 1) / 2) * 0.16
        px, py = (xb - xa) * width, (yb - ya) * height / span
        length = float(np.hypot(px, py)) or 1.0
        dx, dy = -py / length * shift / width, px / length * shift * span / height
        kind = type(link).__name__
        style = {"SpringDamper": "-", "Inerter": "--", "CubicSpring": ":"}.get(kind, "-")
        ax.plot([xa + dx, xb + dx], [ya + dy, yb + dy], style, color="0.35", lw=1.4, zorder=1)
        # every coefficient field of the link (k and c, an inertance, a cubic stiffness), its ends left out
        symbols = ", ".join(
            " + ".join(getattr(link, f.name))
            for f in dataclasses.fields(link)
            if f.name not in ("a", "b") and getattr(link, f.name)
        )
        t = 0.5 if len(group) == 1 else 0.35 + 0.3 * group.index(model.links.index(link)) / (len(group) - 1)
        ax.text(
            xa + dx + t * (xb - xa),
            ya + dy + t * (yb - ya),
            symbols,
            fontsize=7.5,
            ha="center",
            va="center",
            zorder=3,
            bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.9},
        )
    for node, (x, y) in place.items():
        if node in names:
            text, face = f"{node}\n{masses[node]}", "#dbe8f5"
        else:
            text, face = ("moving base z(t)" if node == BASE else "ground"), "#eeeeee"
        ax.text(
            x,
            y,
            text,
            ha="center",
            va="center",
            fontsize=8,
            zorder=4,
            bbox={"boxstyle": "round,pad=0.35", "fc": face, "ec": "0.3"},
        )
    ax.set_xlim(0, 1)
    ax.set_ylim(-0.6, top + 1.6)
    ax.axis("off")
    ax.set_title(
        title
        or f"{model.name} model: {len(names)} DOF, {len(model.links)} links "
        "(solid: spring-damper, dashed: inerter, dotted: cubic spring)",
        fontsize=9,
    )
    return fig
