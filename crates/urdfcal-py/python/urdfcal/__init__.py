"""urdfcal: kinematic calibration of serial robot arms described by ROS URDF files.

Python bindings of the Rust library (the ``urdfcal`` command line does the same
things). Arrays are numpy ``float64``; units are SI (metres, radians).

>>> import urdfcal
>>> robot = urdfcal.Robot.baxter()
>>> chain = robot.chain()                      # base -> left_hand_link
>>> chain.fk([[0.0] * chain.dof]).shape
(1, 3)

Errors are subclasses of :class:`urdfcal.Error` carrying the command line's message
(``.message``) and hint (``.hint``).
"""

from ._errors import (
    CalibrationError,
    ChainError,
    DataError,
    Error,
    InternalError,
    OptionError,
    SimulationError,
    UnusableFitError,
    UrdfError,
)
from ._urdfcal import (
    Calibration,
    Chain,
    Robot,
    __version__,
    calibrate,
    calibrate_files,
    compare,
    plan,
    simulate,
    study,
    torques,
)

__all__ = [
    "Robot",
    "Chain",
    "Calibration",
    "calibrate",
    "calibrate_files",
    "simulate",
    "compare",
    "plan",
    "torques",
    "study",
    "Error",
    "UrdfError",
    "ChainError",
    "DataError",
    "OptionError",
    "CalibrationError",
    "UnusableFitError",
    "SimulationError",
    "InternalError",
    "__version__",
]
