"""Reference runs of pyswarms 1.3 (GlobalBestPSO) for biped-pso's convergence claims.

Writes fixtures/pso/pyswarms_reference.json: final best costs over seeds for
(1) pyswarms' own acceptance test (2-D Rosenbrock on +-10, 100 particles, 1000 iterations,
    w 0.9, c1 0.3, c2 0.7),
(2) 10-D Rastrigin on +-5.12 with constriction constants (w 0.7298, c 1.49618), 100 particles,
    1000 iterations, positions clipped (bh_strategy "nearest"), 20 seeds,
(3) 12-D sphere on +-5.12 with the report's constants (w 1, c1 = c2 = 2, no velocity clamp,
    clip), 100 particles, 500 iterations, 20 seeds (standard update form: pyswarms has no
    printed form),
(4) the same 12-D sphere with constriction constants.
pyswarms draws its own random numbers (numpy's global RNG, seeded per run), so only the
distributions are comparable with ours, not single runs.

Usage: python tools/pso_pyswarms_reference.py  (in a venv with `pip install pyswarms`)
"""
import json
import logging
import os

import numpy as np
import pyswarms
from pyswarms.single import GlobalBestPSO
from pyswarms.utils.functions import single_obj as fx

logging.disable(logging.CRITICAL)


def run(f, dim, lo, hi, m, n, w, c1, c2, seed):
    np.random.seed(seed)
    bounds = (lo * np.ones(dim), hi * np.ones(dim))
    opt = GlobalBestPSO(m, dim, options={"w": w, "c1": c1, "c2": c2}, bounds=bounds,
                        bh_strategy="nearest")
    cost, pos = opt.optimize(f, n, verbose=False)
    return float(cost), [float(p) for p in pos]


def series(f, dim, lo, hi, m, n, w, c1, c2, seeds):
    out = [run(f, dim, lo, hi, m, n, w, c1, c2, s) for s in range(seeds)]
    costs = sorted(c for c, _ in out)
    return {
        "dim": dim, "bounds": [lo, hi], "particles": m, "iterations": n,
        "w": w, "c1": c1, "c2": c2, "seeds": seeds, "sorted_final_costs": costs,
        "median": float(np.median(costs)),
        "p95": costs[min(len(costs) - 1, int(0.95 * len(costs)))],
    }


def main():
    res = {
        "tool": f"pyswarms {pyswarms.__version__}, GlobalBestPSO, bh_strategy nearest",
        "acceptance_rosenbrock_2d": series(fx.rosenbrock, 2, -10.0, 10.0, 100, 1000, 0.9, 0.3, 0.7, 10),
        "rastrigin_10d_constriction": series(fx.rastrigin, 10, -5.12, 5.12, 100, 1000, 0.7298, 1.49618, 1.49618, 20),
        "sphere_12d_report_constants": series(fx.sphere, 12, -5.12, 5.12, 100, 500, 1.0, 2.0, 2.0, 20),
        "sphere_12d_constriction": series(fx.sphere, 12, -5.12, 5.12, 100, 500, 0.7298, 1.49618, 1.49618, 20),
    }
    path = os.path.join(os.path.dirname(__file__), "..", "fixtures", "pso", "pyswarms_reference.json")
    with open(path, "w") as fh:
        json.dump(res, fh, indent=1)
        fh.write("\n")
    for k, v in res.items():
        if isinstance(v, dict):
            print(k, "median", v["median"], "p95", v["p95"], "max", v["sorted_final_costs"][-1])


if __name__ == "__main__":
    main()
