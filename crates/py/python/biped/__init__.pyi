"""Type stubs of the biped extension module (PyO3). Arrays are numpy float64, SI units.

Checked against the compiled module by `python -m mypy.stubtest biped` (.ci/run): every
name, parameter, default and class below must match the runtime.
"""

from os import PathLike
from typing import Any, Callable, Mapping, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

# Private aliases (not names of the module: stubtest checks public names only).
_ArrayLike = npt.ArrayLike
_NDArray = npt.NDArray[np.float64]
_StrPath = Union[str, "PathLike[str]"]

__all__ = [
    "COORD_NAMES",
    "JOINT_NAMES",
    "Chain",
    "Controller",
    "Plant",
    "Robot",
    "WalkResult",
    "bias",
    "contact_forces",
    "fk",
    "fk_many",
    "forward_dynamics",
    "inverse_dynamics",
    "mass_matrix",
    "minimize",
    "pso_names",
    "read_storage",
    "sizing",
    "sweep",
    "sweep_variants",
    "test_function",
    "walk",
    "walk_modes",
    "workspace",
    "write_storage",
]

__version__: str
COORD_NAMES: Tuple[str, ...]
JOINT_NAMES: Tuple[str, ...]

# The classes are PyO3 classes: not subclassable (final).

@final
class Robot:
    """A validated robot description and its planar 9-DOF dynamics model (immutable)."""

    @staticmethod
    def default() -> "Robot":
        """The embedded default robot (fixtures/robot.json: 1.28 m, 60 kg)."""
    @staticmethod
    def load(path: _StrPath) -> "Robot":
        """Loads and validates a robot JSON file (the CLI's --robot rules and messages)."""
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "Robot":
        """Validates a robot dict (fields of fixtures/robot.json); ValueError names a bad field."""
    def to_dict(self) -> dict[str, Any]:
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
    def standing_configuration(self, ground_m: float = 0.0) -> _NDArray:
        """q (9,) standing straight with the spheres just touching the ground at ground_m."""
    def urdf(self) -> str:
        """The planar model as URDF text (same as `cargo xtask export-urdf`)."""
    def mjcf(self) -> str:
        """The planar model as MuJoCo MJCF text (same as `cargo xtask export-mjcf`)."""

@final
class Chain:
    """A serial DH chain of revolute joints (immutable)."""

    @staticmethod
    def load(path: _StrPath) -> "Chain":
        """Loads and validates a DH chain file (e.g. fixtures/report_chain.json)."""
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "Chain": ...
    def to_dict(self) -> dict[str, Any]: ...
    @property
    def dof(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def limits(self) -> _NDArray:
        """(dof, 2) joint ranges [min, max], rad."""
    @property
    def length_unit(self) -> str: ...

@final
class Controller:
    """The sensor-only balance controller (issue 23): reset(sensors), then step(sensors) per
    cycle -> (6,) torques, N·m, held until the next call, every 1 / rate_hz s. A sensors
    dict: t, joint_q (6), joint_qd (6), imu_pitch, imu_pitch_rate, imu_acc (2), foot_force
    (2 x 2), foot_cop (2) (docs/python.md); a missing key, a wrong shape or a non-finite
    value is a ValueError naming the key."""

    def __new__(cls, robot: Optional[Robot] = None, params: Optional[_StrPath] = None) -> "Controller": ...
    @property
    def rate_hz(self) -> float:
        """Control cycles per second."""
    def reset(self, sensors: Mapping[str, Any]) -> None:
        """Starts a walk at this reading (the robot in the walker's start pose)."""
    def step(self, sensors: Mapping[str, Any]) -> _NDArray:
        """One cycle: the six torques (hip, knee, ankle right, then left), N·m."""
    def estimate(self) -> Tuple[_NDArray, _NDArray]:
        """The estimated q and q-dot (9 each, eq. 3.1) of the last cycle."""

@final
class Plant:
    """Our simulator seen through the controller's sensors: reset(), sensors() once per
    step, step(tau) for 0.1 ms; with Controller, the loop of walk(estimator="sensors")."""

    def __new__(
        cls,
        robot: Optional[Robot] = None,
        params: Optional[_StrPath] = None,
        noise_deg: float = 0.0,
        delay_ms: float = 0.0,
        seed: int = 1,
        joint_stops: bool = False,
    ) -> "Plant": ...
    def reset(self) -> None:
        """Back to the start pose, t = 0."""
    def sensors(self) -> dict[str, Any]:
        """The sensors at the current state."""
    def step(self, tau: _ArrayLike, push: Optional[Tuple[float, float]] = None) -> bool:
        """One 0.1 ms step with the torques (and a push (fx, fy) on the trunk COM, N);
        False once the robot fell."""
    @property
    def t(self) -> float:
        """Simulated time, s."""
    @property
    def distance_m(self) -> float:
        """Hip distance since the start, m."""
    def state(self) -> Tuple[_NDArray, _NDArray]:
        """The true q and q-dot (9 each)."""
    @property
    def fell(self) -> Optional[Tuple[float, str]]:
        """None, or (time, reason) of the fall."""

@final
class WalkResult:
    """A finished walk."""

    @property
    def summary(self) -> dict[str, Any]:
        """mode, pso, fell, fall_time_s, distance_m, mean_speed_mps, rms_deg, final_gains, …"""
    @property
    def series(self) -> dict[str, _NDArray]:
        """time, q, q̇, references, torques (tau_*_Nm), residuals, gains, GRF, CoP: (rows,) each."""
    @property
    def gains(self) -> _NDArray:
        """Every particle's 12 gains per iteration, (iterations, particles, 12)."""

def fk(chain: Chain, q: _ArrayLike, *, check_limits: bool = False) -> _NDArray:
    """End pose (4, 4) of the chain at q (dof,) rad (report eq. 2.4)."""

def fk_many(chain: Chain, Q: _ArrayLike, *, check_limits: bool = False) -> _NDArray:
    """End poses (n, 4, 4) for Q (n, dof); parallel, releases the GIL."""

def workspace(
    robot_or_chain: Union[Robot, Chain],
    samples: int,
    seed: int,
    *,
    voxel: Optional[float] = None,
    keep_points: bool = False,
) -> dict[str, Any]:
    """Monte Carlo workspace (eq. 2.6): min, max, voxel, occupied_voxels, volume[, points]."""

def mass_matrix(q: _ArrayLike, robot: Optional[Robot] = None) -> _NDArray:
    """D(q): (9, 9) for q (9,), (n, 9, 9) for q (n, 9)."""

def bias(
    q: _ArrayLike, qd: Optional[_ArrayLike] = None, robot: Optional[Robot] = None
) -> Tuple[_NDArray, _NDArray]:
    """(C(q, q̇) q̇, G(q)), each (9,) or (n, 9)."""

def forward_dynamics(
    q: _ArrayLike,
    qd: Optional[_ArrayLike] = None,
    tau: Optional[_ArrayLike] = None,
    robot: Optional[Robot] = None,
) -> _NDArray:
    """q̈ = D⁻¹(Q − C q̇ − G); tau: 6 joint torques or 9 generalised forces per state."""

def inverse_dynamics(
    q: _ArrayLike, qd: _ArrayLike, qdd: _ArrayLike, robot: Optional[Robot] = None
) -> _NDArray:
    """Q = D q̈ + C q̇ + G, (9,) or (n, 9); parallel over a trajectory, releases the GIL."""

def contact_forces(
    q: _ArrayLike,
    qd: Optional[_ArrayLike] = None,
    robot: Optional[Robot] = None,
    *,
    params: Optional[Mapping[str, float]] = None,
    ground_height_m: float = 0.0,
    ground_slope_rad: float = 0.0,
) -> dict[str, Any]:
    """Hunt–Crossley forces of the four spheres (eq. 3.28–3.29): depth_m, normal_n, …, grf_n, cop_m, Q."""

def read_storage(path: _StrPath) -> dict[str, Any]:
    """OpenSim .mot/.sto: {columns: {name: array}, header, kinds, time_label, origin}; angles in rad."""

def write_storage(
    path: _StrPath,
    columns: Mapping[str, _ArrayLike],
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
    motors: Optional[_StrPath] = None,
    ankle_share: float = ...,
    sample_hz: float = 200.0,
    strides: int = 3,
) -> dict[str, Any]:
    """Motor sizing by inverse dynamics of the embedded gait: joints, choices, robot_motor, brackets, generalised (n, 9).

    safety_factor and ankle_share default to biped-sizing's DEFAULT_SAFETY_FACTOR (1.4) and
    DEFAULT_ANKLE_SHARE (0.5).
    """

def sweep(spec: _StrPath, *, shard: Optional[str] = None) -> list[dict[str, Any]]:
    """Runs a design sweep spec (docs/sweeps.md): one dict per variant (index, id, status, error, params, metrics), equal to the CLI's results.jsonl rows."""

def sweep_variants(spec: _StrPath) -> list[dict[str, Any]]:
    """The variants of a sweep spec: index and parameter values."""

def walk(
    *,
    mode: Optional[str] = None,
    seconds: Optional[float] = None,
    seed: Optional[int] = None,
    robot: Optional[Union[Robot, _StrPath]] = None,
    pso: Optional[str] = None,
    update: Optional[str] = None,
    derivative: Optional[str] = None,
    window_ms: Optional[float] = None,
    advance_ms: Optional[float] = None,
    record_every: Optional[int] = None,
    params: Optional[_StrPath] = None,
    slope_deg: Optional[float] = None,
    request: Optional[Union[Mapping[str, Any], _StrPath]] = None,
    **fields: Any,
) -> WalkResult:
    """A walk (report ch. 4; mode in walk_modes()), by default the free walk.

    Every keyword is a field of the walk request (docs/walking.md); None means the request's
    default: mode "balanced" (the free robot walks on its own; "report" / "supported": the
    report's PD + PSO experiment), seconds 10.0, seed 1, record_every 10, params the
    committed set, slope_deg 0.0; pso ("online"), update ("printed"), derivative ("fd"),
    window_ms (2.0) and advance_ms (200.0) belong to the report's modes; params, slope_deg
    and **fields (noise_deg, torque_limit_nm, motor, whole_body_qp, push_test, ...) to the
    free walk; a field of the other mode is a ValueError naming it. robot: a Robot or a
    robot file; request: a dict (as `cargo xtask walk --print-request` writes) or the path
    of a request file, alone.
    """

def walk_modes() -> list[str]:
    """Names of the walk modes biped-sim offers."""

def minimize(
    f: Union[str, Callable[[_NDArray], _ArrayLike]],
    bounds: Optional[_ArrayLike] = None,
    *,
    dim: Optional[int] = None,
    variant: str = "constriction",
    particles: Optional[int] = None,
    iters: Optional[int] = None,
    seed: int = 0,
    update: Optional[str] = None,
    target_cost: Optional[float] = None,
) -> dict[str, Any]:
    """Particle swarm: f(X (m, d)) -> m costs, or a built-in function name; bounds = (lo, hi).

    Returns best_x, best_cost, iterations, evaluations, nonfinite_costs, boundary_hits,
    restarts, stop_reason, history {best_cost, mean_cost, iteration_best_cost}.
    """

def test_function(name: str, X: _ArrayLike) -> _NDArray:
    """A built-in test function on every row of X (m, d), in parallel without the GIL."""

def pso_names() -> Tuple[list[str], list[str]]:
    """(test function names, swarm preset names)."""
