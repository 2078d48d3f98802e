"""The project's Sphinx extension: generated pages (the CLI reference from the parsers, the reproduce tables),
and the constants' own docstrings in the API reference."""

from __future__ import annotations

from pathlib import Path
from typing import Any


def _cli_reference(app: Any) -> None:
    """``reference/cli.md``'s generated block: every command and option (:func:`avglove.cli._reference.update`)."""
    from avglove.cli._reference import update

    update(str(Path(app.srcdir) / "reference" / "cli.md"))


def _reproduce(app: Any) -> None:
    """Run ``avglove reproduce --quick`` once into ``_build/reproduce`` (beside the sources: the guide embeds its
    tables by that path), and write ``comparison_shown.csv``: its comparison with numbers for a reader."""
    from avglove.reproduce.comparison import write_shown_csv

    folder = Path(app.srcdir) / "_build" / "reproduce"
    if not ((folder / "claims.csv").exists() and (folder / "comparison.csv").exists()):
        _run_quick(folder)
    write_shown_csv(folder / "comparison.csv", folder / "comparison_shown.csv")


def _run_quick(folder: Path) -> None:
    """``avglove reproduce --quick`` into ``folder``, with its progress in the build's log."""
    from sphinx.util import logging

    from avglove.progress import Progress
    from avglove.reproduce import STEPS, reproduce

    logging.getLogger(__name__).info("avglove: running reproduce --quick for the tables the guide embeds")
    bar = Progress(STEPS, "reproduce --quick (docs)", "steps")
    try:
        reproduce(folder, quick=True, on_step=lambda i, n, label: bar.update(i, label))
    finally:
        bar.close()


THESIS_ABBREVIATIONS = (
    " Eq.",
    " Eqs.",
    " Sec.",
    " Secs.",
    " Fig.",
    " Figs.",
    "(Eq.",
    "(Eqs.",
    "(Sec.",
    "(Fig.",
)
"""Abbreviations after which autosummary's one-line summaries must not stop ("(Eqs. 5.1-5.4)")."""


def _attribute_docstring(name: str) -> list[str] | None:
    """The docstring written under a module constant (``X = ...`` then a string), where ``name`` is one."""
    import importlib

    from sphinx.errors import PycodeError
    from sphinx.pycode import ModuleAnalyzer

    module_name, _, attribute = name.rpartition(".")
    try:
        module = importlib.import_module(module_name)
    except ImportError:
        return None
    lazy = getattr(module, "_LAZY", {})  # avglove's package names come from their own modules
    where = f"{module_name}.{lazy[attribute]}" if attribute in lazy else module_name
    try:
        docs = ModuleAnalyzer.for_module(where).find_attr_docs()
    except PycodeError:
        return None
    found = docs.get(("", attribute))
    return list(found) if found else None


def _constant_docstrings(app: Any, what: str, name: str, obj: Any, options: Any, lines: list[str]) -> None:
    """A module constant shows its own docstring, not that of its type (``str``, ``tuple``, ``Model``)."""
    if what not in ("data", "attribute"):
        return
    own = _attribute_docstring(name)
    if own:
        lines[:] = [line.rstrip("\n") for line in own]


def setup(app: Any) -> dict[str, Any]:
    from sphinx.ext import autosummary

    autosummary.WELL_KNOWN_ABBREVIATIONS = tuple(autosummary.WELL_KNOWN_ABBREVIATIONS) + THESIS_ABBREVIATIONS
    app.connect("builder-inited", _cli_reference)
    app.connect("builder-inited", _reproduce)
    app.connect("autodoc-process-docstring", _constant_docstrings)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
