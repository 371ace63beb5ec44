/* The Fig. 9 press (F_d = 8 N into 2.5 mm of mortar, 1 kHz) driven through the C ABI.
 *
 * It exists to show, and to test, that the core drops into a C real-time loop as it is: the
 * controller and its state live in caller-allocated storage, each tick is one call, and the
 * axis plant (perfect velocity tracking, rate-form mortar dF = (a v + b) dp, Eq. 30) is written
 * here in C, mirroring trowel_fpc::axis::run_axis_press. scripts/test-firmware.sh compiles it
 * with `cc -Wall -Wextra -Werror -std=c11` against the staticlib and compares its output with
 * the Rust run of the same press (src/bin/fig9_reference.rs): they must agree bit for bit. */
#include <inttypes.h>
#include <stdio.h>
#include <string.h>

#include "trowel.h"

/* The IEEE-754 bits of x, so two programs can be compared exactly. */
static uint64_t bits(double x) {
  uint64_t u;
  memcpy(&u, &x, sizeof u);
  return u;
}

static int check(TrowelStatus s, const TrowelError *e, const char *what) {
  if (s != TROWEL_STATUS_OK) {
    fprintf(stderr, "error: %s: %s (%s = %g)\n", what, trowel_status_name(s), e->field, e->value);
    return 1;
  }
  return 0;
}

int main(void) {
  const double thickness = 2.5e-3, gap = 0.5e-3, clearance = 0.2e-3, max_time = 30.0;
  TrowelError err;
  TrowelPressConfig cfg;
  TrowelMortar mortar;
  TrowelLimits limits;
  TrowelTravel travel;
  TrowelReach reach;
  TrowelFeedforward ff;
  TrowelParams params;
  TrowelController ctrl;
  TrowelState state;

  trowel_press_config_paper(&cfg);
  cfg.f_d = 8.0;
  trowel_mortar_paper(&mortar);
  trowel_limits_paper(&limits);
  if (check(trowel_params_new(&cfg, &params, &err), &err, "params") ||
      check(trowel_controller_feedback(&params, &mortar, &ctrl, &err), &err, "controller") ||
      check(trowel_travel_from_contact(2.3e-3, gap, &travel, &err), &err, "travel") ||
      check(trowel_reachability(&mortar, &limits, &travel, &reach, &err), &err, "reach") ||
      check(trowel_feedforward(&mortar, &limits, &travel, cfg.f_d, &ff, &err), &err, "ff") ||
      trowel_controller_initial_state(&ctrl, &state) != TROWEL_STATUS_OK) {
    return 1;
  }

  /* The axis press from rest: the brick follows x_ref exactly; the mortar sees x - x_contact. */
  const double x_contact = cfg.x_d - (thickness - gap);
  double x = x_contact - clearance, v = 0.0, f = 0.0, f_max = 0.0, p_prev = 0.0;
  const uint32_t max_ticks = (uint32_t)(max_time / cfg.dt);
  uint32_t ticks = 0;
  TrowelOutput out;
  while (ticks < max_ticks) {
    const TrowelMeasurement m = {.x = x, .f_c = f, .dt = cfg.dt};
    if (trowel_controller_step(&ctrl, &state, &m, &out) != TROWEL_STATUS_OK) {
      fprintf(stderr, "error: step refused its arguments\n");
      return 1;
    }
    x = out.x_ref;
    v = out.v_ref;
    /* Rate-form plant (trowel_mortar::plant::Rate), dF/dp at the midpoint. */
    const double p = x - x_contact > 0.0 ? x - x_contact : 0.0;
    if (p <= 0.0) {
      f = 0.0;
    } else {
      const double df = (mortar.a * v + mortar.b) * (p - p_prev);
      f = f + df > 0.0 ? f + df : 0.0;
    }
    p_prev = p;
    ticks += 1;
    if (f > f_max) {
      f_max = f;
    }
    if ((out.stage == TROWEL_STAGE_DONE || out.stage == TROWEL_STAGE_SAFE_STOP) && v == 0.0) {
      break;
    }
  }
  TrowelVerdict verdict;
  if (trowel_controller_verdict(&ctrl, &state, &verdict) != TROWEL_STATUS_OK) {
    fprintf(stderr, "error: verdict refused its arguments\n");
    return 1;
  }
  const double position_error = x - cfg.x_d;
  printf("reach_low_n %.17g 0x%016" PRIx64 "\n", reach.low, bits(reach.low));
  printf("reach_high_n %.17g 0x%016" PRIx64 "\n", reach.high, bits(reach.high));
  printf("feedforward_v_s_m_s %.17g 0x%016" PRIx64 "\n", ff.v_s, bits(ff.v_s));
  printf("f_max_n %.17g 0x%016" PRIx64 "\n", f_max, bits(f_max));
  printf("position_error_m %.17g 0x%016" PRIx64 "\n", position_error, bits(position_error));
  printf("ticks %" PRIu32 "\n", ticks);
  printf("stage %s\n", out.stage == TROWEL_STAGE_DONE ? "done" : "not-done");
  printf("unreachable %s\n", verdict.unreachable ? "yes" : "no");
  return 0;
}
