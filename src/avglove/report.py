"""A report of headings, paragraphs, tables and figures, written as Markdown and self-contained HTML.

Each figure is saved as ``figures/<name>.png`` with its data in
``data/<name>.csv``; the HTML embeds the PNGs (base64), so it opens offline.
Text is Markdown-light: paragraphs, ``code`` spans and ``**bold**``.
"""

from __future__ import annotations

import base64
import html
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .results import atomic_write_text, write_csv

__all__ = ["Report", "spelled", "compact"]

_CSS = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em;
       color: #222; line-height: 1.45; }
h1 { border-bottom: 2px solid #444; } h2 { border-bottom: 1px solid #bbb; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.88em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.55em; text-align: right; }
th { background: #f0f0f0; } td:first-child, th:first-child { text-align: left; }
figure { margin: 1.2em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption, .caption { font-size: 0.9em; color: #444; } code { background: #f4f4f4; padding: 0 0.2em; }
"""


_WORDS = (
    "zero",
    "one",
    "two",
    "three",
    "four",
    "five",
    "six",
    "seven",
    "eight",
    "nine",
    "ten",
    "eleven",
    "twelve",
)


def spelled(n: int) -> str:
    """``n`` in words up to twelve, in digits above (as prose writes small counts).

    Parameters
    ----------
    n : int
        A count.

    Returns
    -------
    str
        Its word, or its digits.

    Examples
    --------
    >>> spelled(9), spelled(18)
    ('nine', '18')
    """
    return _WORDS[n] if 0 <= n < len(_WORDS) else str(n)


def compact(x: float) -> str:
    """``x`` as ``:g`` writes it, without the exponent's sign and padding (``1e8``, ``1e-10``).

    Parameters
    ----------
    x : float
        The number.

    Returns
    -------
    str
        Its shortest printed form.

    Examples
    --------
    >>> compact(1e8), compact(1e-10), compact(0.05), compact(2e-05)
    ('1e8', '1e-10', '0.05', '2e-5')
    """
    text = f"{x:g}"
    mantissa, e, exponent = text.partition("e")
    return f"{mantissa}e{int(exponent)}" if e else text


def _inline_html(text: str) -> str:
    escaped = html.escape(text)
    escaped = re.sub(r"`([^`]+)`", r"<code>\1</code>", escaped)
    return re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", escaped)


def _md_cell(text: str) -> str:
    """A Markdown table cell: ``|`` escaped so that it does not split the cell."""
    return text.replace("|", "\\|")


def _cell(value: Any) -> str:
    if isinstance(value, (float, np.floating)):
        if not np.isfinite(value):
            return "-"
        return f"{float(value):.6g}"
    return str(value)


@dataclass
class Report:
    """Collects blocks, then :meth:`write` renders them into ``out``.

    Attributes
    ----------
    title : str
        The report's title (its first heading).
    out : Path
        The folder of ``report.md``, ``report.html``, ``figures/`` and ``data/``.
    blocks : list of (str, object)
        Headings, paragraphs, tables and figures in the order added.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp())
    >>> r = Report("Demo", out)
    >>> r.heading("Section")
    >>> r.table(["a", "b"], [[1, 2.5]], caption="A table.")
    >>> sorted(p.name for p in r.write())
    ['report.html', 'report.md']
    """

    title: str
    out: Path
    blocks: list[tuple[str, Any]] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.out = Path(self.out)

    def heading(self, text: str, level: int = 2) -> None:
        self.blocks.append(("heading", (level, text)))

    def text(self, text: str) -> None:
        self.blocks.append(("text", text))

    def table(self, header: Sequence[str], rows: Sequence[Sequence[Any]], caption: str = "") -> None:
        self.blocks.append(("table", (list(header), [[_cell(v) for v in row] for row in rows], caption)))

    def figure(self, name: str, fig: Any, caption: str, data: Mapping[str, Any] | None = None) -> Path:
        """Save ``fig`` as ``figures/<name>.png`` (and ``data`` as ``data/<name>.csv``); add it."""
        from .plotting import save_figure

        path = save_figure(fig, self.out / "figures" / f"{name}.png")
        if data is not None:
            write_csv({k: np.asarray(v) for k, v in data.items()}, self.out / "data" / f"{name}.csv")
        self.blocks.append(("figure", (name, caption, data is not None)))
        return path

    def figures(self) -> list[str]:
        """Names of the figures added so far."""
        return [value[0] for kind, value in self.blocks if kind == "figure"]

    def _markdown(self) -> str:
        lines = [f"# {self.title}", ""]
        for kind, value in self.blocks:
            if kind == "heading":
                level, text = value
                lines += ["#" * level + " " + text, ""]
            elif kind == "text":
                lines += [value, ""]
            elif kind == "table":
                header, rows, caption = value
                if caption:
                    lines += [f"*{caption}*", ""]
                lines.append("| " + " | ".join(_md_cell(h) for h in header) + " |")
                lines.append("|" + "|".join("---" for _ in header) + "|")
                lines += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in rows]
                lines.append("")
            else:
                name, caption, has_data = value
                lines.append(f"![{name}](figures/{name}.png)")
                lines.append("")
                data = f" Data: [`data/{name}.csv`](data/{name}.csv)." if has_data else ""
                lines += [f"*{caption}*{data}", ""]
        return "\n".join(lines)

    def _html(self) -> str:
        parts = [
            f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{html.escape(self.title)}</title>",
            f"<style>{_CSS}</style></head><body><h1>{html.escape(self.title)}</h1>",
        ]
        for kind, value in self.blocks:
            if kind == "heading":
                level, text = value
                parts.append(f"<h{level}>{_inline_html(text)}</h{level}>")
            elif kind == "text":
                parts.append(f"<p>{_inline_html(value)}</p>")
            elif kind == "table":
                header, rows, caption = value
                cap = f"<p class='caption'>{_inline_html(caption)}</p>" if caption else ""
                head = "".join(f"<th>{_inline_html(h)}</th>" for h in header)
                body = "".join(
                    "<tr>" + "".join(f"<td>{_inline_html(c)}</td>" for c in row) + "</tr>" for row in rows
                )
                parts.append(f"{cap}<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>")
            else:
                name, caption, has_data = value
                png = (self.out / "figures" / f"{name}.png").read_bytes()
                data = f" Data: <code>data/{name}.csv</code>." if has_data else ""
                parts.append(
                    f"<figure><img alt='{html.escape(name)}' src='data:image/png;base64,"
                    f"{base64.b64encode(png).decode('ascii')}'><figcaption>{_inline_html(caption)}{data}"
                    "</figcaption></figure>"
                )
        parts.append("</body></html>")
        return "\n".join(parts)

    def write(self) -> list[Path]:
        """Write ``report.md`` and ``report.html``; return their paths."""
        return [
            atomic_write_text(self.out / "report.md", self._markdown()),
            atomic_write_text(self.out / "report.html", self._html()),
        ]
