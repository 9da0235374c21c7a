"""Type stubs of the biped extension module (PyO3). Arrays are numpy float64, SI units."""

from os import PathLike
from typing import Any, Callable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
NDArray = npt.NDArray[np.float64]
StrPath = Union[str, "PathLike[str]"]

__version__: str
COORD_NAMES: Tuple[str, ...]
JOINT_NAMES: Tuple[str, ...]

class Robot:
    """A validated robot description and its planar 9-DOF dynamics model (immutable)."""

    @staticmethod
    def default() -> "Robot":
        """The embedded default robot (fixtures/robot.json: 1.28 m, 60 kg)."""
    @staticmethod
    def load(path: StrPath) -> "Robot":
        """Loads and validates a robot JSON file (the CLI's --robot rules and messages)."""
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "Robot":
        """Validates a robot dict (fields of fixtures/robot.json); ValueError names a bad field."""
    def to_dict(self) -> dict:
        """The description as a dict."""
    @property
    def name(self) -> str: ...
    @property
    def total_mass_kg(self) -> float: ...
    @property
    def gravity_mps2(self) -> float: ...
    @property
    def standing_hip_height_m(self) -> float: ...
    @property
    def leg_chain(self) -> "Chain":
        """The left leg as a DH chain (corrected Table 2.1, metres)."""
    def standing_configuration(self, ground_m: float = 0.0) -> NDArray:
        """q (9,) standing straight with the spheres just touching the ground at ground_m."""
    def urdf(self) -> str:
        """The planar model as URDF text (same as `cargo xtask export-urdf`)."""

class Chain:
    """A serial DH chain of revolute joints (immutable)."""

    @staticmethod
    def load(path: StrPath) -> "Chain":
        """Loads and validates a DH chain file (e.g. fixtures/report_chain.json)."""
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "Chain": ...
    def to_dict(self) -> dict: ...
    @property
    def dof(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def limits(self) -> NDArray:
        """(dof, 2) joint ranges [min, max], rad."""
    @property
    def length_unit(self) -> str: ...

class WalkResult:
    """A finished walk."""

    @property
    def summary(self) -> dict:
        """mode, pso, fell, fall_time_s, distance_m, mean_speed_mps, rms_deg, final_gains, …"""
    @property
    def series(self) -> dict[str, NDArray]:
        """time, q, q̇, references, torques (tau_*_Nm), residuals, gains, GRF, CoP: (rows,) each."""
    @property
    def gains(self) -> NDArray:
        """Every particle's 12 gains per iteration, (iterations, particles, 12)."""

def fk(chain: Chain, q: ArrayLike, *, check_limits: bool = False) -> NDArray:
    """End pose (4, 4) of the chain at q (dof,) rad (report eq. 2.4)."""

def fk_many(chain: Chain, Q: ArrayLike, *, check_limits: bool = False) -> NDArray:
    """End poses (n, 4, 4) for Q (n, dof); parallel, releases the GIL."""

def workspace(
    robot_or_chain: Union[Robot, Chain],
    samples: int,
    seed: int,
    *,
    voxel: Optional[float] = None,
    keep_points: bool = False,
) -> dict:
    """Monte Carlo workspace (eq. 2.6): min, max, voxel, occupied_voxels, volume[, points]."""

def mass_matrix(q: ArrayLike, robot: Optional[Robot] = None) -> NDArray:
    """D(q): (9, 9) for q (9,), (n, 9, 9) for q (n, 9)."""

def bias(
    q: ArrayLike, qd: Optional[ArrayLike] = None, robot: Optional[Robot] = None
) -> Tuple[NDArray, NDArray]:
    """(C(q, q̇) q̇, G(q)), each (9,) or (n, 9)."""

def forward_dynamics(
    q: ArrayLike,
    qd: Optional[ArrayLike] = None,
    tau: Optional[ArrayLike] = None,
    robot: Optional[Robot] = None,
) -> NDArray:
    """q̈ = D⁻¹(Q − C q̇ − G); tau: 6 joint torques or 9 generalised forces per state."""

def inverse_dynamics(
    q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, robot: Optional[Robot] = None
) -> NDArray:
    """Q = D q̈ + C q̇ + G, (9,) or (n, 9); parallel over a trajectory, releases the GIL."""

def contact_forces(
    q: ArrayLike,
    qd: Optional[ArrayLike] = None,
    robot: Optional[Robot] = None,
    *,
    params: Optional[Mapping[str, float]] = None,
    ground_height_m: float = 0.0,
    ground_slope_rad: float = 0.0,
) -> dict:
    """Hunt–Crossley forces of the four spheres (eq. 3.28–3.29): depth_m, normal_n, …, grf_n, cop_m, Q."""

def read_storage(path: StrPath) -> dict:
    """OpenSim .mot/.sto: {columns: {name: array}, header, kinds, time_label, origin}; angles in rad."""

def write_storage(
    path: StrPath,
    columns: Mapping[str, ArrayLike],
    *,
    time_label: str = "time",
    angles: Optional[Sequence[str]] = None,
    in_degrees: bool = True,
    decimals: Optional[int] = 8,
    header: Optional[Mapping[str, Any]] = None,
) -> None:
    """Writes an OpenSim Storage file (angles in rad, written in degrees when in_degrees)."""

def sizing(
    robot: Optional[Robot] = None,
    *,
    safety_factor: float = ...,
    motors: Optional[StrPath] = None,
    ankle_share: float = 0.5,
    sample_hz: float = 200.0,
    strides: int = 3,
) -> dict:
    """Motor sizing by inverse dynamics of the embedded gait: joints, choices, robot_motor, brackets, generalised (n, 9)."""

def sweep(spec: StrPath, *, shard: Optional[str] = None) -> list[dict]:
    """Runs a design sweep spec (docs/sweeps.md): one dict per variant (index, id, status, error, params, metrics), equal to the CLI's results.jsonl rows."""

def sweep_variants(spec: StrPath) -> list[dict]:
    """The variants of a sweep spec: index and parameter values."""

def walk(
    *,
    mode: str = "report",
    seconds: float = 10.0,
    seed: int = 1,
    robot: Optional[Robot] = None,
    pso: str = "online",
    update: str = "printed",
    derivative: str = "fd",
    window_ms: float = 2.0,
    advance_ms: float = 200.0,
    record_every: int = 10,
) -> WalkResult:
    """The walking simulation with online PSO-tuned PD gains (report ch. 4); mode in walk_modes()."""

def walk_modes() -> list[str]:
    """Names of the walk modes biped-sim offers."""

def minimize(
    f: Union[str, Callable[[NDArray], ArrayLike]],
    bounds: Optional[ArrayLike] = None,
    *,
    dim: Optional[int] = None,
    variant: str = "constriction",
    particles: Optional[int] = None,
    iters: Optional[int] = None,
    seed: int = 0,
    update: Optional[str] = None,
    target_cost: Optional[float] = None,
) -> dict:
    """Particle swarm: f(X (m, d)) -> m costs, or a built-in function name; bounds = (lo, hi).

    Returns best_x, best_cost, iterations, evaluations, nonfinite_costs, boundary_hits,
    restarts, stop_reason, history {best_cost, mean_cost, iteration_best_cost}.
    """

def test_function(name: str, X: ArrayLike) -> NDArray:
    """A built-in test function on every row of X (m, d), in parallel without the GIL."""

def pso_names() -> Tuple[list[str], list[str]]:
    """(test function names, swarm preset names)."""
