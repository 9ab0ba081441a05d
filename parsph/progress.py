"""One line of progress on the terminal, and the end-of-run summary."""

from __future__ import annotations

import sys
import time

from .hooks import Hook


def _clock(seconds: float) -> str:
    seconds = max(0, int(round(seconds)))
    h, rem = divmod(seconds, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m:d}:{s:02d}"


class Progress(Hook):
    """Rewrites one terminal line at most every ``every`` seconds of wall time (a
    hook of the time loop, at step ends)."""

    def __init__(self, t_end: float, enabled: bool, stream=None, every: float = 0.5):
        self.t_end = t_end
        self.enabled = enabled
        self.stream = stream or sys.stderr
        self.every = every
        self.started = time.perf_counter()
        self.last = -1e300
        self.shown = False

    def step_end(self, run, report) -> None:
        self.update(run.t, run.step, run.dt)

    def update(self, t: float, step: int, dt: float) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if now - self.last < self.every or now - self.started < 1.0:
            return
        self.last = now
        elapsed = now - self.started
        rate = step / elapsed if elapsed > 0 else 0.0
        eta = elapsed * (self.t_end - t) / t if t > 0 else float("nan")
        eta_text = _clock(eta) if eta == eta else "?"
        line = (f"t = {t:.4f} / {self.t_end:g} s  step {step}  dt {dt:.2e} s  "
                f"{rate:.0f} steps/s  ETA {eta_text}")
        self.stream.write("\r" + line.ljust(78))
        self.stream.flush()
        self.shown = True

    def close(self) -> None:
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()


def want_progress(setting, stream=None) -> bool:
    """``setting`` is True, False or 'auto' (on when the stream is a terminal)."""
    if isinstance(setting, bool):
        return setting
    stream = stream or sys.stderr
    return hasattr(stream, "isatty") and stream.isatty()
