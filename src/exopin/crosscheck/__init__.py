"""Cross-checks of exopin's dynamics against other engines.

* :mod:`~exopin.crosscheck.compare`: the parts of eq. 3 from Pinocchio, their differences, one record;
* :mod:`~exopin.crosscheck.mujoco`: MuJoCo from exopin's MJCF or from the URDF + armature;
* :mod:`~exopin.crosscheck.drake`: Drake from the URDF with the root welded;
* :mod:`~exopin.crosscheck.freeswing`: the free swing in MuJoCo against exopin's integrator;
* :mod:`~exopin.crosscheck.engines`: ``exopin validate --engine mujoco|drake|all``;
* :mod:`~exopin.crosscheck.report`: the markdown.
"""
