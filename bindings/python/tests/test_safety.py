"""The safety guarantees through the Python binding, as a new user would try them: a fault on the
first tick holds still, a one-tick encoder glitch is reported and held, and a dead, saturated,
unzeroed or lost load cell ends in its named fault, for every strategy."""

import math

import pytest

import trowel

METHODS = ["constant", "feedforward", "feedback", "adaptive"]
# The paper's nominal press: 2.3 mm of mortar, 0.5 mm gap, starting 0.2 mm above contact.
X_START = -(2.3e-3 - 0.5e-3) - 0.2e-3
X_CONTACT = -(2.3e-3 - 0.5e-3)


@pytest.mark.parametrize("method", METHODS)
def test_a_fault_on_the_first_tick_holds_still(method):
    c = trowel.PressController(method, 8.0)
    out = c.step(-2e-3, 0.0, 0.0)  # a zero period while the loop's clock settles
    assert out["stage"] == "safe_stop" and out["fault_kind"] == "bad_dt"
    assert out["x_ref"] == -2e-3 and out["v_ref"] == 0.0
    c = trowel.PressController(method, 8.0)
    out = c.step(math.nan, 0.0, 1e-3)  # one bad encoder read
    assert out["stage"] == "safe_stop" and out["fault_kind"] == "non_finite_x"
    assert out["x_ref"] == pytest.approx(X_START, abs=1e-15) and out["v_ref"] == 0.0
    for _ in range(5):  # and it stays there, whatever comes next
        out = c.step(-1.0e-3, 0.0, 1e-3)
        assert out["x_ref"] == pytest.approx(X_START, abs=1e-15) and out["v_ref"] == 0.0


@pytest.mark.parametrize("method", METHODS)
def test_a_one_tick_encoder_glitch_is_reported_and_held(method):
    c = trowel.PressController(method, 8.0, plant="axis")
    x, x_ref, v_ref = X_START, X_START, 0.0
    for _ in range(100):  # perfect tracking: the reading is the last reference
        out = c.step(x, 0.0, 1e-3)
        x = out["x_ref"]
    x_ref, v_ref = out["x_ref"], out["v_ref"]
    glitch = c.step(x + 1e-3, 0.0, 1e-3)
    assert glitch["fault_kind"] == "tracking_error" and glitch["stage"] == "safe_stop"
    # Held where the brick was: one tick's braking at A_m from the last command, no jump.
    assert abs(glitch["x_ref"] - x_ref) <= 8e-3 * 1e-3 + 0.5 * 0.1 * 1e-6
    after = c.step(x - 1e-3, 0.0, 1e-3)
    assert after["fault_kind"] == "tracking_error"
    assert abs(after["x_ref"] - glitch["x_ref"]) <= v_ref * 1e-3 + 1e-12
    assert after["v_ref"] <= glitch["v_ref"] <= v_ref


def _press(method, read, **scenario):
    """A press 0.4 mm above first contact on mortar of about 3.4 N/mm, tracked perfectly, with
    the load cell reading `read(true force)`; returns the last output."""
    c = trowel.PressController(method, 8.0, plant="axis", **scenario)
    x = X_CONTACT - 0.4e-3
    for _ in range(40_000):
        f = 3.4e3 * max(0.0, x - X_CONTACT)
        out = c.step(x, read(f), 1e-3)
        x = out["x_ref"]
        if out["stage"] in ("done", "safe_stop") and out["v_ref"] == 0.0:
            return out
    raise AssertionError("the press did not end")


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize(
    "read, scenario, fault",
    [
        (lambda f: 0.0, {}, "no_contact"),  # unplugged, a broken cable
        (lambda f: min(f, 4.0), {"sensor_range_n": 4.0}, "sensor_saturated"),
        (lambda f: f - 5.0, {}, "bad_zero"),  # not zeroed
        (lambda f: f if f < 3.4e3 * 0.3e-3 else 0.0, {}, "force_lost"),  # dies after 0.3 mm
    ],
    ids=["stuck_at_0", "saturates_at_4_n", "offset_minus_5_n", "dies_after_contact"],
)
def test_a_faulty_load_cell_ends_in_its_named_fault(method, read, scenario, fault):
    out = _press(method, read, **scenario)
    assert out["stage"] == "safe_stop" and out["fault_kind"] == fault, out
    assert out["v_ref"] == 0.0 and out["x_ref"] <= 0.0


def test_a_campaign_on_a_dead_cell_counts_every_press_as_faulted():
    result = trowel.campaign(["feedback", "adaptive"], [8.0], 2, config="dead_cell")
    for cell in result["cells"]:
        assert cell["faults"] == cell["runs"] == 2


# Property tests through the binding (hypothesis; the 10^5-case runs of the same properties are
# crates/fpc/tests/load_cell.rs).
from hypothesis import given, settings, strategies as st  # noqa: E402


@settings(max_examples=40, deadline=None)
@given(
    method=st.sampled_from(METHODS),
    readings=st.lists(st.floats(-0.28, 0.45), min_size=1, max_size=50),
    thickness=st.floats(2.0e-3, 3.0e-3),
)
def test_a_cell_that_never_passes_activation_ends_in_no_contact(method, readings, thickness):
    c = trowel.PressController(method, 8.0, plant="axis")
    x_contact = -(thickness - 0.5e-3)
    x = x_contact - 0.2e-3
    for k in range(40_000):
        # At rest (the first 60 ms) the reading stays within the zero tolerance, 0.32 N.
        f = readings[k % len(readings)]
        out = c.step(x, min(f, 0.28) if k < 60 else f, 1e-3)
        x = out["x_ref"]
        if out["stage"] in ("done", "safe_stop") and out["v_ref"] == 0.0:
            break
    assert out["stage"] == "safe_stop" and out["fault_kind"] == "no_contact", out


@settings(max_examples=40, deadline=None)
@given(
    method=st.sampled_from(METHODS),
    range_n=st.floats(3.7, 5.5),
    stiffness=st.floats(1.0, 2.0),
)
def test_a_cell_saturating_below_the_force_ends_in_sensor_saturated(method, range_n, stiffness):
    c = trowel.PressController(method, 8.0, plant="axis", sensor_range_n=range_n)
    x = X_CONTACT - 0.2e-3
    for _ in range(40_000):
        f = 3.555e3 * stiffness * max(0.0, x - X_CONTACT)
        out = c.step(x, min(f, range_n), 1e-3)
        x = out["x_ref"]
        if out["stage"] in ("done", "safe_stop") and out["v_ref"] == 0.0:
            break
    assert out["stage"] == "safe_stop" and out["fault_kind"] == "sensor_saturated", out
