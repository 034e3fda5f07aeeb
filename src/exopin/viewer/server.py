r"""The live viewer: a meshcat server process on the loopback interface, started and stopped here.

:class:`MeshcatServer` runs the bridge program :mod:`exopin.viewer._bridge` (``python -m
exopin.viewer._bridge``) bound to ``127.0.0.1`` (both its ZeroMQ socket and its web
server), with a start-up timeout; every request to it has a timeout (:class:`LiveWindow`);
it is stopped by :meth:`MeshcatServer.stop` (a context manager and an ``atexit`` hook call
it) and it exits by itself when the process that started it goes away. A missing or
blocked loopback interface raises :class:`~exopin.exceptions.ViewerError` instead of
hanging (:func:`check_loopback`). :func:`server_processes` finds the servers still running
(Linux ``/proc``).
"""

from __future__ import annotations

import atexit
import contextlib
import os
import queue
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from exopin.exceptions import ViewerError
from exopin.viewer.static import StaticWindow, _import_meshcat

if TYPE_CHECKING:
    import meshcat

DEFAULT_HOST = "127.0.0.1"
"""The only interface the live viewer binds to."""
START_TIMEOUT = 20.0
"""Seconds to wait for the meshcat server to report its URLs."""
REQUEST_TIMEOUT = 10.0
"""Seconds to wait for the meshcat server to answer one command."""
SERVER_MARKER = "--exopin-meshcat-server"
"""An argument on the server's command line, to find it among processes."""
BRIDGE_MODULE = "exopin.viewer._bridge"
"""The server program, run as ``python -m`` (:mod:`exopin.viewer._bridge`)."""


def check_loopback(host: str = DEFAULT_HOST, timeout: float = 2.0) -> None:
    """Check that a TCP server can listen on ``host`` and be reached there.

    Raises:
        ViewerError: naming the interface, if binding or connecting fails or
            does not finish within ``timeout`` seconds.
    """
    srv = None
    try:
        srv = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        srv.settimeout(timeout)
        srv.bind((host, 0))
        srv.listen(1)
        port = srv.getsockname()[1]
        with socket.create_connection((host, port), timeout=timeout):
            pass
    except (OSError, socket.timeout) as e:
        why = "timed out" if isinstance(e, socket.timeout) else (e.strerror or str(e))
        raise ViewerError(f"host: the loopback interface {host} is not usable ({why}); the live meshcat "
                          "viewer needs it (write a static page with -o instead)") from None
    finally:
        if srv is not None:
            srv.close()


class LiveWindow(StaticWindow):
    """A meshcat window talking to a :class:`MeshcatServer` over ZeroMQ with timeouts.

    It also records the scene, so ``Visualizer.static_html()`` works offline.
    """

    def __init__(self, zmq_url: str, web_url: str, *, timeout: float = REQUEST_TIMEOUT,
                 server_proc: subprocess.Popen | None = None, title: str = "exopin") -> None:
        import zmq

        super().__init__(title)
        self.zmq_url, self.web_url, self.server_proc = zmq_url, web_url, server_proc
        self.timeout = float(timeout)
        self._context = zmq.Context()
        self.zmq_socket = None
        self.connect_zmq()

    def connect_zmq(self) -> None:
        """(Re)connect the request socket with send/receive timeouts and no linger."""
        import zmq

        if self.zmq_socket is not None:
            self.zmq_socket.close(0)
        s = self._context.socket(zmq.REQ)
        ms = max(1, int(self.timeout * 1000))
        s.setsockopt(zmq.LINGER, 0)
        s.setsockopt(zmq.RCVTIMEO, ms)
        s.setsockopt(zmq.SNDTIMEO, ms)
        s.connect(self.zmq_url)
        self.zmq_socket = s

    def request(self, frames: list[bytes]) -> bytes:
        """Send one multipart request and return the reply.

        Raises:
            ViewerError: if the server does not answer within the timeout.
        """
        import zmq

        if self.zmq_socket is None:
            raise ViewerError("viewer: the meshcat connection is closed")
        try:
            self.zmq_socket.send_multipart(frames)
            return self.zmq_socket.recv()
        except zmq.ZMQError as e:
            self.connect_zmq()  # a REQ socket that timed out cannot be reused
            raise ViewerError(f"viewer: the meshcat server at {self.zmq_url} did not answer within "
                              f"{self.timeout:g} s ({e})") from None

    def send(self, command: Any) -> None:
        """Record ``command`` and send it to the server."""
        data, raw = self.lower(command)
        self.record(data, raw)
        reply = self.request([data["type"].encode(), str(data.get("path", "")).encode(), raw])
        if reply != b"ok":
            raise ViewerError(f"viewer: the meshcat server refused {data['type']}: {reply[:80]!r}")

    def wait(self) -> str:
        """Block until a browser is connected (bounded by the request timeout)."""
        return self.request([b"wait"]).decode("utf-8")

    def open(self) -> LiveWindow:
        """Open the viewer's URL in the default web browser."""
        import webbrowser

        webbrowser.open(self.web_url, new=2)
        return self

    def close(self) -> None:
        """Close the ZeroMQ connection (the server keeps running)."""
        if self.zmq_socket is not None:
            self.zmq_socket.close(0)
            self.zmq_socket = None
        self._context.term()


class MeshcatServer:
    """A ``meshcat-server`` process bound to the loopback interface, started and stopped here.

    Use it as a context manager::

        with MeshcatServer() as server:
            vis = server.visualizer()
            add_swing(vis, swing)
            print(server.web_url)

    Args:
        host: interface to bind; only loopback addresses are accepted.
        start_timeout: seconds to wait for the server to come up.
        request_timeout: seconds to wait for each answer of the server.
        lifetime: if given, the server exits by itself after this many seconds.

    Raises:
        ViewerError: from :meth:`start` if the loopback is unusable, the
            server exits early or does not come up in time.
    """

    def __init__(self, host: str = DEFAULT_HOST, *, start_timeout: float = START_TIMEOUT,
                 request_timeout: float = REQUEST_TIMEOUT, lifetime: float | None = None) -> None:
        if host not in ("127.0.0.1", "localhost") and not host.startswith("127."):
            raise ViewerError(f"host: the viewer binds to a loopback address only, got {host!r}")
        self.host = "127.0.0.1" if host == "localhost" else host
        self.start_timeout = float(start_timeout)
        self.request_timeout = float(request_timeout)
        self.lifetime = lifetime
        self.proc: subprocess.Popen | None = None
        self.window: LiveWindow | None = None
        self.zmq_url: str | None = None
        self.web_url: str | None = None
        self._stderr = None

    @property
    def pid(self) -> int | None:
        """Process id of the server, or None when not started."""
        return self.proc.pid if self.proc is not None else None

    @property
    def running(self) -> bool:
        """Whether the server process is alive."""
        return self.proc is not None and self.proc.poll() is None

    def command(self) -> list[str]:
        """The server's command line."""
        return [sys.executable, "-u", "-W", "ignore::DeprecationWarning", "-m", BRIDGE_MODULE,
                str(os.getpid()), self.host,
                repr(float(self.lifetime or 0.0)), SERVER_MARKER]

    def _stderr_tail(self) -> str:
        if self._stderr is None:
            return ""
        with contextlib.suppress(OSError, ValueError):
            self._stderr.seek(0)
            lines = self._stderr.read().decode("utf-8", "replace").strip().splitlines()
            return lines[-1] if lines else ""
        return ""

    def start(self) -> MeshcatServer:
        """Start the server and connect to it (no-op if running)."""
        meshcat = _import_meshcat()

        if self.running:
            return self
        check_loopback(self.host)
        env = dict(os.environ)
        meshcat_root = str(Path(meshcat.__file__).resolve().parent.parent)
        exopin_root = str(Path(__file__).resolve().parents[2])  # the folder holding the exopin package
        env["PYTHONPATH"] = os.pathsep.join(p for p in (exopin_root, meshcat_root, env.get("PYTHONPATH")) if p)
        self._stderr = tempfile.TemporaryFile()
        try:
            self.proc = subprocess.Popen(self.command(), stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                         stderr=self._stderr, env=env, start_new_session=True,
                                         close_fds=True)
        except OSError as e:
            raise ViewerError(f"viewer: cannot start the meshcat server: {e.strerror}") from None
        atexit.register(self.stop)
        lines: queue.Queue[str | None] = queue.Queue()

        def pump(stream) -> None:  # drain stdout for the server's whole life
            with contextlib.suppress(OSError, ValueError):  # ValueError: closed by stop()
                for raw in iter(stream.readline, b""):
                    lines.put(raw.decode("utf-8", "replace").strip())
            lines.put(None)

        threading.Thread(target=pump, args=(self.proc.stdout,), daemon=True).start()
        urls: dict[str, str] = {}
        deadline = time.monotonic() + self.start_timeout
        while len(urls) < 2:
            try:
                line = lines.get(timeout=max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                tail = self._stderr_tail()
                self.stop()
                raise ViewerError(f"viewer: the meshcat server did not start on {self.host} within "
                                  f"{self.start_timeout:g} s" + (f" ({tail})" if tail else "")) from None
            if line is None:  # its stdout closed: it exited (or is exiting)
                with contextlib.suppress(subprocess.TimeoutExpired):
                    self.proc.wait(2.0)
                code, tail = self.proc.returncode, self._stderr_tail()
                self.stop()
                raise ViewerError("viewer: the meshcat server exited at start-up"
                                  + (f" with status {code}" if code is not None else "")
                                  + (f": {tail}" if tail else ""))
            for key in ("zmq_url", "web_url"):
                if line.startswith(key + "="):
                    urls[key] = line.split("=", 1)[1]
        self.zmq_url, self.web_url = urls["zmq_url"], urls["web_url"]
        self.window = LiveWindow(self.zmq_url, self.web_url, timeout=self.request_timeout,
                                 server_proc=self.proc)
        return self

    def visualizer(self) -> meshcat.Visualizer:
        """A ``meshcat.Visualizer`` on this server (started if needed)."""
        meshcat = _import_meshcat()

        self.start()
        return meshcat.Visualizer(window=self.window)

    def serve(self, duration: float | None = None, *, poll: float = 0.2) -> None:
        """Keep the viewer up for ``duration`` seconds (None: until interrupted).

        Raises:
            ViewerError: if the server process dies meanwhile.
        """
        end = None if duration is None else time.monotonic() + max(0.0, float(duration))
        while end is None or time.monotonic() < end:
            if not self.running:
                raise ViewerError("viewer: the meshcat server stopped unexpectedly"
                                  + (f": {self._stderr_tail()}" if self._stderr_tail() else ""))
            time.sleep(poll if end is None else max(0.0, min(poll, end - time.monotonic())))

    def stop(self, timeout: float = 3.0) -> None:
        """Close the connection and end the server process (idempotent)."""
        with contextlib.suppress(Exception):
            atexit.unregister(self.stop)
        if self.window is not None:
            with contextlib.suppress(Exception):
                self.window.close()
            self.window = None
        proc, self.proc = self.proc, None
        if proc is not None:
            if proc.poll() is None:
                with contextlib.suppress(OSError):
                    proc.terminate()
                try:
                    proc.wait(timeout)
                except subprocess.TimeoutExpired:
                    with contextlib.suppress(OSError):
                        proc.kill()
                    proc.wait(timeout)
            if proc.stdout is not None:
                with contextlib.suppress(OSError):
                    proc.stdout.close()
        if self._stderr is not None:
            with contextlib.suppress(OSError):
                self._stderr.close()
            self._stderr = None

    def __enter__(self) -> MeshcatServer:
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()



def server_processes(parent: int | None = None) -> list[int]:
    """Process ids of running meshcat servers started by :class:`MeshcatServer` (Linux ``/proc``).

    Args:
        parent: only those started by this process id (default: any).
    """
    out = []
    marker = SERVER_MARKER.encode()
    for p in Path("/proc").glob("[0-9]*"):
        try:
            parts = (p / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if marker not in parts:
            continue
        if parent is not None:
            try:
                flag = b"-m" if b"-m" in parts else b"-c"
                started_by = int(parts[parts.index(flag) + 2])
            except (ValueError, IndexError):
                continue
            if started_by != parent:
                continue
        out.append(int(p.name))
    return sorted(out)
