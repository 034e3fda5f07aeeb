"""Small C3D files written from scratch with ezc3d, for the tests (nothing is downloaded)."""

from __future__ import annotations

import numpy as np


def write_c3d(path, t_rate: float, angles: dict[str, np.ndarray], events=(), first_frame: int = 0,
              extra_points: tuple[str, ...] = ()) -> None:
    """Write a C3D with Plug-in-Gait style angle points (X = sagittal) and events.

    ``angles``: label -> (n,) degrees (the X component; Y, Z are zero). ``events``: tuples
    (label, context, time [s]).
    """
    import ezc3d

    labels = list(angles) + list(extra_points)
    n = len(next(iter(angles.values()))) if angles else 100
    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [t_rate]
    c["parameters"]["POINT"]["LABELS"]["value"] = tuple(labels)
    pts = np.zeros((4, len(labels), n))
    pts[3] = 1.0
    for i, lab in enumerate(angles):
        pts[0, i] = angles[lab]
    c["data"]["points"] = pts
    if events:
        c.add_parameter("EVENT", "USED", [len(events)])
        c.add_parameter("EVENT", "LABELS", [e[0] for e in events])
        c.add_parameter("EVENT", "CONTEXTS", [e[1] for e in events])
        times = np.array([[0.0] * len(events), [e[2] for e in events]])
        c.add_parameter("EVENT", "TIMES", times)
    if first_frame:
        c["header"]["points"]["first_frame"] = first_frame
    c.write(str(path))
