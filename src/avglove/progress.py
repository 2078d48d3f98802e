"""A one-line progress bar for long runs, drawn on stderr only when it is a terminal."""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["Progress"]


class Progress:
    """Draw ``label [#####.....] done/total unit  elapsed`` in place on a terminal.

    Parameters
    ----------
    total : int
        The count at completion.
    label : str
        Shown before the bar.
    unit : str
        Shown after the count.
    enabled : bool or None
        ``None`` (default): draw only when ``stream`` is a terminal.
    stream : file, optional
        Default ``sys.stderr``.
    """

    def __init__(self, total: int, label: str = "", unit: str = "", *, enabled: bool | None = None,
                 stream: TextIO | None = None, width: int = 30) -> None:
        self.stream = stream if stream is not None else sys.stderr
        isatty = getattr(self.stream, "isatty", None)
        self.enabled = bool(isatty and isatty()) if enabled is None else enabled
        self.total = max(int(total), 1)
        self.label = label
        self.unit = unit
        self.width = width
        self.start = time.perf_counter()

    def update(self, done: int, note: str = "") -> None:
        """Redraw the bar at ``done`` of ``total``."""
        if not self.enabled:
            return
        filled = int(self.width * min(done, self.total) / self.total)
        bar = "#" * filled + "." * (self.width - filled)
        elapsed = time.perf_counter() - self.start
        extra = f"  {note}" if note else ""
        self.stream.write(f"\r{self.label} [{bar}] {done}/{self.total} {self.unit}  {elapsed:5.1f} s{extra}")
        self.stream.flush()

    def close(self) -> None:
        """End the line."""
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()
