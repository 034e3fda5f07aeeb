"""The design explorer: one self-contained HTML page whose sliders change the actuators.

:mod:`~exopin.explorer.basis` computes, with Pinocchio's regressor, the per-unit-mass
torque basis of each precomputed link-length pair; :mod:`~exopin.explorer.page`
writes the page that evaluates every metric of eq. 18 from it in JavaScript.
"""

from exopin.explorer.basis import LENGTHS, ExplorerBasis, explorer_basis, explorer_metrics
from exopin.explorer.page import explore, explorer_html, write_explorer

__all__ = ["LENGTHS", "ExplorerBasis", "explorer_basis", "explorer_metrics", "explore", "explorer_html",
           "write_explorer"]
