"""Dynamics: trajectories, inverse dynamics (reference RNEA, regressor, parallel), linearisation, free swing."""
