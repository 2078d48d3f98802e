"""Progress of long runs on stderr: a bar on a terminal, plain lines elsewhere (a CI log, a pipe)."""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["Progress"]


class Progress:
    """Report ``done`` of ``total`` on stderr while a long run works.

    On a terminal the line ``label [#####.....] done/total unit  elapsed`` is
    redrawn in place; elsewhere (a pipe, a CI log) one plain line is written
    per stage (a change of ``note``), at most every ``interval_s`` seconds
    otherwise, and at completion, so a log shows a long run is alive.

    Parameters
    ----------
    total : int
        The count at completion.
    label : str
        Shown before the bar.
    unit : str
        Shown after the count.
    enabled : bool or None
        ``None`` (default): report; ``False``: stay silent (``--quiet``);
        ``True``: report (a bar only on a terminal).
    stream : file, optional
        Default ``sys.stderr``.
    interval_s : float, default 5
        Least time between plain lines.
    width : int, default 30
        Characters of the bar on a terminal.

    Examples
    --------
    >>> import io
    >>> log = io.StringIO()
    >>> bar = Progress(2, "optimize", "generations", stream=log)
    >>> bar.update(1); bar.update(2); bar.close()
    >>> log.getvalue().splitlines()[-1].split(",")[0]
    'optimize: 2/2 generations'
    """

    def __init__(
        self,
        total: int,
        label: str = "",
        unit: str = "",
        *,
        enabled: bool | None = None,
        stream: TextIO | None = None,
        width: int = 30,
        interval_s: float = 5.0,
    ) -> None:
        self.stream = stream if stream is not None else sys.stderr
        isatty = getattr(self.stream, "isatty", None)
        self.terminal = bool(isatty and isatty())
        self.enabled = enabled is not False
        self.total = max(int(total), 1)
        self.label = label
        self.unit = unit
        self.width = width
        self.interval_s = interval_s
        self.start = time.perf_counter()
        self._last_line = -float("inf")
        self._last_note = ""
        self._drawn = False

    def update(self, done: int, note: str = "") -> None:
        """Report ``done`` of ``total``."""
        if not self.enabled:
            return
        elapsed = time.perf_counter() - self.start
        extra = f"  {note}" if note else ""
        if self.terminal:
            filled = int(self.width * min(done, self.total) / self.total)
            bar = "#" * filled + "." * (self.width - filled)
            self.stream.write(
                f"\r{self.label} [{bar}] {done}/{self.total} {self.unit}  {elapsed:5.1f} s{extra}"
            )
            self._drawn = True
        else:
            now = time.perf_counter()
            if not (
                note != self._last_note or done >= self.total or now - self._last_line >= self.interval_s
            ):
                return
            self._last_line, self._last_note = now, note
            self.stream.write(
                f"{self.label.strip()}: {done}/{self.total} {self.unit}, {elapsed:.1f} s{extra}\n"
            )
        self.stream.flush()

    def close(self) -> None:
        """End the bar's line (on a terminal)."""
        if self.enabled and self.terminal and self._drawn:
            self.stream.write("\n")
            self.stream.flush()
