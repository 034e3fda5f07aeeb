"""Actuators: the catalog, selection against a frequency band, and identification from logs."""
