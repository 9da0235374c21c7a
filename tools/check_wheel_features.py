#!/usr/bin/env python3
"""Do the wheel's libraries resolve with the features of `cargo test --workspace`?

`.ci/run` builds the wheel (`maturin build`, the package `biped-py` alone) right after the
workspace's test build. Cargo resolves features per build: the test build turns on what the
workspace's dev-dependencies ask for (criterion, the tests), a build of `biped-py` alone only
what its own dependency graph asks for. Where a library's features differ, cargo compiles it
again, and every library above it, ours included (2 of CI's 12 minutes). crates/py/Cargo.toml
therefore names those features ("Feature alignment"). This script lists the libraries whose
features still differ (pyo3, pyo3-ffi, pyo3-build-config and biped-py itself differ by
`extension-module` on purpose: those are compiled for the wheel either way).

Usage (repository root): python3 tools/check_wheel_features.py [--strict]
Exit 0 when aligned (or without --strict); 1 with --strict when not; 2 when cargo fails.
"""
import subprocess
import sys

EXPECTED = {"biped-py", "pyo3", "pyo3-ffi", "pyo3-build-config"}


def features(args):
    out = subprocess.run(
        ["cargo", "tree", "-f", "{p}|{f}", "--prefix", "none", *args],
        check=True, capture_output=True, text=True).stdout
    found = {}
    for line in out.splitlines():
        if "|" not in line:
            continue
        pkg, feats = line.split("|", 1)
        pkg = pkg.replace(" (*)", "").strip()
        found.setdefault(pkg, set()).update(f for f in feats.split(",") if f and "(*)" not in f)
    return found


def main(argv):
    strict = "--strict" in argv
    try:
        ws = features(["--workspace", "-e", "normal,build,dev"])
        py = features(["-p", "biped-py", "--features", "extension-module", "-e", "normal,build"])
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"check_wheel_features: cargo tree failed: {e}", file=sys.stderr)
        return 2
    differ = []
    for pkg, feats in sorted(py.items()):
        if pkg in ws and ws[pkg] != feats and pkg.split(" v")[0] not in EXPECTED:
            differ.append(f"{pkg}: the test build has {sorted(ws[pkg] - feats)}, the wheel "
                          f"{sorted(feats - ws[pkg])}")
    if not differ:
        print("wheel features: aligned with the test build (only pyo3, numpy and biped-py compile)")
        return 0
    print("wheel features: not aligned; the wheel build recompiles these and every library above "
          "them (add the features to crates/py/Cargo.toml's feature alignment):")
    for d in differ:
        print("  " + d)
    return 1 if strict else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
