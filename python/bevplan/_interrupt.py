"""Ctrl-C during a planning call: the C++ query holds the main thread, where Python handles
SIGINT, so on the main thread the call runs on a helper thread and the main thread waits."""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable
from typing import Any


def interruptible(call: Callable[..., Any], cancel: Callable[[], None], *args: Any) -> Any:
    """``call(*args)`` (a planning call, which releases the GIL). On the main thread it runs on
    a helper thread so that Ctrl-C reaches Python: ``cancel()`` stops the query and
    KeyboardInterrupt is raised within a few tens of milliseconds."""
    if (
        threading.current_thread() is not threading.main_thread()
        or signal.getsignal(signal.SIGINT) is not signal.default_int_handler
    ):
        return call(*args)
    box: dict[str, Any] = {}
    done = threading.Event()

    def run() -> None:
        try:
            box["result"] = call(*args)
        except BaseException as exc:  # handed to the caller below
            box["error"] = exc
        finally:
            done.set()

    threading.Thread(target=run, name="bevplan-plan", daemon=True).start()
    try:
        while not done.wait(0.05):
            pass
    except KeyboardInterrupt:
        # The query must end before this thread goes on: a planning thread still running when
        # the interpreter exits would be stopped inside the C++ core. An event, not
        # Thread.join, is waited on: an interrupted join may return early.
        while not done.is_set():
            cancel()
            try:
                done.wait(0.05)
            except KeyboardInterrupt:
                continue
        raise
    if "error" in box:
        raise box["error"]
    return box["result"]
