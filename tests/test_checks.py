"""The one validator of numbers (exopin.checks.check_number) and the design's use of it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from exopin.checks import check_number
from exopin.exceptions import DesignError, DesignTypeError, ParameterError, ParameterTypeError, SimulationError
from exopin.leg import design


@pytest.mark.parametrize("value", [None, "2", True, [1.0], np.array([1.0, 2.0])])
def test_a_value_that_is_not_a_number_is_the_errors_type_error(value):
    with pytest.raises(ParameterTypeError, match=r"^jobs: must be a finite number in \[1, 8\] processes, got "):
        check_number(value, param="jobs", unit="processes", low=1, high=8, low_open=False)
    with pytest.raises(SimulationError) as caught:  # no registered type error: a TypeError made for it
        check_number(value, param="rtol", unit="", low=0, high=1, error=SimulationError)
    assert isinstance(caught.value, TypeError)


@pytest.mark.parametrize("value, low_open, ok", [(0.0, True, False), (0.0, False, True), (2.0, True, True),
                                                 (2.0000001, True, False), (math.nan, False, False),
                                                 (math.inf, False, False), (np.float32(1.5), True, True), (1, True, True)])
def test_the_range_and_its_open_end(value, low_open, ok):
    if ok:
        assert check_number(value, param="x", unit="m", low=0, high=2, low_open=low_open) == float(value)
    else:
        with pytest.raises(ParameterError, match=r"^x: must be a finite number in [\[(]0, 2\] m, got "):
            check_number(value, param="x", unit="m", low=0, high=2, low_open=low_open)


def test_the_design_check_reads_decimal_text_and_raises_design_errors():
    assert design.check_number("0.5", param="thigh", unit="m", high=2) == 0.5
    assert design.check_number(0.0, param="je", unit="kg m^2", high=2, allow_zero=True) == 0.0
    with pytest.raises(DesignError, match=r"^je: must be a finite number in \(0, 2\] kg m\^2, got 0\.0$"):
        design.check_number(0.0, param="je", unit="kg m^2", high=2)
    with pytest.raises(DesignError, match=r"a plain number, SI units"):
        design.check_number("0.5 m", param="thigh", unit="m", high=2)
    with pytest.raises(DesignTypeError, match=r"^mass: must be a finite number in \(0, 5\] kg, got None$"):
        design.check_number(None, param="mass", unit="kg", high=5)
