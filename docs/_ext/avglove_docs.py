"""The project's Sphinx extension: generated pages (the CLI reference from the parsers, the reproduce tables)."""

from __future__ import annotations

from pathlib import Path
from typing import Any


def _write_if_changed(path: Path, text: str) -> None:
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def _cli_reference(app: Any) -> None:
    """``reference/cli.md``: every command and option, from :func:`avglove.cli._reference.reference_markdown`."""
    from avglove.cli._reference import reference_markdown

    text = (
        "# Command-line reference\n\nGenerated from the command's own parsers when the documentation is built "
        "(`avglove <command> --help` prints the same). What every command does on success, on a mistake and "
        "when interrupted is in [the command line](../guide/cli.md).\n\n" + reference_markdown() + "\n"
    )
    _write_if_changed(Path(app.srcdir) / "reference" / "cli.md", text)


def _reproduce(app: Any) -> None:
    """Run ``avglove reproduce --quick`` once into ``_build/reproduce`` (beside the sources: the guide embeds its
    tables by that path)."""
    folder = Path(app.srcdir) / "_build" / "reproduce"
    if (folder / "claims.csv").exists() and (folder / "comparison.csv").exists():
        return
    from sphinx.util import logging

    from avglove.progress import Progress
    from avglove.reproduce import STEPS, reproduce

    logging.getLogger(__name__).info("avglove: running reproduce --quick for the tables the guide embeds")
    bar = Progress(STEPS, "reproduce --quick (docs)", "steps")
    try:
        reproduce(folder, quick=True, on_step=lambda i, n, label: bar.update(i, label))
    finally:
        bar.close()


def setup(app: Any) -> dict[str, Any]:
    app.connect("builder-inited", _cli_reference)
    app.connect("builder-inited", _reproduce)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
