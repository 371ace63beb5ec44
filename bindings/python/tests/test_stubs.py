"""The hand-written stubs say what the built extension exports, with its signatures: checked by
mypy's stubtest (run by scripts/test.sh as `python -m mypy.stubtest trowel._trowel`) and here
for what stubtest does not look at."""

import pathlib
import shutil
import subprocess
import sys

import pytest

import trowel
from trowel import _trowel


def test_stubtest_accepts_the_stubs(tmp_path):
    if shutil.which("mypy") is None and subprocess.run([sys.executable, "-c", "import mypy"]).returncode:
        pytest.skip("mypy is not installed")
    out = subprocess.run([sys.executable, "-m", "mypy.stubtest", "trowel._trowel"], capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stdout + out.stderr


def test_the_package_is_typed_and_documented():
    assert pathlib.Path(trowel.__file__).with_name("py.typed").exists()
    assert set(_trowel.__all__) <= set(dir(_trowel))
    for name in trowel.__all__:
        obj = getattr(trowel, name)
        if callable(obj) and not isinstance(obj, type):
            assert obj.__doc__ and obj.__doc__.strip(), name
