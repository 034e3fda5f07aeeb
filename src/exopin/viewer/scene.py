r"""Meshcat visualisation of a swing: the leg's motion and its actuators' load.

The leg is drawn by Pinocchio's :class:`~pinocchio.visualize.MeshcatVisualizer`
from the visuals of its URDF; the swing is a
:class:`meshcat.animation.Animation` keyed at the trajectory's own sample
times (real time), looping. Each actuator housing is coloured by its
instantaneous load :math:`|\tau(t)| / \max_t |\tau|` (blue when idle, amber,
red at its peak; optionally it also grows), and two or three designs can be
shown side by side, each under a label with its name and torque peaks.

Two ways to show a scene, both through an ordinary ``meshcat.Visualizer``:

* :func:`swing_html` / :func:`write_swing_html`: one self-contained HTML page
  (meshcat's ``static_html``: the three.js viewer inlined, the scene commands
  embedded and replayed in order on load). No server and no network are
  involved; the page opens from a local file.
* :class:`MeshcatServer`: the live viewer. The ``meshcat-server`` process is
  started by this module bound to ``127.0.0.1`` (both its ZeroMQ socket and
  its web server), with a start-up timeout; every request to it has a
  timeout; it is stopped by :meth:`MeshcatServer.stop` (a context manager
  and an ``atexit`` hook call it) and it exits by itself when the process
  that started it goes away. A missing or blocked loopback interface raises
  :class:`ViewerError` instead of hanging.

Nothing here computes dynamics: callers pass joint angles and torques (from
:mod:`exopin.dynamics.trajectory` and :mod:`exopin.dynamics.inverse`).
"""

from __future__ import annotations

import atexit
import base64
import contextlib
import html as _html
import io as _io
import math
import os
import queue
import re
import socket
import subprocess
import sys
import tempfile
import threading
import time
import uuid as _uuid
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from exopin.exceptions import ExopinError, TrajectoryError, ViewerError

if TYPE_CHECKING:
    import meshcat

    from exopin.leg.model import LegModel

DEFAULT_HOST = "127.0.0.1"
"""The only interface the live viewer binds to."""
START_TIMEOUT = 20.0
"""Seconds to wait for the meshcat server to report its URLs."""
REQUEST_TIMEOUT = 10.0
"""Seconds to wait for the meshcat server to answer one command."""
DEFAULT_FPS = 60
"""Frame rate of the animation clips (keys are placed at the sample times)."""
SERVER_MARKER = "--exopin-meshcat-server"
"""An argument on the server's command line, to find it among processes."""
SCENE_SCRIPT_ID = "exopin-scene"
"""``id`` of the ``<script>`` element holding the scene commands of a page."""
ROOT = "exopin"
"""Meshcat path (under ``/meshcat``) that holds the designs."""

LOAD_STOPS = ((0.0, (0.20, 0.35, 0.75)), (0.5, (0.96, 0.72, 0.10)), (1.0, (0.85, 0.05, 0.05)))
"""Colour map of the load ``|tau| / peak``: (fraction, RGB) stops, linear between.
Blue is the URDF's actuator colour (idle), amber half load, red the peak."""

_UUID = re.compile(r"^[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}$")



def _import_meshcat(with_pinocchio: bool = False):
    """Import meshcat (and Pinocchio's viewer on it) without pyzmq's deprecation warning.

    meshcat 0.3 imports ``zmq.eventloop.ioloop``, which warns on every pyzmq >= 17.
    """
    import warnings

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="zmq.eventloop.ioloop is deprecated",
                                category=DeprecationWarning)
        import meshcat
        import meshcat.animation  # noqa: F401
        import meshcat.geometry  # noqa: F401

        if with_pinocchio:
            import pinocchio.visualize.meshcat_visualizer  # noqa: F401
    return meshcat


# -- inputs ------------------------------------------------------------------------

@dataclass(frozen=True)
class LegSwing:
    """One design's swing to show: its model, joint angles and (optionally) torques.

    Attributes:
        leg: the leg model (its URDF visuals are drawn).
        t: sample times [s], shape (n,), strictly increasing.
        q: joint angles [rad], shape (n, nq).
        tau: joint torques [N m], shape (n, nv), or None (motion only).
        label: text shown above the leg (default: the design name).
        period: period [s] of a periodic trajectory sampled without its end
            point; the first sample is repeated at ``t[0] + period`` so the loop
            closes smoothly. None: the clip ends at the last sample.
    """

    leg: LegModel
    t: np.ndarray
    q: np.ndarray
    tau: np.ndarray | None = None
    label: str | None = None
    period: float | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        name = self.leg.name or "the leg"
        t = np.asarray(self.t, dtype=float)
        q = np.asarray(self.q, dtype=float)
        if t.ndim != 1 or t.size < 2:
            raise TrajectoryError(f"t: must be a 1-D array of at least 2 sample times, got shape {t.shape}")
        if not np.all(np.isfinite(t)) or not np.all(np.diff(t) > 0):
            raise TrajectoryError("t: sample times must be finite and strictly increasing")
        if q.ndim != 2 or q.shape != (t.size, self.leg.model.nq):
            raise TrajectoryError(f"q: must have shape ({t.size}, {self.leg.model.nq}) for {name}, "
                                  f"got {q.shape}")
        if not np.all(np.isfinite(q)):
            raise TrajectoryError("q: joint angles must be finite")
        set_(self, "t", t)
        set_(self, "q", q)
        if self.tau is not None:
            tau = np.asarray(self.tau, dtype=float)
            if tau.shape != (t.size, self.leg.model.nv):
                raise TrajectoryError(f"tau: must have shape ({t.size}, {self.leg.model.nv}) for {name}, "
                                      f"got {tau.shape}")
            if not np.all(np.isfinite(tau)):
                raise TrajectoryError("tau: torques must be finite")
            set_(self, "tau", tau)
        if self.period is not None:
            p = float(self.period)
            if not (math.isfinite(p) and p > t[-1] - t[0]):
                raise TrajectoryError(f"period: must be longer than the sampled span {t[-1] - t[0]:g} s, "
                                      f"got {self.period!r}")
            set_(self, "period", p)

    @classmethod
    def from_samples(cls, leg: LegModel, samples: Any, tau: np.ndarray | None = None, *,
                     label: str | None = None) -> LegSwing:
        """A swing from :class:`exopin.dynamics.trajectory.Samples` (one period, end point excluded).

        Args:
            leg: the leg model.
            samples: an object with ``t``, ``q`` and ``omega`` (the loop period is ``2 pi / omega``).
            tau: torques (n, nv), e.g. ``inverse_dynamics(leg, samples).total``.
            label: text shown above the leg.
        """
        omega = getattr(samples, "omega", None)
        period = 2.0 * math.pi / float(omega) if omega else None
        return cls(leg, samples.t, samples.q, tau, label, period)

    @property
    def title(self) -> str:
        """The label shown: ``label`` or the design name."""
        return self.label or self.leg.name or "leg"

    def keys(self) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """Key times (from 0), angles and torques, with the loop-closing key if periodic."""
        t, q, tau = self.t - self.t[0], self.q, self.tau
        if self.period is not None:
            t = np.append(t, self.period)
            q = np.vstack([q, q[:1]])
            tau = None if tau is None else np.vstack([tau, tau[:1]])
        return t, q, tau


def _as_swings(swings: LegSwing | Sequence[LegSwing]) -> list[LegSwing]:
    if not isinstance(swings, LegSwing) and (isinstance(swings, (str, bytes)) or not hasattr(swings, "__iter__")):
        raise TrajectoryError(f"swings: expected a LegSwing or a list of them, got {type(swings).__name__}")
    out = [swings] if isinstance(swings, LegSwing) else list(swings)
    if not out:
        raise TrajectoryError("swings: need at least one design to show")
    for s in out:
        if not isinstance(s, LegSwing):
            raise TrajectoryError(f"swings: expected LegSwing objects, got {type(s).__name__}")
    return out


# -- geometry and load ----------------------------------------------------------------

def visual_names(leg: LegModel) -> dict[str, str]:
    """Map each named URDF ``<visual name=...>`` to its Pinocchio geometry object name.

    Pinocchio names the geometry objects of a link ``<link>_<i>`` in the order
    of the link's ``<visual>`` elements; the names given in the URDF are
    recovered from that order (and the geometry's parent frame is checked to
    be the link).
    """
    from exopin.io import parse_xml

    vm = leg.visual_model
    model = leg.model
    root = parse_xml(leg.urdf)
    out: dict[str, str] = {}
    for link in root.findall("link"):
        lname = link.get("name")
        for i, vis in enumerate(link.findall("visual")):
            vname = vis.get("name")
            if not vname:
                continue
            for gname in (vname, f"{lname}_{i}"):
                if not vm.existGeometryName(gname):
                    continue
                g = vm.geometryObjects[vm.getGeometryId(gname)]
                if model.frames[g.parentFrame].name == lname:
                    out[vname] = gname
                    break
    return out


def actuator_geometries(leg: LegModel) -> dict[str, str]:
    """The geometry object of each actuated joint's actuator housing, by joint name.

    Found by the URDF visual name ``<joint>_actuator`` (what exopin writes);
    for other URDFs, the visual of the joint's parent body whose origin is the
    joint's origin. Joints with neither are left out.
    """
    import pinocchio as pin

    names = visual_names(leg)
    vm, model = leg.visual_model, leg.model
    out: dict[str, str] = {}
    for jname in leg.joint_names:
        if f"{jname}_actuator" in names:
            out[jname] = names[f"{jname}_actuator"]
            continue
        jid = model.getJointId(jname)
        parent = model.parents[jid]
        placement: pin.SE3 = model.jointPlacements[jid]
        for g in vm.geometryObjects:
            if g.parentJoint != parent:
                continue
            frame = model.frames[g.parentFrame]
            world = frame.placement * g.placement
            if np.allclose(world.translation, placement.translation, atol=1e-9):
                out[jname] = g.name
                break
    return out


def load_fraction(tau: np.ndarray, peak: np.ndarray | float | None = None) -> np.ndarray:
    """Instantaneous load ``|tau| / peak`` in [0, 1], per column.

    Args:
        tau: torques, shape (n, nv).
        peak: per-joint reference (default: each column's own ``max |tau|``);
            a zero peak gives zero load.
    """
    a = np.abs(np.asarray(tau, dtype=float))
    p = a.max(axis=0) if peak is None else np.broadcast_to(np.asarray(peak, dtype=float), a.shape[1:])
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.where(p > 0, a / np.where(p > 0, p, 1.0), 0.0)
    return np.clip(f, 0.0, 1.0)


def load_color(fraction: np.ndarray | float) -> np.ndarray:
    """RGB colour(s) in [0, 1] of load fraction(s) by :data:`LOAD_STOPS`; shape ``(..., 3)``."""
    f = np.clip(np.asarray(fraction, dtype=float), 0.0, 1.0)
    xs = [s[0] for s in LOAD_STOPS]
    return np.stack([np.interp(f, xs, [s[1][c] for s in LOAD_STOPS]) for c in range(3)], axis=-1)


# -- recording window and static page --------------------------------------------------

class _Node(dict):
    """One node of the recorded scene tree (like meshcat's server-side tree)."""

    def __init__(self) -> None:
        super().__init__()
        self.object: bytes | None = None
        self.properties: list[bytes] = []
        self.transform: bytes | None = None
        self.animation: bytes | None = None

    def find(self, path: list[str]) -> _Node:
        node = self
        for p in path:
            node = node.setdefault(p, _Node())
        return node

    def walk(self) -> Iterator[_Node]:
        yield self
        for child in self.values():
            yield from child.walk()


def _viewer_js() -> str:
    meshcat = _import_meshcat()

    p = Path(meshcat.__file__).resolve().parent / "viewer" / "dist" / "main.min.js"
    try:
        js = p.read_text(encoding="utf-8")
    except OSError as e:
        raise ViewerError(f"meshcat: cannot read its viewer {str(p)!r}: {e.strerror}") from None
    return js.replace("</script", "<\\/script")


_PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="generator" content="exopin.viewer.scene (meshcat static_html)">
<title>{title}</title>
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>
{viewer_js}
</script>
<script id="{scene_id}" type="application/octet-stream">
{commands}
</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
(function () {{
  // Replay the recorded scene in order, synchronously: objects, then properties and
  // transforms, then the animation, so that every animation track finds its target.
  var lines = document.getElementById("{scene_id}").textContent.split("\\n");
  for (var i = 0; i < lines.length; i++) {{
    var line = lines[i].trim();
    if (line.length === 0) continue;
    var bin = atob(line);
    var bytes = new Uint8Array(bin.length);
    for (var j = 0; j < bin.length; j++) bytes[j] = bin.charCodeAt(j);
    viewer.handle_command_bytearray(bytes);
  }}
}})();
</script>
</body>
</html>
"""


class StaticWindow:
    """A meshcat window that records the scene instead of sending it to a server.

    Pass it to ``meshcat.Visualizer(window=StaticWindow())`` (see
    :func:`static_visualizer`); :meth:`get_scene` (what ``Visualizer.static_html()``
    calls) returns the self-contained page. UUIDs of geometries and materials
    are renumbered in order of appearance, so the same scene gives the same
    bytes.
    """

    zmq_url = None
    web_url = None
    server_proc = None

    def __init__(self, title: str = "exopin") -> None:
        self.title = title
        self.tree = _Node()
        self._uuids: dict[str, str] = {}

    def _renumber(self, x: Any) -> Any:
        if isinstance(x, dict):
            return {k: self._renumber(v) for k, v in x.items()}
        if isinstance(x, list):
            return [self._renumber(v) for v in x]
        if isinstance(x, str) and _UUID.match(x):
            if x not in self._uuids:
                self._uuids[x] = str(_uuid.UUID(int=len(self._uuids) + 1))
            return self._uuids[x]
        return x

    def lower(self, command: Any) -> tuple[dict[str, Any], bytes]:
        """Lower a meshcat command to its message dict and msgpack bytes (UUIDs renumbered)."""
        import umsgpack

        data = self._renumber(command.lower())
        return data, umsgpack.packb(data)

    def record(self, data: dict[str, Any], raw: bytes) -> None:
        """Apply one lowered command to the recorded tree (the server's semantics)."""
        kind = data["type"]
        path = [p for p in str(data.get("path", "")).split("/") if p]
        if kind == "set_object":
            node = self.tree.find(path)
            node.object = raw
            node.properties = []
        elif kind == "set_transform":
            self.tree.find(path).transform = raw
        elif kind == "set_property":
            self.tree.find(path).properties.append(raw)
        elif kind == "set_animation":
            self.tree.find(path).animation = raw
        elif kind == "delete":
            if path:
                parent = self.tree.find(path[:-1])
                parent.pop(path[-1], None)
            else:
                self.tree = _Node()

    def send(self, command: Any) -> None:
        """Record one meshcat command (``Visualizer.set_object`` etc. call this)."""
        data, raw = self.lower(command)
        self.record(data, raw)

    def commands(self) -> list[bytes]:
        """The scene as msgpack commands in replay order (animations last)."""
        nodes = list(self.tree.walk())
        out: list[bytes] = []
        for node in nodes:
            if node.object is not None:
                out.append(node.object)
            out.extend(node.properties)
            if node.transform is not None:
                out.append(node.transform)
        out.extend(node.animation for node in nodes if node.animation is not None)
        return out

    def get_scene(self) -> str:
        """The self-contained HTML page of the recorded scene."""
        lines = "\n".join(base64.b64encode(c).decode("ascii") for c in self.commands())
        return _PAGE.format(title=_html.escape(self.title), viewer_js=_viewer_js(),
                            scene_id=SCENE_SCRIPT_ID, commands=lines)

    def get_image(self):
        """Not available without a browser."""
        raise ViewerError("viewer: a static page cannot capture images; open it in a browser")

    def wait(self) -> str:
        """Nothing to wait for without a server."""
        return "ok"

    def open(self) -> StaticWindow:
        """Nothing to open without a server."""
        return self

    def close(self) -> None:
        """Nothing to close without a server."""


def static_visualizer(title: str = "exopin") -> meshcat.Visualizer:
    """A ``meshcat.Visualizer`` on a :class:`StaticWindow`: no server, no network."""
    meshcat = _import_meshcat()

    return meshcat.Visualizer(window=StaticWindow(title))


def page_commands(page: str) -> list[dict[str, Any]]:
    """Decode the scene commands embedded in a page written by :func:`swing_html`.

    Raises:
        ViewerError: if the page holds no exopin scene.
    """
    import umsgpack

    m = re.search(rf'<script id="{SCENE_SCRIPT_ID}"[^>]*>(.*?)</script>', page, re.S)
    if m is None:
        raise ViewerError("page: no exopin scene script in it")
    return [umsgpack.unpackb(base64.b64decode(line)) for line in m.group(1).split() if line]


# -- live server -------------------------------------------------------------------------

_SERVER_CODE = r"""
import os, sys, threading, time
parent, host, lifetime = int(sys.argv[1]), sys.argv[2], float(sys.argv[3])
from meshcat.servers.zmqserver import ZMQWebSocketBridge, walk

class Bridge(ZMQWebSocketBridge):
    # The stock bridge listens on every interface; bind the web server to `host` too.
    def make_app(self):
        app = super().make_app()
        listen = app.listen
        app.listen = lambda port, **kw: listen(port, address=self.host, **kw)
        return app

    # The stock replay sends the root's animation before the objects it animates.
    def send_scene(self, websocket):
        nodes = list(walk(self.tree))
        for node in nodes:
            if node.object is not None:
                websocket.write_message(node.object, binary=True)
            for p in node.properties:
                websocket.write_message(p, binary=True)
            if node.transform is not None:
                websocket.write_message(node.transform, binary=True)
        for node in nodes:
            if node.animation is not None:
                websocket.write_message(node.animation, binary=True)

bridge = Bridge(host=host)
print("zmq_url=" + bridge.zmq_url, flush=True)
print("web_url=" + bridge.web_url, flush=True)

def watchdog():
    start = time.monotonic()
    while True:
        time.sleep(0.2)
        if os.getppid() != parent or (lifetime > 0 and time.monotonic() - start > lifetime):
            os._exit(0)

threading.Thread(target=watchdog, daemon=True).start()
bridge.run()
"""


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
        return [sys.executable, "-u", "-W", "ignore::DeprecationWarning", "-c", _SERVER_CODE,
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
        env["PYTHONPATH"] = os.pathsep.join(p for p in (meshcat_root, env.get("PYTHONPATH")) if p)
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


# -- scene --------------------------------------------------------------------------------

@dataclass
class DesignNodes:
    """Where one design sits in the scene.

    Attributes:
        title: its label text.
        root: meshcat path of its root node (translated by ``offset``).
        offset: translation of the root [m] (side-by-side layout, lifted above the grid).
        nodes: meshcat path of each visual geometry object, by geometry name.
        actuators: geometry name of each actuated joint's housing, by joint name.
        peaks: ``max |tau|`` per joint [N m] (empty without torques).
        scale: the reference of the colouring per joint [N m] (own or shared peak).
    """

    title: str
    root: str
    offset: np.ndarray
    nodes: dict[str, str]
    actuators: dict[str, str]
    peaks: dict[str, float] = field(default_factory=dict)
    scale: dict[str, float] = field(default_factory=dict)


@dataclass
class SwingScene:
    """What :func:`add_swing` put into a viewer.

    Attributes:
        designs: one :class:`DesignNodes` per design, left to right.
        duration: length of the animation clip [s].
        animation: the ``meshcat.animation.Animation`` that was set.
    """

    designs: list[DesignNodes]
    duration: float
    animation: Any


def _placements(leg: LegModel, q: np.ndarray) -> dict[str, np.ndarray]:
    """World placements (n, 4, 4) of every visual geometry object over ``q`` (Pinocchio FK)."""
    import pinocchio as pin

    _import_meshcat(with_pinocchio=True)
    from pinocchio.visualize.meshcat_visualizer import applyScalingOnHomegeneousTransform

    model, vm = leg.model, leg.visual_model
    data, gdata = model.createData(), pin.GeometryData(vm)
    out = {g.name: np.empty((len(q), 4, 4)) for g in vm.geometryObjects}
    for k, qk in enumerate(q):
        pin.forwardKinematics(model, data, qk)
        pin.updateGeometryPlacements(model, data, vm, gdata)
        for i, g in enumerate(vm.geometryObjects):
            out[g.name][k] = applyScalingOnHomegeneousTransform(gdata.oMg[i].homogeneous, g.meshScale)
    return out


def _node_key(title: str, used: set[str]) -> str:
    key = re.sub(r"[^A-Za-z0-9_.-]+", "_", title).strip("_") or "leg"
    base, i = key, 2
    while key in used:
        key, i = f"{base}_{i}", i + 1
    used.add(key)
    return key


def _font(size: int):
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1: bitmap font only
        return ImageFont.load_default()


def label_png(title: str, lines: Sequence[str] = (), *, colorbar: str | None = None,
              width: int = 640) -> bytes:
    """A label image (PNG bytes): a title, text lines and optionally the load colour bar.

    Args:
        title: first line, large.
        lines: further lines.
        colorbar: caption of the load colour bar (None: no bar).
        width: image width [px].
    """
    from PIL import Image, ImageDraw

    big, small = _font(44), _font(26)
    height = 20 + 54 + 36 * len(lines) + (60 if colorbar else 0) + 10
    img = Image.new("RGBA", (width, height), (255, 255, 255, 0))
    d = ImageDraw.Draw(img)
    d.rounded_rectangle((2, 2, width - 3, height - 3), radius=18, fill=(255, 255, 255, 225),
                        outline=(90, 90, 90, 255), width=2)
    y = 16
    d.text((22, y), title, font=big, fill=(20, 20, 20, 255))
    y += 56
    for ln in lines:
        d.text((22, y), ln, font=small, fill=(40, 40, 40, 255))
        y += 36
    if colorbar:
        x0, x1, bar_h = 22, width - 22, 18
        rgb = load_color(np.linspace(0.0, 1.0, x1 - x0))
        for i, c in enumerate(rgb):
            d.line((x0 + i, y + 4, x0 + i, y + 4 + bar_h), fill=tuple(int(255 * v) for v in c) + (255,))
        d.text((x0, y + 26), colorbar, font=_font(22), fill=(40, 40, 40, 255))
    buf = _io.BytesIO()
    img.save(buf, format="PNG", optimize=True)
    return buf.getvalue()


def _plane(width: float, height: float):
    import meshcat.geometry as mg

    class PlaneGeometry(mg.Geometry):
        def lower(self, object_data):
            return {"uuid": self.uuid, "type": "PlaneGeometry", "width": width, "height": height,
                    "widthSegments": 1, "heightSegments": 1}

    return PlaneGeometry()


def _rot_x(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    T = np.eye(4)
    T[1:3, 1:3] = [[c, -s], [s, c]]
    return T


def _translation(p) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def _fmt_peaks(joints: Sequence[str], peaks: dict[str, float]) -> str:
    return "peak |tau|: " + ", ".join(f"{j} {peaks[j]:.3g} N m" for j in joints)


def add_swing(vis: meshcat.Visualizer, swings: LegSwing | Sequence[LegSwing], *,
              normalize: str = "own", grow: float = 0.0, fps: int = DEFAULT_FPS, loop: bool = True,
              labels: bool = True, gap: float = 0.25, camera: bool = True,
              play: bool = True) -> SwingScene:
    """Put one or more designs' swings into a meshcat viewer, animated and load-coloured.

    Each design is loaded with Pinocchio's ``MeshcatVisualizer`` under
    ``/meshcat/exopin/<name>``; the designs stand side by side along x, the
    scene centred on the origin (where the viewer's camera looks) with the
    floor grid moved below the feet. One animation holds every design: the
    moving geometry's placements (Pinocchio forward kinematics of ``q``,
    relative to the design's root) and each actuator's colour by
    ``|tau| / peak``, keyed at the sample times, so it plays in real time.

    Args:
        vis: a ``meshcat.Visualizer`` (:func:`static_visualizer`,
            :meth:`MeshcatServer.visualizer`, or your own).
        swings: the designs' swings (one, or two or three side by side).
        normalize: ``"own"``: each actuator relative to its own peak;
            ``"shared"``: relative to the largest peak of that joint over all designs.
        grow: the housing's scale grows to ``1 + grow`` at the peak (0: colour only).
        fps: frame rate of the clips (keys are placed at the exact sample times).
        loop: loop forever (else play once).
        labels: draw a label above each design (name, peaks, colour bar).
        gap: clearance between neighbouring designs [m].
        camera: place the camera on the side (-y), far enough to see everything.
        play: start playing at once.

    Returns:
        A :class:`SwingScene` describing the nodes and the animation.

    Raises:
        TrajectoryError: for inconsistent inputs or option values.
    """
    _import_meshcat(with_pinocchio=True)
    import meshcat.animation as ma
    import meshcat.geometry as mg
    import pinocchio as pin
    from PIL import Image
    from pinocchio.visualize import MeshcatVisualizer

    items = _as_swings(swings)
    if normalize not in ("own", "shared"):
        raise TrajectoryError(f"normalize: must be 'own' or 'shared', got {normalize!r}")
    if isinstance(grow, bool) or not (isinstance(grow, (int, float)) and math.isfinite(grow)
                                      and 0 <= grow <= 5):
        raise TrajectoryError(f"grow: must be a number in [0, 5], got {grow!r}")
    if isinstance(fps, bool) or not (isinstance(fps, int) and 1 <= fps <= 1000):
        raise TrajectoryError(f"fps: must be an integer in [1, 1000], got {fps!r}")
    if not (isinstance(gap, (int, float)) and math.isfinite(gap) and 0 <= gap <= 100):
        raise TrajectoryError(f"gap: must be a number in [0, 100] m, got {gap!r}")

    # keys, forward kinematics, extents (leg frame) and peaks of each design
    reach = 0.1  # housings, bars and the pelvis block around the geometry origins [m]
    prepared = []
    for s in items:
        t, q, tau = s.keys()
        place = _placements(s.leg, q)
        pts = np.concatenate([T[:, :3, 3] for T in place.values()]) if place else np.zeros((1, 3))
        peaks = {} if tau is None else {jn: float(np.abs(tau[:, j]).max())
                                        for j, jn in enumerate(s.leg.joint_names)}
        prepared.append((s, t, q, tau, place, pts.min(axis=0) - reach, pts.max(axis=0) + reach, peaks))
    shared: dict[str, float] = {}
    for *_, peaks in prepared:
        for jn, p in peaks.items():
            shared[jn] = max(shared.get(jn, 0.0), p)

    # labels (PNG textures), sized to a fixed width
    label_w, label_gap = 0.8, 0.06
    pngs = []
    for s, *_, peaks in prepared:
        if not labels:
            pngs.append(None)
            continue
        lines = [_fmt_peaks(s.leg.joint_names, peaks)] if peaks else []
        bar = None
        if peaks:
            bar = "actuator colour: |tau| / " + ("own peak" if normalize == "own" else "largest peak shown")
        png = label_png(s.title, lines, colorbar=bar)
        wpx, hpx = Image.open(_io.BytesIO(png)).size
        pngs.append((png, label_w * hpx / wpx))
    label_h = max((p[1] for p in pngs if p), default=0.0)

    # layout: side by side along x, centred on the origin
    z_lo = min(p[5][2] for p in prepared)
    z_top = max(p[6][2] for p in prepared)
    z_hi = z_top + (label_gap + label_h if labels else 0.0)
    lift = -(z_lo + z_hi) / 2.0
    widths = [max(p[6][0] - p[5][0], label_w if labels else 0.0) for p in prepared]
    total = sum(widths) + gap * (len(items) - 1)
    cursor = -total / 2.0

    anim = ma.Animation(default_framerate=fps)
    used: set[str] = set()
    designs: list[DesignNodes] = []
    for (s, t, q, tau, place, lo, hi, peaks), w, png in zip(prepared, widths, pngs):
        root = f"{ROOT}/{_node_key(s.title, used)}"
        centre_x = cursor + w / 2.0
        cursor += w + gap
        offset = np.array([centre_x - (lo[0] + hi[0]) / 2.0, 0.0, lift])
        vis[root].set_transform(_translation(offset))

        viz = MeshcatVisualizer(s.leg.model, None, s.leg.visual_model)
        viz.initViewer(viewer=vis)
        viz.loadViewerModel(rootNodeName=root)
        viz.display(q[0])
        vm = s.leg.visual_model
        nodes = {g.name: viz.getViewerNodeName(g, pin.GeometryType.VISUAL) for g in vm.geometryObjects}
        acts = actuator_geometries(s.leg)
        scale, frac = {}, None
        if tau is not None:
            scale = dict(peaks) if normalize == "own" else {jn: shared[jn] for jn in peaks}
            frac = load_fraction(tau, np.array([scale[jn] for jn in s.leg.joint_names]))
        moving = [g for g in vm.geometryObjects if g.parentJoint != 0]
        coloured = {acts[jn]: j for j, jn in enumerate(s.leg.joint_names) if jn in acts}
        for k, time_k in enumerate(t):
            with anim.at_frame(vis, float(time_k * fps)) as f:
                for g in moving:
                    f[nodes[g.name]].set_transform(place[g.name][k])
                if frac is None:
                    continue
                for gname, j in coloured.items():
                    f[nodes[gname] + "/<object>"].set_property(
                        "material.color", "color", [float(c) for c in load_color(frac[k, j])])
                    if grow > 0:
                        sc = float(1.0 + grow * frac[k, j])
                        f[nodes[gname]].set_property("scale", "vector3", [sc, sc, sc])
        if png is not None:
            data, h = png
            mat = mg.MeshBasicMaterial(map=mg.ImageTexture(mg.PngImage(data)), transparent=True)
            node = f"{root}/label"
            vis[node].set_object(_plane(label_w, h), mat)
            # root-relative: centred over the leg, in its plane, above the highest design
            where = [(lo[0] + hi[0]) / 2.0, 0.0, z_top + label_gap + h / 2.0]
            vis[node].set_transform(_translation(where) @ _rot_x(math.pi / 2))
        designs.append(DesignNodes(s.title, root, offset, nodes, acts, peaks, scale))

    duration = max(float(p[1][-1]) for p in prepared)
    vis.set_animation(anim, play=play, repetitions=math.inf if loop else 1)
    vis["/Grid"].set_transform(_translation([0.0, 0.0, z_lo + lift]))
    vis["/Axes"].set_property("visible", False)
    if camera:
        half_fov = math.radians(75.0) / 2.0  # meshcat's default perspective camera
        dist = 1.15 * max((z_hi - z_lo) / 2.0 / math.tan(half_fov),
                          total / 2.0 / (math.tan(half_fov) * 1.5), 0.5)
        # the camera node is y-up: local (0, 0, d) is world (0, -d, 0), looking at the origin
        vis["/Cameras/default/rotated/<object>"].set_property("position", [0.0, 0.0, float(dist)])
    return SwingScene(designs, duration, anim)


def _title(items: Sequence[LegSwing]) -> str:
    return "exopin swing: " + " | ".join(s.title for s in items)


def swing_html(swings: LegSwing | Sequence[LegSwing], **options: Any) -> str:
    """One self-contained HTML page animating the swing(s) (no server, no network).

    Args:
        swings: the designs' swings.
        **options: passed to :func:`add_swing`.
    """
    items = _as_swings(swings)
    vis = static_visualizer(_title(items))
    add_swing(vis, items, **options)
    return vis.static_html()


def write_swing_html(path: str | os.PathLike[str], swings: LegSwing | Sequence[LegSwing],
                     **options: Any) -> Path:
    """Write :func:`swing_html` atomically to ``path``; returns the path."""
    from exopin.io import atomic_write, check_output_path

    check_output_path(path)
    return atomic_write(path, swing_html(swings, **options))


def notebook_frame(page: str, height: int = 420):
    """An IPython HTML object showing a static page in an ``<iframe srcdoc>`` (no server).

    Args:
        page: an HTML page, e.g. from :func:`swing_html`.
        height: frame height [px].
    """
    from IPython.display import HTML

    doc = page.replace("&", "&amp;").replace('"', "&quot;")
    return HTML(f'<div style="height: {int(height)}px; width: 100%; resize: both; overflow: hidden">'
                f'<iframe srcdoc="{doc}" style="width: 100%; height: 100%; border: none"></iframe></div>')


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
                started_by = int(parts[parts.index(b"-c") + 2])
            except (ValueError, IndexError):
                continue
            if started_by != parent:
                continue
        out.append(int(p.name))
    return sorted(out)
