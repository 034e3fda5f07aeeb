"""Real gait: children's normative gait at five speeds (Schwartz 2008), recorded gait, and
the torques an exoskeleton sees along a stride.

* :mod:`exopin.gait.normative`: the shipped data (``normative_gait``, ``gait_speeds``, ``gait_events``);
* :mod:`exopin.gait.stride`: the stride period (Hof scaling, stride time, cadence);
* :mod:`exopin.gait.fourier`: periodic Fourier fits of the cycle samples;
* :mod:`exopin.gait.trajectory`: a stride as a harmonic trajectory (``normative_trajectory``);
* :mod:`exopin.gait.recorded`: CSV and C3D recordings (``read_gait``).
"""

from exopin.gait.fourier import DEFAULT_HARMONICS, FourierFit, fit_fourier
from exopin.gait.normative import (CITATION, JOINTS, MOMENT_SIGN, SPEEDS, Curve, NormativeGait, gait_events,
                                   gait_speeds, normative_gait)
from exopin.gait.recorded import RecordedGait, Stride, read_gait, read_gait_c3d, read_gait_csv
from exopin.gait.stride import StridePeriod, hof_stride_period, leg_length, stride_period
from exopin.gait.trajectory import GaitTrajectory, derivative_peaks, fit_stride, normative_trajectory

__all__ = ["CITATION", "Curve", "DEFAULT_HARMONICS", "FourierFit", "GaitTrajectory", "JOINTS", "MOMENT_SIGN",
           "NormativeGait", "RecordedGait", "SPEEDS", "Stride", "StridePeriod", "derivative_peaks", "fit_fourier",
           "fit_stride", "gait_events", "gait_speeds", "hof_stride_period", "leg_length", "normative_gait",
           "normative_trajectory", "read_gait", "read_gait_c3d", "read_gait_csv", "stride_period"]
