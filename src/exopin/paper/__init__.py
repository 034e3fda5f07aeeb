"""The paper's study: figures as data, one plotter, the claims table and the report.

Entry point: :func:`reproduce`.
"""

from .claims import claims_table
from .figures import FIGURES, FigureSpec, all_figures, study_designs
from .reproduce import reproduce, sensitivity_masses, sensitivity_phase
from .study import FigureData, StudyConfig, compute_figure

__all__ = ["FIGURES", "FigureSpec", "FigureData", "StudyConfig", "all_figures", "claims_table",
           "compute_figure", "reproduce", "sensitivity_masses", "sensitivity_phase", "study_designs"]
