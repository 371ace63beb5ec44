"""The identification scripts and the paper reproduction run end to end on reduced sizes."""

import pathlib
import subprocess
import sys

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


@pytest.mark.parametrize("script, args", [
    ("identify_mortar.py", ["--samples", "300"]),
    ("identify_robot.py", ["--iterations", "10"]),
    ("reproduce_paper.py", ["--runs", "3"]),
    ("robustness_sweep.py", ["--runs", "2", "--plant", "axis"]),
])
def test_example_runs(script, args, tmp_path):
    out = subprocess.run([sys.executable, str(EXAMPLES / script), *args, "--out", str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip(), "the script printed nothing"
    produced = list(tmp_path.iterdir())
    assert produced, "the script wrote no files"
