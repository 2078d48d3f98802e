"""Progress of long runs on stderr: a bar on a terminal, plain lines elsewhere (a CI log, a pipe)."""

from __future__ import annotations

import sys
import threading
import time
import weakref
from typing import TextIO

__all__ = ["Progress"]


class Progress:
    """Report ``done`` of ``total`` on stderr while a long run works.

    On a terminal the line ``label [#####.....] done/total unit  elapsed`` is
    redrawn in place; elsewhere (a pipe, a CI log) one plain line is written
    per stage (a change of ``note``), at most every ``interval_s`` seconds
    otherwise, and at completion. While a step takes long, a line is written
    at least every ``heartbeat_s`` seconds all the same (a background thread):
    what is being computed, how far the run is and, once a step is done, an
    estimate of the time left; so a log shows a long run is alive.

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
    heartbeat_s : float, optional
        Longest time without a line while the run works (to half a second); default
        :attr:`HEARTBEAT_S`; ``math.inf``: no heartbeat.

    Examples
    --------
    >>> import io
    >>> log = io.StringIO()
    >>> bar = Progress(2, "optimize", "generations", stream=log)
    >>> bar.update(1); bar.update(2); bar.close()
    >>> log.getvalue().splitlines()[-1].split(",")[0]
    'optimize: 2/2 generations'
    """

    HEARTBEAT_S = 8.0
    """The default longest time without a line (s): with the half-second check, under 10 s."""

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
        heartbeat_s: float | None = None,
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
        self._done = 0
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._beat: threading.Thread | None = None
        every_s = self.HEARTBEAT_S if heartbeat_s is None else float(heartbeat_s)
        if self.enabled and every_s < float("inf"):
            self._beat = threading.Thread(target=_heartbeat, args=(weakref.ref(self), every_s), daemon=True)
            self._beat.start()

    def _left(self, done: int, elapsed: float) -> str:
        if done <= 0 or done >= self.total:
            return ""
        return f", about {elapsed / done * (self.total - done):.0f} s left"

    def _beat_once(self, every_s: float) -> None:
        """Write a line if none was written for ``every_s`` seconds."""
        with self._lock:
            now = time.perf_counter()
            if now - max(self._last_line, self.start) < every_s or self._stop.is_set():
                return
            elapsed = now - self.start
            working = f"  {self._last_note} (still working)" if self._last_note else "  (still working)"
            if self.terminal:
                self._draw(self._done, elapsed, working)
            else:
                self.stream.write(
                    f"{self.label.strip()}: {self._done}/{self.total} {self.unit}, {elapsed:.1f} s"
                    f"{self._left(self._done, elapsed)}{working}\n"
                )
            self._last_line = now
            self.stream.flush()

    def _draw(self, done: int, elapsed: float, extra: str) -> None:
        filled = int(self.width * min(done, self.total) / self.total)
        bar = "#" * filled + "." * (self.width - filled)
        self.stream.write(f"\r{self.label} [{bar}] {done}/{self.total} {self.unit}  {elapsed:5.1f} s{extra}")
        self._drawn = True

    def update(self, done: int, note: str = "") -> None:
        """Report ``done`` of ``total``."""
        if not self.enabled:
            return
        if done >= self.total:
            self._stop.set()  # finished: nothing more to keep alive
        with self._lock:
            self._done = done
            now = time.perf_counter()
            elapsed = now - self.start
            extra = f"  {note}" if note else ""
            if self.terminal:
                self._draw(done, elapsed, extra)
                self._last_line, self._last_note = now, note
            else:
                if not (
                    note != self._last_note or done >= self.total or now - self._last_line >= self.interval_s
                ):
                    return
                self._last_line, self._last_note = now, note
                self.stream.write(
                    f"{self.label.strip()}: {done}/{self.total} {self.unit}, {elapsed:.1f} s"
                    f"{self._left(done, elapsed)}{extra}\n"
                )
            self.stream.flush()

    def close(self) -> None:
        """Stop the heartbeat and end the bar's line (on a terminal)."""
        self._stop.set()
        if self._beat is not None and self._beat is not threading.current_thread():
            self._beat.join()
        if self.enabled and self.terminal and self._drawn:
            self.stream.write("\n")
            self.stream.flush()


def _heartbeat(ref: weakref.ref, every_s: float) -> None:
    """The heartbeat thread: it holds its bar weakly, and ends with :meth:`Progress.close`, at completion,
    or when the bar is garbage collected (a bar never closed does not keep a thread alive)."""
    while True:
        bar = ref()
        if bar is None:
            return
        stop = bar._stop
        del bar
        if stop.wait(min(every_s / 4, 0.5)):
            return
        bar = ref()
        if bar is None:
            return
        bar._beat_once(every_s)
        del bar
