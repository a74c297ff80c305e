"""A progress line on stderr for long runs: fraction done, rate, time left.

On a terminal the line is redrawn in place; otherwise (a Snakemake log) one line is written per
tenth of the work, so logs stay short. Nothing is written when ``enabled`` is false.
"""

from __future__ import annotations

import sys
import time


class Progress:
    """Report ``done`` out of ``total`` (any unit, e.g. simulated seconds or sweep points)."""

    def __init__(self, label: str, unit: str = "", enabled: bool = True, stream=None):
        self.label, self.unit, self.enabled = label, unit, enabled
        self.stream = stream or sys.stderr
        self.start = time.monotonic()
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.next_tenth = 1

    def __call__(self, done: float, total: float) -> None:
        if not self.enabled or total <= 0:
            return
        fraction = min(max(done / total, 0.0), 1.0)
        if not self.tty and fraction * 10 < self.next_tenth and fraction < 1.0:
            return
        self.next_tenth = int(fraction * 10) + 1
        elapsed = time.monotonic() - self.start
        rate = done / elapsed if elapsed > 0 else float("inf")
        left = (total - done) / rate if rate > 0 else float("inf")
        line = (
            f"{self.label}: {done:.4g}/{total:.4g}{self.unit} ({100 * fraction:3.0f} %), "
            f"{rate:.3g}{self.unit}/s, {left:.0f} s left"
        )
        if self.tty:
            self.stream.write("\r" + line + ("\n" if fraction >= 1.0 else ""))
        else:
            self.stream.write(line + "\n")
        self.stream.flush()
