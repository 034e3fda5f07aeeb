"""Analysis: the metrics of eq. 18, frequency sweeps, design maps and measured modes."""
