"""The viewer: a swing in meshcat, actuators coloured by load.

* :mod:`exopin.viewer.scene` - the swing scene (:class:`LegSwing`, load colours, :func:`add_swing`,
  :func:`swing_html`);
* :mod:`exopin.viewer.static` - the static page (a recording meshcat window, no server);
* :mod:`exopin.viewer.server` - the live viewer (:class:`MeshcatServer`, :class:`LiveWindow`,
  the loopback check, :func:`server_processes`);
* :mod:`exopin.viewer._bridge` - the meshcat server program the live viewer runs.

Every public name is here (loaded on first use): ``from exopin import viewer as viz``.
"""

from __future__ import annotations

from exopin.lazy import exports

_SCENE = ("LegSwing", "DesignNodes", "SwingScene", "LOAD_STOPS", "DEFAULT_FPS", "ROOT", "visual_names",
          "actuator_geometries", "load_fraction", "load_color", "label_png", "add_swing", "swing_html",
          "write_swing_html")
_STATIC = ("StaticWindow", "static_visualizer", "page_commands", "notebook_frame", "SCENE_SCRIPT_ID")
_SERVER = ("MeshcatServer", "LiveWindow", "check_loopback", "server_processes", "DEFAULT_HOST",
           "START_TIMEOUT", "REQUEST_TIMEOUT", "SERVER_MARKER", "BRIDGE_MODULE")
_PUBLIC = {**{n: "exopin.viewer.scene" for n in _SCENE}, **{n: "exopin.viewer.static" for n in _STATIC},
           **{n: "exopin.viewer.server" for n in _SERVER}, "ViewerError": "exopin.exceptions"}

__all__ = sorted(_PUBLIC)


__getattr__, __dir__ = exports(__name__, _PUBLIC, globals())
