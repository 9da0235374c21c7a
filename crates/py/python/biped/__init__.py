"""biped: design tools for a bipedal humanoid, from Python.

The same Rust code as ``cargo xtask`` (the crates biped-model, -kin, -dyn, -contact, -gait,
-sizing, -sim, -pso, -scenario), compiled with PyO3. Every function is named after the Rust function
it calls; arrays are numpy float64; SI units (m, kg, s, rad, N, N·m).

    >>> import biped, numpy as np
    >>> robot = biped.Robot.default()
    >>> T = biped.fk(robot.leg_chain, np.zeros(7))          # 4 x 4 end pose (eq. 2.4)
    >>> D = biped.mass_matrix(robot.standing_configuration(), robot=robot)   # 9 x 9

Bad input (wrong shape, non-finite value, complex array, negative count or seed, unknown
option, invalid robot field) raises ValueError naming the argument, with the message the CLI
prints for the library's checks; a missing file raises FileNotFoundError naming the argument
and the path; None where an array is required, TypeError. See docs/python.md.
"""

from ._biped import (  # noqa: F401
    Chain,
    Controller,
    Plant,
    Robot,
    WalkResult,
    __version__,
    bias,
    contact_forces,
    fk,
    fk_many,
    forward_dynamics,
    inverse_dynamics,
    mass_matrix,
    minimize,
    pso_names,
    read_storage,
    sizing,
    sweep,
    sweep_variants,
    test_function,
    walk,
    walk_modes,
    workspace,
    write_storage,
)

#: Generalised coordinates in the report's order (eq. 3.1).
COORD_NAMES = ("x_UB", "y_UB", "q_UB", "q_rh", "q_rk", "q_ra", "q_lh", "q_lk", "q_la")
#: The six driven joints in the report's order.
JOINT_NAMES = ("hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l")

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
