"""The Python API against the paper, the Rust CLI, and its own promises (pickling, errors)."""

import errno
import json
import os
import pathlib
import pickle
import signal
import subprocess
import threading
import typing
import _thread

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import trowel
from trowel.types import IdentificationMethod

PAPER_A, PAPER_B = 3.05e5, 3.25e3
SCENARIOS = pathlib.Path(__file__).resolve().parents[3] / "scenarios"


def cli(trowel_cli, *args):
    out = subprocess.run([trowel_cli, *args, "--json"], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def test_reachability_is_the_papers_and_the_clis(trowel_cli):
    low, high = trowel.reachability()
    assert (round(low, 2), round(high, 2)) == (5.96, 9.73)
    ref = cli(trowel_cli, "reach", "--thickness-mm", "2.5")
    low, high = trowel.reachability(thickness=2.5e-3)
    assert low == ref["f_low_n"] and high == ref["f_high_n"]


def test_feedforward_equals_the_cli(trowel_cli):
    ref = cli(trowel_cli, "feedforward", "--force-n", "7.5")
    p = trowel.feedforward(7.5)
    assert p.v_s * 1e3 == pytest.approx(ref["v_s_mm_s"], rel=1e-12)
    assert p.duration == pytest.approx(ref["duration_s"], rel=1e-12)
    assert p.f_hat == pytest.approx(7.5, rel=1e-9)
    pos, vel, _ = trowel.sample_profile(p, [0.0, p.duration])
    assert pos[-1] == pytest.approx(1.8e-3, abs=1e-12) and vel[-1] == 0.0


def test_simulated_press_equals_the_cli(trowel_cli):
    ref = cli(trowel_cli, "press", "--method", "feedforward", "--force-n", "8", "--brick-thickness-mm", "2.6", "--plant", "axis")
    res = trowel.simulate_press("feedforward", 8.0, 2.6e-3, plant="axis")
    # The same press from a scenario file, as the CLI's --config reads it.
    again = trowel.simulate_press("feedforward", 8.0, 2.6e-3, config=str(SCENARIOS / "paper.toml"), plant="axis")
    assert again["summary"]["f_max_n"] == pytest.approx(res["summary"]["f_max_n"], rel=1e-12)
    # Same inputs up to the last ulp of the mm -> m conversion: numbers equal to 1e-12.
    assert res["summary"].keys() == ref.keys()
    for k, x in ref.items():
        if isinstance(x, float):
            assert res["summary"][k] == pytest.approx(x, rel=1e-12, abs=1e-12), k
        else:
            assert res["summary"][k] == x, k
    assert res["t"].shape == res["f_true"].shape and res["f_true"].max() == pytest.approx(ref["f_max_n"])


def test_force_is_eq_28_and_broadcasts():
    m = trowel.IdentifiedMortar.paper()
    assert (m.a, m.b) == (PAPER_A, PAPER_B)
    p = np.linspace(0, 2e-3, 5)[:, None]
    v = np.array([1e-3, 4e-3])[None, :]
    f = trowel.force(m, p, v)
    assert f.shape == (5, 2)
    np.testing.assert_allclose(f, (PAPER_A * v + PAPER_B) * p, rtol=1e-15)
    assert isinstance(trowel.force(m, 1e-3, 1e-3), float)


@settings(max_examples=200, deadline=None)
@given(arrays(np.float64, st.integers(1, 50), elements=st.floats(0, 5e-3)), arrays(np.float64, st.integers(1, 1), elements=st.floats(0, 1e-2)))
def test_vectorised_force_matches_the_formula(p, v):
    m = trowel.IdentifiedMortar(2.0e5, 4.0e3)
    np.testing.assert_allclose(trowel.force(m, p, v), np.where(p > 0, (2.0e5 * v + 4.0e3) * p, 0.0), rtol=1e-14)


def test_fit_mortar_recovers_known_parameters():
    rng = np.random.default_rng(3)
    p, v = [], []
    for vel in np.arange(1, 6) * 1e-3:
        pp = np.linspace(1e-5, 1.8e-3, 400)
        p.append(pp)
        v.append(np.full_like(pp, vel))
    p, v = np.concatenate(p), np.concatenate(v)
    f = (PAPER_A * v + PAPER_B) * p + rng.normal(0, 0.05, p.size)
    fit = trowel.fit_mortar(p, v, f)
    assert fit.a == pytest.approx(PAPER_A, rel=0.01) and fit.b == pytest.approx(PAPER_B, rel=0.01)
    assert 0.99 < fit.r2 <= 1.0
    assert isinstance(fit.model(), trowel.IdentifiedMortar)


def test_rls_tracks_the_model():
    rls = trowel.MortarRls(0.0, 0.0, 1e12, 1e8, 1.0)
    m = trowel.IdentifiedMortar.paper()
    for k in range(2000):
        vel, pen = (1 + k % 5) * 1e-3, (k % 97) * 2e-5
        rls.update(pen, vel, trowel.force(m, pen, vel))
    assert rls.a == pytest.approx(PAPER_A, rel=1e-3) and rls.b == pytest.approx(PAPER_B, rel=1e-3)


def test_controller_steps_like_the_fig9_press():
    # A rate-form axis plant in Python (dF = (a v + b) dp, Eq. 30) around the Rust controller.
    c = trowel.PressController("feedback", 8.0)
    x_contact, x, f, peak = -1.8e-3, -2.0e-3, 0.0, 0.0
    for _ in range(5000):
        out = c.step(x, f, 1e-3)
        x_new = out["x_ref"]
        if x_new > x_contact:
            f += (PAPER_A * out["v_ref"] + PAPER_B) * (x_new - max(x, x_contact))
        x = x_new
        peak = max(peak, f)
        if out["stage"] == "done":
            break
    assert out["stage"] == "done" and abs(x) < 1e-9
    assert peak == pytest.approx(8.0, rel=0.01)


def _axis_press(controller, ticks, x=-2.0e-3, f=0.0, stiffness=1.0):
    """Steps `controller` on a Python rate-form axis plant (Eq. 30) for `ticks` ticks, its
    mortar the paper's times `stiffness`."""
    x_contact, outs = -1.8e-3, []
    for _ in range(ticks):
        out = controller.step(x, f, 1e-3)
        x_new = out["x_ref"]
        if x_new > x_contact:
            f += stiffness * (PAPER_A * out["v_ref"] + PAPER_B) * (x_new - max(x, x_contact))
        x = x_new
        outs.append(out)
    return outs, x, f


def test_pickles_continue_the_running_press_and_estimate():
    c = trowel.PressController("feedback", 8.0, plant="axis")
    _, x, f = _axis_press(c, 600)
    assert c.stage in ("case1", "case2")
    copy = pickle.loads(pickle.dumps(c))
    assert copy.stage == c.stage and copy.method == "feedback"
    # Both continue identically: the copy carries the state, not a fresh press.
    assert _axis_press(c, 300, x, f)[0] == _axis_press(copy, 300, x, f)[0]
    rls = trowel.MortarRls(0.0, 0.0, 1e12, 1e8, 0.99)
    for k in range(50):
        rls.update(k * 1e-5, 2e-3, trowel.force(trowel.IdentifiedMortar.paper(), k * 1e-5, 2e-3))
    back = pickle.loads(pickle.dumps(rls))
    assert (back.a, back.b, back.covariance) == (rls.a, rls.b, rls.covariance)
    assert back.update(3e-4, 1e-3, 1.0) == rls.update(3e-4, 1e-3, 1.0)


def test_the_adaptive_verdict_after_the_press_corrects_its_activation_report():
    # A mortar 40 % softer than the controller's prior: 5 N is below the prior's range at
    # 2.3 mm (5.96-9.73 N, Sec. 3.4.2) but inside the plant's (about 3.6-5.8 N).
    soft = trowel.IdentifiedMortar(0.6 * PAPER_A, 0.6 * PAPER_B)
    plant_range = trowel.reachability(mortar=soft)
    assert plant_range[0] < 5.0 < plant_range[1]
    c = trowel.PressController("adaptive", 5.0, plant="axis")
    outs, _, f = _axis_press(c, 4000, stiffness=0.6)
    reported = [o["unreachable"] for o in outs if o["unreachable"] is not None]
    assert len(reported) == 1 and reported[0][0] > 5.0
    assert c.stage == "done" and abs(f - 5.0) < 0.1
    assert c.verdict is None
    # Feedback has no better judgement after the press: its verdict is its activation report.
    fb = trowel.PressController("feedback", 5.0, plant="axis")
    outs, _, _ = _axis_press(fb, 4000, stiffness=0.6)
    assert fb.verdict == next(o["unreachable"] for o in outs if o["unreachable"] is not None)


def test_the_cells_calibration_runs_once_and_travels_with_the_controller():
    relaxing = dict(plant="axis", plant_mortar="relaxing", relaxation_time_s=5.0, relaxation_equilibrium=0.6)
    cal = trowel.calibrate_cell(**relaxing)
    # The hold test sees the plant's own 5 s relaxation through the load cell alone.
    assert abs(cal["relaxation"]["tau"] - 5.0) < 0.5
    assert trowel.calibrate_cell(plant="axis")["relaxation"] is None
    given = trowel.simulate_press("adaptive", 8.0, calibration=cal, **relaxing)["summary"]
    assert trowel.simulate_press("adaptive", 8.0, **relaxing)["summary"] == given
    # A controller told of no relaxation presses differently: the calibration is used.
    blind = trowel.simulate_press("adaptive", 8.0, calibration={"relaxation": None}, **relaxing)["summary"]
    assert blind["f_max_n"] != given["f_max_n"]
    c = trowel.PressController("adaptive", 8.0, calibration=cal, **relaxing)
    _, x, f = _axis_press(c, 600)
    copy = pickle.loads(pickle.dumps(c))
    assert _axis_press(c, 300, x, f)[0] == _axis_press(copy, 300, x, f)[0]
    with pytest.raises(trowel.TrowelError, match="calibration: .*calibrate_cell"):
        trowel.PressController("adaptive", 8.0, calibration={"relaxation": {"tau": "soon"}})


def test_the_loading_test_finds_a_stiffening_mortar_and_the_controller_uses_it():
    stiff = dict(plant="axis", plant_mortar="hunt_crossley", hunt_crossley_exponent=1.4)
    cal = trowel.calibrate_cell(**stiff)
    # F ∝ p^1.4 seen through the load cell alone, with the contact unknown to the fit.
    assert abs(cal["loading"]["exponent"] - 1.4) < 0.03
    assert abs(trowel.calibrate_cell(plant="axis")["loading"]["exponent"] - 1.0) < 0.03
    given = trowel.simulate_press("adaptive", 8.0, calibration=cal, **stiff)["summary"]
    blind = trowel.simulate_press("adaptive", 8.0, calibration={"relaxation": None}, **stiff)["summary"]
    # Told nothing of the stiffening, the press predicts too little of the rise and overshoots.
    assert abs(given["f_max_n"] - 8.0) < abs(blind["f_max_n"] - 8.0)


def test_a_flat_scenario_file_still_reads_with_a_deprecation_warning(tmp_path):
    flat = tmp_path / "flat.toml"
    flat.write_text("plant = 'axis'\nsensor_rate_hz = 100.0\n")
    sectioned = tmp_path / "sectioned.toml"
    sectioned.write_text("[run]\nplant = 'axis'\n[sensor]\nrate_hz = 100.0\n")
    with pytest.warns(DeprecationWarning, match=r"sensor_rate_hz → \[sensor\] rate_hz"):
        old = trowel.simulate_press("feedback", 8.0, config=str(flat))["summary"]
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        new = trowel.simulate_press("feedback", 8.0, config=str(sectioned))["summary"]
        # Keywords: flat names, as ever, or section.key.
        by_keywords = trowel.simulate_press("feedback", 8.0, plant="axis", **{"sensor.rate_hz": 100.0})["summary"]
    assert old == new == by_keywords


def test_everything_pickles():
    objs = [trowel.IdentifiedMortar(1e5, 2e3), trowel.HuntCrossleyMortar(3e3, 300.0, 1.5), trowel.feedforward(8.0), trowel.Robot.arm(), trowel.PressController("feedforward", 7.0), trowel.MortarRls(1.0, 2.0, 1.0, 1.0)]
    for o in objs:
        back = pickle.loads(pickle.dumps(o))
        assert type(back) is type(o)
    assert pickle.loads(pickle.dumps(objs[0])).a == 1e5
    assert pickle.loads(pickle.dumps(objs[2])).v_s == objs[2].v_s
    r = pickle.loads(pickle.dumps(objs[3]))
    np.testing.assert_array_equal(r.rnea(np.zeros(6), np.zeros(6), np.zeros(6)), objs[3].rnea(np.zeros(6), np.zeros(6), np.zeros(6)))


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: trowel.feedforward(10.0), "outside the reachable range"),
        (lambda: trowel.reachability(thickness=-1e-3), "thickness"),
        (lambda: trowel.reachability(gap=3e-3), "thickness - gap"),
        (lambda: trowel.IdentifiedMortar(-1.0, 3.0), "`a` must be >= 0"),
        (lambda: trowel.Robot.arm().rnea(np.zeros(5), np.zeros(6), np.zeros(6)), "length 5, expected 6"),
        (lambda: trowel.Robot.arm().rnea([np.nan] * 6, np.zeros(6), np.zeros(6)), "NaN"),
        (lambda: trowel.fit_mortar([1e-3, 2e-3], [1e-3], [1.0, 2.0]), "same length"),
        (lambda: trowel.fit_mortar([1e-3, np.nan], [1e-3, 2e-3], [1.0, 2.0]), "not finite"),
        (lambda: trowel.simulate_press("sideways"), "unknown method"),
        (lambda: trowel.simulate_press("feedback", 8.0, 2.5e-3, thickness_mm=-1), "thickness_mm"),
        (lambda: trowel.simulate_press("feedback", 8.0, 1e308), "plausible range"),
        (lambda: trowel.simulate_press("feedback", 8.0, 2.5e-3, colour=3), "unknown scenario key `colour`"),
        (lambda: trowel.simulate_press("feedback", 8.0, 2.5e-3, sensor_rate_hz="fast"), "invalid type"),
        (lambda: trowel.campaign(["feedback"], [8.0], 0), "runs"),
        (lambda: trowel.Robot.arm().q_from(["joint_1"], [0.0]), "not among the names"),
    ],
)
def test_bad_input_raises_value_error_with_the_reason(call, message):
    with pytest.raises(ValueError, match=message):
        call()
    assert issubclass(trowel.TrowelError, ValueError)


def test_missing_files_raise_os_errors_and_no_answer_raises_a_runtime_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="nonexistent.urdf"):
        trowel.Robot.from_urdf("/nonexistent.urdf")
    with pytest.raises(FileNotFoundError, match="nope.toml") as missing:
        trowel.simulate_press(config="/nonexistent/nope.toml")
    assert missing.value.errno == errno.ENOENT and missing.value.filename == "/nonexistent/nope.toml"
    # The kind comes from the OS error, not the message: a directory is not a scenario file.
    with pytest.raises(IsADirectoryError) as directory:
        trowel.simulate_press(config=str(tmp_path))
    assert directory.value.errno == errno.EISDIR
    if os.geteuid() != 0:  # root reads anything
        locked = tmp_path / "locked.toml"
        locked.write_text("plant = 'axis'\n")
        locked.chmod(0)
        with pytest.raises(PermissionError):
            trowel.simulate_press(config=str(locked))
    far = np.eye(4)
    far[:3, 3] = [3.0, 0.0, 0.5]
    with pytest.raises(trowel.ConvergenceError, match="inverse kinematics did not converge") as e:
        trowel.Robot.arm().inverse_kinematics(far)
    assert isinstance(e.value, RuntimeError) and not isinstance(e.value, ValueError)


def test_inverse_kinematics_reaches_a_forward_kinematics_pose():
    r = trowel.Robot.arm()
    q = np.array([0.2, 0.6, 1.3, -0.1, 0.8, 0.3])
    target = r.forward_kinematics(q, "brick_centre")
    sol = r.inverse_kinematics(target, "brick_centre", q0=q + 0.05)
    np.testing.assert_allclose(r.forward_kinematics(sol, "brick_centre"), target, atol=1e-9)


def test_q_from_maps_a_named_joint_state_onto_model_order():
    r = trowel.Robot.arm()
    names = list(reversed(r.joint_names)) + ["finger_left"]
    values = np.arange(len(names), dtype=float)
    q = r.q_from(names, values)
    for name, value in zip(names, values):
        if name in r.joint_names:
            assert q[r.joint_names.index(name)] == value


def test_robot_dynamics_agree_with_each_other():
    r = trowel.Robot.arm()
    rng = np.random.default_rng(1)
    q, v, a = rng.uniform(-1, 1, (3, 6))
    tau = r.rnea(q, v, a)
    np.testing.assert_allclose(r.aba(q, v, tau), a, atol=1e-8)
    m = r.crba(q)
    np.testing.assert_allclose(m, m.T, atol=1e-12)
    w = r.joint_torque_regressor(q, v, a)
    assert w.shape == (6, 72)
    assert r.frame_jacobian(q, "brick_centre").shape == (6, 6)
    h = r.forward_kinematics(np.zeros(6), "gripper_tip")
    assert h[2, 3] == pytest.approx(0.947) and h[3, 3] == 1.0


def test_a_progress_callbacks_exception_and_ctrl_c_stop_a_campaign():
    class Stop(Exception):
        pass

    def fail(done, total):
        raise Stop(f"{done} of {total}")

    with pytest.raises(Stop):
        trowel.campaign(["feedback"], [8.0], runs=100_000, progress=fail, plant="axis")
    # Ctrl-C arrives as SIGINT on the main thread while the campaign runs. A shell that starts
    # the suite in the background hands it SIGINT ignored, and then Python installs no handler
    # and interrupt_main does nothing: install Python's own for the test.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            # About 50 s of work, so the interrupt at 0.5 s always lands inside it.
            trowel.campaign(["feedback"], [8.0], runs=20_000, plant="axis")
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)


def test_campaign_returns_the_table_and_reports_progress():
    seen = []
    res = trowel.campaign(["adaptive", "constant"], [8.0], runs=4, progress=lambda d, t: seen.append((d, t)), plant="axis")
    assert res["scenario"] == "twin"
    cells = {c["method"]: c for c in res["cells"]}
    # Every brick counts: each cell's statistics are numpy's over all of its presses.
    for method, cell in cells.items():
        f = np.array([p["summary"]["f_max_n"] for p in res["presses"] if p["summary"]["method"] == method])
        assert cell["runs"] == len(f) == 4
        assert cell["f_max_mean_n"] == pytest.approx(f.mean(), rel=1e-12)
        assert cell["f_max_std_n"] == pytest.approx(f.std(ddof=1), rel=1e-9)
        assert cell["bias_pct"] == pytest.approx(abs(f.mean() - 8.0) / 8.0 * 100, rel=1e-9, abs=1e-12)
        assert cell["mae_pct"] == pytest.approx(np.abs(f - 8.0).mean() / 8.0 * 100, rel=1e-9)
        assert cell["unreach"] == sum(p["summary"]["unreachable"] is not None for p in res["presses"]
                                      if p["summary"]["method"] == method)
    # Aiming at F_d beats ignoring it: the regulator errs less than the constant press.
    assert cells["adaptive"]["mae_pct"] < cells["constant"]["mae_pct"]
    assert seen[-1] == (8, 8) and len(res["presses"]) == 8


def test_bond_strength_is_the_papers_anchor_and_grows_with_force():
    # Sec. 3.5: 0.124 MPa at the 1 mm/s presses' 8.1333 N; a positive correlation (Fig. 15).
    at_ref = trowel.bond_strength(8.1333, 0.0)
    assert at_ref["tau_s_mean_mpa"] == pytest.approx(0.124)
    assert trowel.bond_strength(9.0, 0.0)["tau_s_mean_mpa"] > at_ref["tau_s_mean_mpa"]
    # A spread adds to the scatter in quadrature: k² σ_F² + σ_ε².
    m = at_ref["model"]
    wide = trowel.bond_strength(8.1333, 1.5)["tau_s_std_mpa"]
    assert wide == pytest.approx(np.hypot(m["slope_mpa_per_n"] * 1.5, m["scatter_mpa"]), rel=1e-12)


def test_calibrate_recovers_a_thickness_from_cells():
    # Cells measured on a known plant (mean thickness 2.8 mm) with another seed; the fit starts
    # at 2.5 mm and must land within three of its standard errors.
    truth = dict(config="paper_experiment", plant="axis", thickness_distribution="normal", thickness_min_mm=1.5,
                 thickness_max_mm=4.2, thickness_std_mm=0.3)
    measured = trowel.campaign(["constant", "feedforward"], [8.0], runs=30, seed=99, thickness_mean_mm=2.8, **truth)
    cells = [dict(method=c["method"], f_d_n=c["f_d_n"], mean_n=c["f_max_mean_n"], std_n=c["f_max_std_n"], n=30)
             for c in measured["cells"]]
    report = trowel.calibrate(cells, ["thickness.mean_mm"], runs=30, thickness_mean_mm=2.5, **truth)
    (key,) = report["keys"]
    assert abs(key["value"] - 2.8) <= 3 * key["se"] and key["se"] < 0.1
    assert "thickness" in report["scenario_toml"] and len(report["residuals"]) == 4
    with pytest.raises(trowel.TrowelError, match="thicc"):
        trowel.calibrate(cells, ["thickness.thicc_mm"], **truth)


def test_identification_methods_are_the_rust_names():
    robot = trowel.Robot.arm()
    z = np.zeros((2, robot.nv))
    with pytest.raises(ValueError, match="unknown identification method `ridge`") as e:
        robot.identify(z, z, z, z, method="ridge")
    # The message lists what the Rust enum accepts, which must be what the Literal promises.
    known = str(e.value).split("(known: ")[1].rstrip(")").split(", ")
    assert sorted(known) == sorted(typing.get_args(IdentificationMethod))


def test_identification_both_ways():
    robot = trowel.Robot.arm()
    traj = robot.excitation_trajectory(iterations=5, rate_hz=50.0)
    pi = robot.parameters()
    # Torques by another algorithm than the regressor the fit uses: Newton-Euler (RNEA) plus
    # each joint's Coulomb and viscous friction, f_c sign(v) + f_v v, with the model's own
    # coefficients (the last 2 nv entries of π, per joint: Coulomb, then viscous).
    f_c, f_v = pi[-2 * robot.nv::2], pi[-2 * robot.nv + 1::2]
    tau = np.array([robot.rnea(q, v, a) + f_c * np.sign(v) + f_v * v for q, v, a in zip(traj["q"], traj["v"], traj["a"])])
    ls = robot.identify(traj["q"], traj["v"], traj["a"], tau)
    # Noise-free torques: the base parameters reproduce them exactly.
    np.testing.assert_allclose(robot.predict(traj["q"], traj["v"], traj["a"], ls), tau, atol=1e-8)
    # Lists and integer arrays are array-likes too.
    assert robot.rnea([0, 0, 0, 0, 0, 0], np.zeros(6, dtype=int), [0.0] * 6).shape == (6,)
    if not trowel.HAS_SDP:
        with pytest.raises(ValueError, match="sdp"):
            robot.identify(traj["q"], traj["v"], traj["a"], tau, method="physically_consistent")
        return
    pc = robot.identify(traj["q"], traj["v"], traj["a"], tau, method="physically_consistent", prior=pi * 1.2)
    for i in range(robot.nv):
        p = pc["pi"][10 * i: 10 * i + 10]
        m, h = p[0], p[1:4]
        i_o = np.array([[p[4], p[5], p[7]], [p[5], p[6], p[8]], [p[7], p[8], p[9]]])
        j = np.zeros((4, 4))
        j[:3, :3] = 0.5 * np.trace(i_o) * np.eye(3) - i_o
        j[:3, 3] = j[3, :3] = h
        j[3, 3] = m
        assert m > 0 and np.linalg.eigvalsh(j).min() >= -1e-7 * np.abs(np.linalg.eigvalsh(j)).max()
    np.testing.assert_allclose(robot.predict(traj["q"], traj["v"], traj["a"], pc), tau, atol=0.05)
