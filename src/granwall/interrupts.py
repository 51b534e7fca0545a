"""SIGINT and SIGTERM as a flag that a run checks at its realization boundaries.

Minimal version written on the cli branch against the lead's interface (the lead reconciles):
``with install():`` turns the two signals into a flag, :func:`requested` returns the signal
number (None when none came), and the protocol raises :class:`Interrupted` after it has written
its checkpoint. A second signal while the first is pending raises KeyboardInterrupt at once (a
stalled run can still be stopped).
"""
from __future__ import annotations

import signal
import threading
from contextlib import contextmanager

_requested: int | None = None


class Interrupted(Exception):
    """A run stopped by a signal after writing its checkpoint; ``signum`` is the signal."""

    def __init__(self, signum: int, message: str = ""):
        self.signum = int(signum)
        super().__init__(message or f"interrupted by {signal.Signals(self.signum).name}")


def requested() -> int | None:
    """The number of the signal received inside :func:`install` (None: none)."""
    return _requested


def clear() -> None:
    global _requested
    _requested = None


def _handler(signum, frame):
    global _requested
    if _requested is not None:
        raise KeyboardInterrupt(f"second signal {signum}")
    _requested = signum


@contextmanager
def install(signals=(signal.SIGINT, signal.SIGTERM)):
    """Turn ``signals`` into the flag for the duration of the block (main thread only; a no-op
    elsewhere, e.g. inside a dask worker's task thread)."""
    global _requested
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _requested = None
    old = {s: signal.signal(s, _handler) for s in signals}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        _requested = None
