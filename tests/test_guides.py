"""The guides' Python blocks run as printed: every name they import still imports, every call still works.

Each fenced ``python`` block of ``docs/guide/*.md`` is executed in a fresh namespace, in a temporary
folder (a block may write a file), with matplotlib's non-GUI backend.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

GUIDES = Path(__file__).resolve().parents[1] / "docs" / "guide"

BLOCKS = [
    pytest.param(code, id=f"{path.stem}-{k}")
    for path in sorted(GUIDES.glob("*.md"))
    for k, code in enumerate(re.findall(r"^```python\n(.*?)^```", path.read_text("utf-8"), re.S | re.M))
]


def test_the_guides_have_python_blocks():
    assert len(BLOCKS) >= 2 and any("api_tour" in p.id for p in BLOCKS)


@pytest.mark.parametrize("code", BLOCKS)
def test_a_guides_python_block_runs(code, tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    monkeypatch.chdir(tmp_path)
    try:
        exec(compile(code, "<guide>", "exec"), {"__name__": "__guide__"})
    finally:
        plt.close("all")
