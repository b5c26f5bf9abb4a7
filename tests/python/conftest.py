"""Shared fixtures of the Python package's tests: the checkout, the build's CLI, the shared
QP problems, and running the CLI the way a user does (its exit code, its one-line error)."""
import os
import pathlib
import subprocess

import pytest

import pinnpc
from pinnpc import _paths

ROOT = pathlib.Path(_paths.SOURCE_DIR)
DATA = pathlib.Path(__file__).resolve().parent / "data"
SHARED = pathlib.Path(os.environ.get("PINNPC_SHARED_DIR", ROOT.parent / "shared"))


def run_cli(*args, check=True):
    """Runs the build's pinnpc with args from the checkout's root: (returncode, stdout, stderr)."""
    p = subprocess.run([_paths.CLI, *map(str, args)], cwd=ROOT, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"pinnpc {' '.join(map(str, args))} failed ({p.returncode}): {p.stderr}")
    return p.returncode, p.stdout, p.stderr


@pytest.fixture(autouse=True)
def _at_root(monkeypatch):
    """Every test runs from the checkout's root (scenario paths as in the README)."""
    monkeypatch.chdir(ROOT)


@pytest.fixture
def shared():
    if not (SHARED / "qp-problems").is_dir():
        pytest.skip(f"no {SHARED}/qp-problems")
    return SHARED / "qp-problems"
