"""Figures: one file per kind of figure; no backend is switched (callers keep theirs)."""
