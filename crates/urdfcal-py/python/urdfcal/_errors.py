"""The exceptions of urdfcal: one base class, one subclass per kind of failure.

Every exception carries the message the ``urdfcal`` command prints after ``error:``
(``.message``) and, where the fix is known, its ``hint:`` line (``.hint``); ``str(e)``
is the message followed by ``hint: ...`` on its own line.
"""

from typing import Optional


class Error(Exception):
    """Base class of every urdfcal error (the command line's exit codes 1, 2 and 3)."""

    def __init__(self, message: str, hint: Optional[str] = None) -> None:
        super().__init__(message)
        #: What went wrong, naming the file, line, joint, column or option.
        self.message = message
        #: How to fix it, when that is known (else None).
        self.hint = hint

    def __str__(self) -> str:
        if self.hint:
            return f"{self.message}\nhint: {self.hint}"
        return self.message


class UrdfError(Error):
    """A URDF that cannot be read or patched (the file, line and element are named)."""


class ChainError(UrdfError):
    """A chain that cannot be built: unknown base or tip link, no path, a floating joint."""


class DataError(Error):
    """A measurement file or array that cannot be used (missing column, bad cell, ...)."""


class OptionError(Error, ValueError):
    """An option value that is not allowed (an unknown method, a negative sigma, ...)."""


class CalibrationError(Error):
    """The calibration cannot run on this input (too few poses, nothing to estimate, ...)."""


class UnusableFitError(CalibrationError):
    """The fit ran but is not usable (the command line's exit code 3).

    ``.causes`` lists the likely causes, most likely first; ``force=True`` returns the
    calibration anyway.
    """

    def __init__(self, message: str, hint: Optional[str] = None, causes=()) -> None:
        super().__init__(message, hint)
        #: The likely causes, most likely first.
        self.causes = list(causes)


class SimulationError(Error):
    """A simulation that cannot be set up (a chain that is not the paper's Baxter arm, ...)."""


class InternalError(Error):
    """A numerical failure inside urdfcal (the command line's exit code 1): a bug to report."""


__all__ = [
    "Error",
    "UrdfError",
    "ChainError",
    "DataError",
    "OptionError",
    "CalibrationError",
    "UnusableFitError",
    "SimulationError",
    "InternalError",
]
