import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def trowel_cli():
    """The Rust CLI, built by scripts/test.sh (or cargo build --release -p trowel-sim)."""
    default = next((p for p in (ROOT / "target" / d / "trowel" for d in ("ci", "release")) if p.exists()), ROOT / "target" / "release" / "trowel")
    path = pathlib.Path(os.environ.get("TROWEL_BIN", default))
    if not path.exists():
        subprocess.run(["cargo", "build", "--profile", "ci", "-q", "-p", "trowel-sim"], cwd=ROOT, check=True)
        path = ROOT / "target" / "ci" / "trowel"
    return str(path)
