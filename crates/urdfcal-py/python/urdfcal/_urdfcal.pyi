"""Type stubs of the compiled module ``urdfcal._urdfcal`` (re-exported by ``urdfcal``)."""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, PathLike]
_Array = npt.ArrayLike
_F64 = npt.NDArray[np.float64]
_Vec3 = Tuple[float, float, float]

__version__: str

class Robot:
    """A robot description read from a URDF (expand xacro first)."""

    @staticmethod
    def from_file(path: _Path) -> "Robot":
        """Reads a URDF file. Raises UrdfError naming the file, line and element."""
    @staticmethod
    def from_string(xml: str, file_name: str = "<string>") -> "Robot":
        """Parses URDF text; file_name is the name used in messages."""
    @staticmethod
    def baxter() -> "Robot":
        """The embedded Baxter URDF (the command line's default robot)."""
    @property
    def name(self) -> str:
        """The URDF's robot name."""
    @property
    def file_name(self) -> str:
        """The file name used in messages."""
    @property
    def source(self) -> str:
        """The URDF text as read."""
    def root_links(self) -> List[str]:
        """Names of the links without a parent joint."""
    def chain(
        self, base: Optional[str] = None, tip: Optional[str] = None, tool: _Vec3 = (0.0, 0.0, 0.0)
    ) -> "Chain":
        """The serial chain base -> tip with the tool point (metres, tip frame).

        Defaults as on the command line; raises ChainError."""

class Chain:
    """A serial chain with a tool point: names, forward kinematics, Jacobians."""

    @property
    def joint_names(self) -> List[str]:
        """Movable joint names, base to tip: the column order of q."""
    @property
    def parameter_names(self) -> List[str]:
        """Names of the full parameter vector's slots (columns of position_jacobian)."""
    @property
    def dof(self) -> int:
        """Number of movable joints."""
    @property
    def base(self) -> str:
        """Base link name."""
    @property
    def tip(self) -> str:
        """Tip link name."""
    @property
    def tool(self) -> _Vec3:
        """The tool point in the tip link frame (metres)."""
    @property
    def nominal_parameters(self) -> _F64:
        """The nominal full parameter vector (parameter_names order)."""
    def info(self) -> Dict[str, Any]:
        """The chain as a dict: file, base, tip, dof, tool, joints, fixed joints."""
    def fk(self, q: _Array) -> _F64:
        """Tool positions: q (N, dof) -> (N, 3) metres in the base link frame."""
    def fk_frames(self, q: _Array) -> _F64:
        """Tool frames: q (N, dof) -> (N, 7): x, y, z, qx, qy, qz, qw (qw >= 0)."""
    def position_jacobian(self, q: _Array) -> _F64:
        """d(tool position)/d(parameters): q (N, dof) -> (N, 3, n_params)."""

class Calibration:
    """The result of a calibration: the estimate, the report, the corrected URDF."""

    @property
    def method(self) -> str:
        """The method that ran."""
    @property
    def parameters(self) -> Dict[str, Tuple[float, Optional[float]]]:
        """name -> (estimate, standard error or None), SI units."""
    @property
    def estimated(self) -> List[str]:
        """Names of the estimated parameters."""
    @property
    def parameter_vector(self) -> _F64:
        """The full parameter vector after the fit."""
    @property
    def report(self) -> Dict[str, Any]:
        """The JSON report (urdfcal calibrate --json) as a dict."""
    @property
    def report_json(self) -> str:
        """The JSON report as text."""
    @property
    def corrections(self) -> Dict[str, Any]:
        """{"origins": ...}: what urdfcal apply --corrections reads."""
    @property
    def usable(self) -> bool:
        """Whether the fit passed the usability verdict (False only with force=True)."""
    @property
    def notes(self) -> List[str]:
        """The notes and warnings the CLI prints on stderr."""
    @property
    def urdf(self) -> str:
        """The corrected URDF text (byte-exact patch of the input)."""
    def markdown(self) -> str:
        """A Markdown summary (calibrate --markdown)."""
    def xacro_properties(self) -> str:
        """The corrected origins as xacro properties (calibrate --xacro-properties)."""
    def yaml_properties(self) -> str:
        """The corrected origins as YAML (calibrate --yaml)."""
    def write_urdf(self, path: _Path) -> None:
        """Writes the corrected URDF to path (atomically)."""
    def predict(self, q: _Array) -> _F64:
        """Tool positions with the calibrated parameters: (N, dof) -> (N, 3)."""
    def errors(self, q: _Array, x: _Array) -> _F64:
        """|predict(q) - x| per pose (metres): (N,)."""

def calibrate(
    chain: Chain,
    q: _Array,
    x: _Array,
    sigma: Union[None, float, _Array] = None,
    method: Optional[str] = None,
    params: Union[None, str, Sequence[str]] = None,
    sweeps: Union[None, _Path, Dict[str, Any]] = None,
    validate: Optional[Tuple[_Array, _Array]] = None,
    force: bool = False,
    **options: Any,
) -> Calibration:
    """Calibrates chain from joint vectors q (N, dof) and measured points x (N, 3)."""

def calibrate_files(
    urdf: Optional[_Path] = None,
    poses: Optional[_Path] = None,
    sweeps: Optional[_Path] = None,
    validate: Optional[_Path] = None,
    base: Optional[str] = None,
    tip: Optional[str] = None,
    tool: _Vec3 = (0.0, 0.0, 0.0),
    method: Optional[str] = None,
    params: Union[None, str, Sequence[str]] = None,
    sigma: float = 1e-3,
    columns: Optional[str] = None,
    joint_map: Optional[str] = None,
    angles: str = "rad",
    units: str = "m",
    couple: Sequence[str] = (),
    out: Optional[_Path] = None,
    report: Optional[_Path] = None,
    force: bool = False,
    **options: Any,
) -> Calibration:
    """Calibrates from files as urdfcal calibrate does (same defaults, checks, report)."""

def simulate(
    scenario: str = "paper-table3",
    robot: Optional[Robot] = None,
    base: Optional[str] = None,
    tip: Optional[str] = None,
    tool: _Vec3 = (0.0, 0.0, 0.0),
    n_identify: int = 150,
    n_validate: int = 150,
    noise: float = 1e-3,
    tracker_noise: float = 2e-5,
    sweep_points: int = 60,
    sigma_pos: float = 2e-3,
    sigma_rot: float = 5e-3,
    seed: int = 0,
) -> Dict[str, Any]:
    """Simulates a robot and its measurements (urdfcal simulate)."""

def compare(
    chain: Chain,
    q: _Array,
    x: _Array,
    validate_q: _Array,
    validate_x: _Array,
    sigma: float = 1e-3,
    sweeps: Optional[_Path] = None,
    methods: str = "all",
) -> Dict[str, Any]:
    """Runs every method on one data set (urdfcal compare)."""

def plan(
    chain: Chain,
    poses: int = 40,
    candidates: int = 2000,
    params: Union[None, str, Sequence[str]] = None,
    margin: float = 0.0,
    seed: int = 0,
) -> _F64:
    """D-optimal joint vectors (urdfcal plan): (poses, dof)."""

def torques(
    chain: Chain,
    q: _Array,
    gravity: _Vec3 = (0.0, 0.0, -9.81),
    payload_mass: Optional[float] = None,
    payload_point: Optional[_Vec3] = None,
) -> _F64:
    """Gravity torques at every row of q (urdfcal torques): (N, dof)."""

def study(
    scenario: str = "paper-table3",
    robot: Optional[Robot] = None,
    base: Optional[str] = None,
    tip: Optional[str] = None,
    tool: _Vec3 = (0.0, 0.0, 0.0),
    trials: int = 100,
    n_identify: int = 150,
    n_validate: int = 150,
    noise: float = 1e-3,
    sigma_pos: float = 2e-3,
    sigma_rot: float = 5e-3,
    seed: int = 0,
) -> Dict[str, Any]:
    """Seeded simulation trials of every method, in parallel (urdfcal study): ``trials``
    (per trial its errors and estimation bounds) and ``rows`` (the CLI's table, the
    bounds' rows too)."""
