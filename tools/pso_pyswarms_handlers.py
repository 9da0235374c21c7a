"""pyswarms 1.3.0's deterministic boundary handlers on fixed cases, for
crates/pso/tests/handlers.rs (second source beside the hand-computed cases).

For each of nearest, reflective, periodic, intermediate and shrink: a swarm of particles
with previous positions `x0` (inside the box) and moved positions `x` (some outside), the
box lo = (0, -5, -1), hi = (10, 5, 3); the handler's output positions are written to
fixtures/pso/pyswarms_handlers.json. `random` is left out (it draws random numbers).
pyswarms' `BoundaryHandler` keeps the previous position in `.memory` (for intermediate
and shrink); it is set to x0 before the call, as GlobalBestPSO.optimize does.

Usage: target/venv-pso/bin/python tools/pso_pyswarms_handlers.py
"""
import json
import os

import numpy as np
import pyswarms
from pyswarms.backend.handlers import BoundaryHandler

LO = np.array([0.0, -5.0, -1.0])
HI = np.array([10.0, 5.0, 3.0])
X0 = np.array([
    [8.0, 0.0, 1.0],
    [2.0, 4.0, 2.5],
    [5.0, -4.0, 0.0],
    [9.5, 4.5, -0.5],
    [1.0, 1.0, 1.0],
])
X = np.array([
    [12.0, 1.0, 1.5],     # one coordinate above
    [-3.0, 7.5, 2.0],     # one below, one above
    [27.0, -16.0, 4.2],   # far out, several periods
    [10.0, 5.0, -1.0],    # exactly on the bounds (inside)
    [-10.0, 1.0, 8.0],    # exactly one range below lo (periodic edge case)
])


def main():
    out = {"tool": f"pyswarms {pyswarms.__version__}", "lo": LO.tolist(), "hi": HI.tolist(),
           "x0": X0.tolist(), "x": X.tolist(), "results": {}}
    for strategy in ["nearest", "reflective", "periodic", "intermediate", "shrink"]:
        bh = BoundaryHandler(strategy=strategy)
        bh.memory = X0.copy()
        out["results"][strategy] = bh(X.copy(), (LO, HI)).tolist()
    path = os.path.join(os.path.dirname(__file__), "..", "fixtures", "pso", "pyswarms_handlers.json")
    with open(path, "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")
    for k, v in out["results"].items():
        print(k, v)


if __name__ == "__main__":
    main()
