"""pyswarms 1.3.0 at its own settings, for biped-pso's `--variant pyswarms` (issue 12).

GlobalBestPSO, 40 particles, 1000 iterations, w = 0.7298, c1 = c2 = 1.49618, 10-D, every
other option pyswarms' default (bh_strategy "periodic", vh_strategy "unmodified", no
velocity clamp, initial velocities U(0, 1), ftol -inf), seeds 0-19 through numpy's global
RNG (np.random.seed(seed) before building the optimiser, as tools/pso_pyswarms_reference.py).

Functions (same formulas as crates/pso/src/functions.rs, written here in numpy because
pyswarms' own `ackley` refuses inputs outside +-32 and the issue's box is +-32.768):
Sphere +-5.12, Rosenbrock +-5, Rastrigin +-5.12, Ackley +-32.768.

Besides pyswarms' defaults ("default") it runs three ablations that switch pyswarms'
defaults to ours one at a time (a second method for the table in docs/pso.md):
"nearest" (bh_strategy "nearest" = our clip), "v0_zero" (initial velocities overwritten
with 0 before optimize, as biped-pso's constriction preset), and "nearest_v0_zero" (both:
pyswarms configured like our `constriction` preset).

Writes fixtures/pso/pyswarms_settings.json: per configuration and function the sorted final
best costs, median, lower and upper quartile (numpy's default linear interpolation, the
same rule as xtask's pso-bench --table), mean, min and max. "holdout": pyswarms' defaults
on Rastrigin over seeds 20-79, to check the ranking found on seeds 0-19 on other seeds.

Usage: target/venv-pso/bin/python tools/pso_pyswarms_settings.py
(venv: python3 -m venv target/venv-pso && target/venv-pso/bin/pip install pyswarms==1.3.0 numpy)
"""
import json
import logging
import os

import numpy as np
import pyswarms
from pyswarms.single import GlobalBestPSO

logging.disable(logging.CRITICAL)

DIM, PARTICLES, ITERS, SEEDS = 10, 40, 1000, 20
W, C1, C2 = 0.7298, 1.49618, 1.49618


def sphere(x):
    return (x ** 2).sum(axis=1)


def rosenbrock(x):
    return (100.0 * (x[:, 1:] - x[:, :-1] ** 2) ** 2 + (1.0 - x[:, :-1]) ** 2).sum(axis=1)


def rastrigin(x):
    d = x.shape[1]
    return 10.0 * d + (x ** 2 - 10.0 * np.cos(2.0 * np.pi * x)).sum(axis=1)


def ackley(x):
    d = x.shape[1]
    return (-20.0 * np.exp(-0.2 * np.sqrt((x ** 2).sum(axis=1) / d))
            - np.exp(np.cos(2.0 * np.pi * x).sum(axis=1) / d) + 20.0 + np.e)


FUNCTIONS = {
    "sphere": (sphere, 5.12),
    "rosenbrock": (rosenbrock, 5.0),
    "rastrigin": (rastrigin, 5.12),
    "ackley": (ackley, 32.768),
}

CONFIGS = {
    "default": {"bh": "periodic", "v0_zero": False},
    "nearest": {"bh": "nearest", "v0_zero": False},
    "v0_zero": {"bh": "periodic", "v0_zero": True},
    "nearest_v0_zero": {"bh": "nearest", "v0_zero": True},
}


def run(f, half, seed, bh, v0_zero):
    np.random.seed(seed)
    bounds = (-half * np.ones(DIM), half * np.ones(DIM))
    opt = GlobalBestPSO(PARTICLES, DIM, options={"w": W, "c1": C1, "c2": C2},
                        bounds=bounds, bh_strategy=bh)
    if v0_zero:
        opt.swarm.velocity = np.zeros_like(opt.swarm.velocity)
    cost, _ = opt.optimize(f, ITERS, verbose=False)
    return float(cost)


def summary(costs):
    c = np.array(sorted(costs))
    return {
        "sorted_final_costs": [float(v) for v in c],
        "median": float(np.median(c)),
        "q1": float(np.percentile(c, 25)),
        "q3": float(np.percentile(c, 75)),
        "mean": float(c.mean()),
        "min": float(c[0]),
        "max": float(c[-1]),
    }


def main():
    res = {
        "tool": f"pyswarms {pyswarms.__version__}, numpy {np.__version__}, GlobalBestPSO",
        "dim": DIM, "particles": PARTICLES, "iterations": ITERS, "seeds": list(range(SEEDS)),
        "w": W, "c1": C1, "c2": C2,
        "bounds": {k: [-v[1], v[1]] for k, v in FUNCTIONS.items()},
        "configs": {k: dict(v) for k, v in CONFIGS.items()},
        "results": {},
    }
    for cname, cfg in CONFIGS.items():
        res["results"][cname] = {}
        for fname, (f, half) in FUNCTIONS.items():
            costs = [run(f, half, s, cfg["bh"], cfg["v0_zero"]) for s in range(SEEDS)]
            s = summary(costs)
            res["results"][cname][fname] = s
            print(f"{cname:16s} {fname:10s} median {s['median']:.4g} "
                  f"[{s['q1']:.4g}, {s['q3']:.4g}] max {s['max']:.4g}", flush=True)
    f, half = FUNCTIONS["rastrigin"]
    costs = [run(f, half, s, "periodic", False) for s in range(20, 80)]
    res["holdout"] = {"seeds": [20, 80], "default": {"rastrigin": summary(costs)}}
    h = res["holdout"]["default"]["rastrigin"]
    print(f"holdout default rastrigin seeds 20-79 median {h['median']:.4g} [{h['q1']:.4g}, {h['q3']:.4g}]")
    path = os.path.join(os.path.dirname(__file__), "..", "fixtures", "pso", "pyswarms_settings.json")
    with open(path, "w") as fh:
        json.dump(res, fh, indent=1)
        fh.write("\n")


if __name__ == "__main__":
    main()
