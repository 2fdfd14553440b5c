"""Where meshcat commands go: a live viewer (meshcat's own server, in a subprocess) or a
recording kept in memory for a self-contained HTML page.

meshcat 0.3.2's ``Visualizer.close()`` does not stop its server; :func:`stop` does.
"""

from __future__ import annotations

from typing import Any

import meshcat
import umsgpack


class RecordingWindow:
    """A meshcat window that keeps every command, msgpack-encoded exactly as the server
    would forward it to a browser (``viewer.handle_command_bytearray`` reads them back)."""

    def __init__(self) -> None:
        self.commands: list[bytes] = []

    def send(self, command: Any) -> None:
        self.commands.append(umsgpack.packb(command.lower()))


def recorder() -> tuple[meshcat.Visualizer, RecordingWindow]:
    """A visualizer whose commands are recorded, not sent."""
    window = RecordingWindow()
    return meshcat.Visualizer(window=window), window


def live() -> meshcat.Visualizer:
    """Start meshcat's server (its ZMQ and web ports move to the next free ones when taken)
    and return a visualizer connected to it; ``vis.url()`` is the page to open."""
    return meshcat.Visualizer()


def stop(vis: meshcat.Visualizer) -> None:
    """Stop a live visualizer's server process."""
    process = getattr(vis.window, "server_proc", None)
    if process is not None and process.poll() is None:
        process.kill()
        process.wait()
