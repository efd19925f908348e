"""One signal handler for every long job: SIGINT and SIGTERM become a clean stop.

Plain Python; must not import other railsim modules.

``railsim.cli.main`` runs each command inside :func:`handling`. A long loop that can stop cleanly
(the solver's pre-step callback, a study's case loop) runs inside :func:`polled` and polls
:func:`requested` at each step; there the first signal only sets the flag. Outside a polled
section, and at a second signal anywhere, the signal raises :class:`Interrupted` at once. Either
way ``main`` ends with one line and exit code 130. A worker process calls :func:`install_in_worker`:
there a signal only sets the flag, never raises.

    with interrupt.polled():
        for step in steps:
            if interrupt.requested():
                break            # leave the results marked incomplete
            ...
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import sys
import threading
from typing import Any

SIGNALS = (signal.SIGINT, signal.SIGTERM)
EXIT_CODE = 130  # the shell's 128 + SIGINT, for SIGTERM too: "interrupted"


class Interrupted(KeyboardInterrupt):
    """The run was stopped by SIGINT or SIGTERM (a KeyboardInterrupt, so ``except Exception`` lets it pass)."""

    def __init__(self, signal_name: str = "SIGINT"):
        super().__init__(signal_name)
        self.signal_name = signal_name


# plain assignments, no lock: the handler runs in the main thread between two bytecodes, and a
# lock held there by the interrupted code would deadlock it
_state: dict[str, Any] = {"signal": None, "polled": 0, "worker": False}


def requested() -> bool:
    """True once SIGINT or SIGTERM has arrived (cheap: poll it in a solver callback)."""
    return _state["signal"] is not None


def signal_name() -> str | None:
    """'SIGINT' or 'SIGTERM' when a stop was requested, else None."""
    return _state["signal"]


def check() -> None:
    """Raise :class:`Interrupted` if a stop was requested."""
    if _state["signal"] is not None:
        raise Interrupted(_state["signal"])


def request(signum: int = signal.SIGINT) -> None:
    """Ask for a stop as the signal ``signum`` would (for the signal handler, and tests)."""
    if _state["signal"] is None:
        _state["signal"] = signal.Signals(signum).name


def reset() -> None:
    """Forget a requested stop (at the start of a command)."""
    _state["signal"] = None


def _handler(signum, frame):
    first = _state["signal"] is None
    request(signum)
    if _state["worker"] or (first and _state["polled"] > 0):
        return  # a polled loop (or the parent, for a worker) ends the work cleanly
    raise Interrupted(signal.Signals(signum).name)


@contextlib.contextmanager
def handling():
    """Install the handler for SIGINT and SIGTERM for the block (main thread only), restoring the old ones after.

    The flag is cleared on entry and on exit: a stop belongs to one command.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    reset()
    previous = {number: signal.signal(number, _handler) for number in SIGNALS}
    try:
        yield
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
        reset()  # the stop belonged to this command (an Interrupted raised from here carries its name)


@contextlib.contextmanager
def polled():
    """A block whose loop polls :func:`requested`: the first signal inside it only sets the flag."""
    _state["polled"] += 1
    try:
        yield
    finally:
        _state["polled"] -= 1


def install_in_worker(log_level: str | None = None) -> None:
    """In a worker process: a signal sets the flag only; the parent decides what stops (ProcessPool initializer)."""
    _state["worker"] = True
    reset()
    for number in SIGNALS:
        signal.signal(number, _handler)
    # third-party warnings (numpy, matplotlib) of a worker are not printed beside the parent's lines
    logging.captureWarnings(True)
    warnings_logger = logging.getLogger("py.warnings")
    warnings_logger.addHandler(logging.NullHandler())
    warnings_logger.propagate = False
    # railsim's own lines at the parent's level (-q, -v: ``log_level``, the parent's WORKER_LOG_LEVEL that the CLI
    # sets), each once per worker
    level = log_level or os.environ.get(WORKER_LOG_LEVEL)
    if level in ("DEBUG", "INFO", "WARNING", "ERROR"):
        handler = logging.StreamHandler(sys.stderr)
        handler.setLevel(level)
        handler.setFormatter(_WorkerFormat())
        seen: set = set()

        def once(record) -> bool:
            key = (record.levelno, record.getMessage())
            if key in seen:
                return False
            seen.add(key)
            return True

        handler.addFilter(once)
        own = logging.getLogger("railsim")
        own.addHandler(handler)
        own.setLevel(logging.DEBUG)
        own.propagate = False


WORKER_LOG_LEVEL = "RAILSIM_WORKER_LOG_LEVEL"  # the CLI's -q / -v for its worker processes (environment)


class _WorkerFormat(logging.Formatter):
    """A worker's railsim lines as the parent writes its own: notices plain, "warning: ..." otherwise."""

    def format(self, record) -> str:
        message = record.getMessage().strip()
        return f"warning: {message}" if record.levelno >= logging.WARNING else message


__all__ = ["EXIT_CODE", "Interrupted", "SIGNALS", "check", "handling", "install_in_worker", "polled", "request",
           "requested", "reset", "signal_name"]
