"""Exception hierarchy of exopin.

The whole hierarchy lives here. Every error that a user can cause by bad input
is an :class:`ExopinError` (and a ``ValueError``/``OSError`` where that fits, so
``except ValueError`` still works); the CLI prints its message as one line and
exits with status 1.
"""

from __future__ import annotations


class ExopinError(Exception):
    """Base class of every error exopin raises on purpose."""


class DesignError(ExopinError, ValueError):
    """A design parameter is outside its accepted range."""


class DesignTypeError(DesignError, TypeError):
    """A design parameter is of the wrong type (a text where a number belongs)."""


class FrictionError(DesignError):
    """A gear ratio is outside the validity domain of the friction law."""


class URDFError(ExopinError, ValueError):
    """A URDF cannot be read, is unsafe, or lacks what is needed."""


class TrajectoryError(ExopinError, ValueError):
    """A trajectory or its sampling is invalid."""


class OutputError(ExopinError, OSError):
    """An output path cannot be written."""


class CatalogError(ExopinError, ValueError):
    """An actuator catalog entry is invalid."""


class IdentificationError(ExopinError, ValueError):
    """A log cannot identify the requested parameters."""


class ParameterError(ExopinError, ValueError):
    """A function argument is of the wrong type or outside its accepted range."""


class ParameterTypeError(ParameterError, TypeError):
    """A function argument is of the wrong type (both a ``ValueError`` and a ``TypeError``)."""


class SimulationError(ExopinError, ValueError):
    """A free-swing parameter is out of range, or the integration failed."""


class ValidationError(ExopinError):
    """A cross-engine check cannot run (engine missing, model unsuitable)."""


class ViewerError(ExopinError):
    """The viewer cannot start, or its server does not answer."""


class GaitError(ExopinError, ValueError):
    """A gait record, speed class or gait option is invalid."""


class ExopinWarning(UserWarning):
    """A value is accepted but lies outside the range the paper uses."""


class NonFiniteError(ExopinError, ValueError):
    """A result is NaN or infinite: it is refused rather than written."""


class LimitError(ExopinError, ValueError):
    """The work or memory an input asks for is beyond a documented limit."""
