"""The paper's study: figures as data, one plotter, the claims table and the report.

Entry point: :func:`reproduce`.
"""

from exopin.paper.claims import claims_table
from exopin.paper.figures import FIGURES, FigureSpec, all_figures, study_designs
from exopin.paper.reproduce import reproduce, sensitivity_masses, sensitivity_phase
from exopin.paper.study import FigureData, StudyConfig, compute_figure

__all__ = ["FIGURES", "FigureSpec", "FigureData", "StudyConfig", "all_figures", "claims_table",
           "compute_figure", "reproduce", "sensitivity_masses", "sensitivity_phase", "study_designs"]
