"""A report of headings, paragraphs, tables and figures, written as Markdown and self-contained HTML.

Each figure is saved as ``figures/<name>.png`` with its data in
``data/<name>.csv``; the HTML embeds the PNGs (base64), so it opens offline.
Text is Markdown-light: paragraphs, ``code`` spans, ``**bold**`` and ``*italic*``.
Both open with a table of contents linking every section (the HTML's
headings carry anchors; the Markdown's links follow GitHub's heading
slugs).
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

from .files import atomic_write_text
from .results import write_csv

__all__ = ["Report", "spelled", "compact", "slug", "CELL_DIGITS"]

_CSS = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em;
       color: #222; line-height: 1.45; }
h1 { border-bottom: 2px solid #444; } h2 { border-bottom: 1px solid #bbb; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.88em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.55em; text-align: left; vertical-align: top; }
th { background: #f0f0f0; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
nav.toc ol { columns: 2; } .toc-title { font-weight: bold; font-size: 1.2em; }
h2 a.anchor { color: #bbb; text-decoration: none; margin-left: 0.3em; } h2 a.anchor::after { content: "#"; }
table { display: block; overflow-x: auto; max-width: 100%; }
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


_ITALIC = re.compile(r"(?<![\w*])\*(?=\S)([^*]+?)(?<=\S)\*(?![\w*])")
_NUMBER = re.compile(r"[-+]?(\d[\d,]*\.?\d*|\.\d+)(e[-+]?\d+)?%?")


def _inline_html(text: str) -> str:
    parts = re.split(r"(`[^`]+`)", text)  # code spans are kept as they are
    out = []
    for part in parts:
        if part.startswith("`") and part.endswith("`") and len(part) > 1:
            out.append(f"<code>{html.escape(part[1:-1])}</code>")
            continue
        escaped = html.escape(part)
        escaped = re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", escaped)
        out.append(_ITALIC.sub(r"<em>\1</em>", escaped))
    return "".join(out)


def slug(text: str, taken: set[str] | None = None) -> str:
    """The anchor of a heading, as GitHub makes it (lower case, punctuation dropped, spaces to ``-``).

    Parameters
    ----------
    text : str
        The heading.
    taken : set of str, optional
        Anchors already used; a repeat gets ``-1``, ``-2``, .. and is added.

    Returns
    -------
    str
        The anchor.

    Examples
    --------
    >>> used = set()
    >>> slug("Time domain (Sec. 4.1, Fig. 4.1)", used), slug("Time domain (Sec. 4.1, Fig. 4.1)", used)
    ('time-domain-sec-41-fig-41', 'time-domain-sec-41-fig-41-1')
    """
    base = re.sub(r"[^\w\- ]", "", text.strip().lower()).replace(" ", "-")
    if taken is None:
        return base
    anchor, k = base, 0
    while anchor in taken:
        k += 1
        anchor = f"{base}-{k}"
    taken.add(anchor)
    return anchor


def _md_cell(text: str) -> str:
    """A Markdown table cell: ``|`` escaped so that it does not split the cell."""
    return text.replace("|", "\\|")


CELL_DIGITS = 4
"""Significant digits of a number in a report table (the CSVs beside the report keep every digit)."""


def _cell(value: Any) -> str:
    if isinstance(value, (float, np.floating)):
        if not np.isfinite(value):
            return "-"
        return f"{float(value):.{CELL_DIGITS}g}"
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

    def _contents(self) -> list[tuple[str, str]]:
        """``(anchor, heading)`` of every section heading (level 2), in order."""
        taken: set[str] = set()
        return [
            (slug(value[1], taken), value[1])
            for kind, value in self.blocks
            if kind == "heading" and value[0] == 2
        ]

    def _markdown(self) -> str:
        lines = [f"# {self.title}", ""]
        contents = self._contents()
        if len(contents) > 1:
            lines += ["Contents:", ""] + [
                f"{i}. [{text}](#{anchor})" for i, (anchor, text) in enumerate(contents, 1)
            ]
            lines.append("")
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
        contents = iter(self._contents())
        toc = self._contents()
        if len(toc) > 1:
            items = "".join(f"<li><a href='#{anchor}'>{_inline_html(text)}</a></li>" for anchor, text in toc)
            parts.append(f"<nav class='toc'><p class='toc-title'>Contents</p><ol>{items}</ol></nav>")
        for kind, value in self.blocks:
            if kind == "heading":
                level, text = value
                if level == 2:
                    anchor = next(contents)[0]
                    parts.append(
                        f"<h2 id='{anchor}'>{_inline_html(text)}<a class='anchor' href='#{anchor}' "
                        f"aria-label='link to this section'></a></h2>"
                    )
                else:
                    parts.append(f"<h{level}>{_inline_html(text)}</h{level}>")
            elif kind == "text":
                parts.append(f"<p>{_inline_html(value)}</p>")
            elif kind == "table":
                header, rows, caption = value
                cap = f"<p class='caption'>{_inline_html(caption)}</p>" if caption else ""
                head = "".join(f"<th>{_inline_html(h)}</th>" for h in header)
                body = "".join(
                    "<tr>"
                    + "".join(
                        f"<td class='num'>{_inline_html(c)}</td>"
                        if _NUMBER.fullmatch(c.strip())
                        else f"<td>{_inline_html(c)}</td>"
                        for c in row
                    )
                    + "</tr>"
                    for row in rows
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
