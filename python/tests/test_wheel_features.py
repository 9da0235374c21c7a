"""tools/check_wheel_features.py: `.ci/run` fails when the wheel's libraries would resolve
other features than the workspace's test build (and so be compiled twice)."""

import importlib.util
import os

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
_spec = importlib.util.spec_from_file_location(
    "check_wheel_features", os.path.join(ROOT, "tools", "check_wheel_features.py"))
cwf = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cwf)


def fake(ws, py):
    return lambda args: ws if "--workspace" in args else py


def test_a_library_with_fewer_features_fails_strict_and_is_named(monkeypatch, capsys):
    ws = {"either v1.19.0": {"std", "use_std"}, "pyo3 v0.30.1": set()}
    py = {"either v1.19.0": set(), "pyo3 v0.30.1": {"extension-module"}}
    monkeypatch.setattr(cwf, "features", fake(ws, py))
    assert cwf.main(["--strict"]) == 1
    out = capsys.readouterr().out
    assert "either v1.19.0" in out and "use_std" in out
    # pyo3 differs by extension-module on purpose: not listed.
    assert "pyo3" not in out.split("alignment):", 1)[1]
    # Without --strict: a report, exit 0.
    assert cwf.main([]) == 0


def test_aligned_features_pass(monkeypatch, capsys):
    same = {"serde v1.0.230": {"alloc", "std"}, "pyo3 v0.30.1": set()}
    py = {"serde v1.0.230": {"alloc", "std"}, "pyo3 v0.30.1": {"extension-module"}}
    monkeypatch.setattr(cwf, "features", fake(same, py))
    assert cwf.main(["--strict"]) == 0
    assert "aligned" in capsys.readouterr().out


def test_the_repository_is_aligned():
    # The committed manifests themselves (cargo tree reads Cargo.lock; no network).
    assert cwf.main(["--strict"]) == 0
