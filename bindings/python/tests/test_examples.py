"""The identification scripts and the paper reproduction run end to end on reduced sizes, and
what they print holds: the paper's numbers, the noise the scripts inject, closed-form counts."""

import pathlib
import re
import subprocess
import sys

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def run(script, args, tmp_path):
    out = subprocess.run([sys.executable, str(EXAMPLES / script), *args, "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert list(tmp_path.iterdir()), "the script wrote no files"
    return out.stdout


def number(pattern, text):
    m = re.search(pattern, text)
    assert m, f"{pattern!r} not in:\n{text}"
    return float(m.group(1))


def test_identify_mortar_recovers_the_papers_law(tmp_path):
    out = run("identify_mortar.py", ["--samples", "300"], tmp_path)
    # The script presses the paper's mortar (Eq. 28) with a noisy load cell and refits it.
    assert number(r"a = ([\d.]+) N·s/mm²", out) == pytest.approx(0.305, rel=0.05)
    assert number(r"b = ([\d.]+) N/mm", out) == pytest.approx(3.25, rel=0.05)
    assert number(r"R² = ([\d.]+) %", out) > 99.0


def test_identify_robot_fits_down_to_the_injected_noise(tmp_path):
    out = run("identify_robot.py", ["--iterations", "10"], tmp_path)
    assert "standard parameters: 72, base parameters: 48" in out  # 10 per body × 6 + 2 friction × 6 joints
    measured = [float(x) for x in re.search(r"RMSE vs measured \(N·m\) \|(.*)\|", out).group(1).split("|")]
    true = [float(x) for x in re.search(r"RMSE vs true \(N·m\) \|(.*)\|", out).group(1).split("|")]
    # Residuals against measured torques are the injected noise, σ = 1 N·m on joints 1-3 and
    # σ/5 on the wrist, when the fit is right; against the true torques they are far smaller.
    for j, (m, t) in enumerate(zip(measured, true)):
        sigma = 1.0 if j < 3 else 0.2
        assert m == pytest.approx(sigma, rel=0.15), (j, m)
        assert t < 0.5 * sigma, (j, t)


def test_reproduce_paper_prints_the_papers_reach_and_fig9(tmp_path):
    out = run("reproduce_paper.py", ["--runs", "3"], tmp_path)
    assert "reachability: [5.96, 9.73] N" in out  # Eq. 7 at the paper's settings
    fig9a = re.findall(r"\| fig9a \| 8\.0 \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \|", out)
    assert [float(t) for t, _, _ in fig9a] == [2.3, 2.4, 2.5, 2.6, 2.7]
    for _, f_max, err in fig9a:
        assert float(f_max) == pytest.approx(8.0, rel=0.01) and float(err) < 1.0  # Fig. 9 (a)
    assert (tmp_path / "reproduction.md").read_text().count("| feedback |") == 4


def test_robustness_sweep_covers_its_grid(tmp_path):
    out = run("robustness_sweep.py", ["--runs", "2", "--plant", "axis"], tmp_path)
    rows = [line.split() for line in out.splitlines() if re.match(r"\s+\d+\s+[\d.]+\s+(feedback|adaptive)", line)]
    # 4 mismatch levels × 4 thicknesses × the two regulating methods.
    assert len(rows) == 32
    assert {r[2] for r in rows} == {"feedback", "adaptive"}
    assert all(0 <= int(r[5]) <= 2 for r in rows)  # out-of-reach bricks, of the two pressed


def test_the_readme_robustness_figures():
    # The README's figures of `robustness_sweep.py --runs 12 --plant axis`, recomputed with local
    # campaigns (a distributed campaign is the local one bit for bit, test_distributed.py).
    import trowel

    mae = {"feedback": [], "adaptive": []}
    std = {"feedback": [], "adaptive": []}
    for m in (0.0, 0.1, 0.2, 0.3):
        for t in (2.5, 2.75, 3.0, 3.25):
            res = trowel.campaign(["feedback", "adaptive"], [8.0], runs=12, config="realistic", plant="axis",
                                  mortar_mismatch=m, thickness_mean_mm=t)
            cells = {c["method"]: c for c in res["cells"]}
            for k in mae:
                mae[k].append(cells[k]["mae_pct"])
                std[k].append(cells[k]["f_max_std_n"])
            assert cells["adaptive"]["mae_pct"] < cells["feedback"]["mae_pct"], (m, t)
            if t == 2.5:
                assert cells["adaptive"]["unreach"] == 4, (m, t)
    # "3.0-11.0 % and 0.22-0.86 N; ... 0.6-6.3 % and 0.09-0.90 N", to the last digit given.
    assert round(min(mae["feedback"]), 1) == 3.0 and round(max(mae["feedback"]), 1) == 11.0
    assert round(min(std["feedback"]), 2) == 0.22 and round(max(std["feedback"]), 2) == 0.86
    assert round(min(mae["adaptive"]), 1) == 0.6 and round(max(mae["adaptive"]), 1) == 6.3
    assert round(min(std["adaptive"]), 2) == 0.09 and round(max(std["adaptive"]), 2) == 0.90
