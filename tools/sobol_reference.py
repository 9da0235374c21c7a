"""Reference points of the unscrambled Sobol sequence (scipy.stats.qmc.Sobol, Joe–Kuo
new-joe-kuo-6.21201 direction numbers) for crates/scenario's design test.

Run: python tools/sobol_reference.py > crates/scenario/tests/data/sobol_scipy.json
(needs scipy; made with scipy 1.17.1).
"""
import json

from scipy.stats import qmc

D, N = 12, 64
pts = qmc.Sobol(d=D, scramble=False).random(N)
print(json.dumps({"generator": "scipy.stats.qmc.Sobol(d=12, scramble=False).random(64)",
                  "dims": D, "points": pts.tolist()}))
