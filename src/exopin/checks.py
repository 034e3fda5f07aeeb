"""The one validator of numbers and choices: one-line errors naming the parameter and the range."""

from __future__ import annotations

import math

from exopin.exceptions import ParameterError


def check_number(value, *, param: str, unit: str, low: float, high: float, low_open: bool = True,
                 error: type[Exception] = ParameterError) -> float:
    """``value`` as a float in ``(low, high]`` (``[low, high]`` with ``low_open=False``), else ``error``."""
    lo = "(" if low_open else "["
    accepted = f"a finite number in {lo}{low:g}, {high:g}] {unit}".rstrip()
    if isinstance(value, bool):
        raise error(f"{param}: must be {accepted}, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise error(f"{param}: must be {accepted}, got {value!r}") from None
    ok = math.isfinite(x) and x <= high and (x > low if low_open else x >= low)
    if not ok:
        raise error(f"{param}: must be {accepted}, got {value!r}")
    return x
