r"""The meshcat server program that :class:`exopin.viewer.server.MeshcatServer` runs.

Run as ``python -m exopin.viewer._bridge PARENT_PID HOST LIFETIME [--exopin-meshcat-server]``:
meshcat's ZeroMQ-to-WebSocket bridge with two changes, its web server bound to ``HOST``
(the stock bridge listens on every interface) and the scene replayed with the animations
last (the stock replay sends the root's animation before the objects it animates). It
prints ``zmq_url=...`` and ``web_url=...`` and exits when ``PARENT_PID`` is no longer its
parent or after ``LIFETIME`` seconds (0: no limit).
"""

import os
import sys
import threading
import time


def main(argv: list[str]) -> None:
    parent, host, lifetime = int(argv[0]), argv[1], float(argv[2])
    from meshcat.servers.zmqserver import ZMQWebSocketBridge, walk

    class Bridge(ZMQWebSocketBridge):
        def make_app(self):
            app = super().make_app()
            listen = app.listen
            app.listen = lambda port, **kw: listen(port, address=self.host, **kw)
            return app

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


if __name__ == "__main__":
    main(sys.argv[1:])
