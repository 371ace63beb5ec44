/* The safety guarantees through the C ABI, for each strategy it offers (constant, feedforward,
 * feedback, adaptive): a fault on the first tick holds still, a one-tick encoder glitch is reported and
 * held, and a dead, saturated, unzeroed or lost load cell ends in its named fault. The program
 * checks each guarantee itself (exit 1 on the first broken one) and prints every case's last
 * command and fault; scripts/test-firmware.sh compares that output byte for byte with the Rust
 * run of the same cases (src/bin/safety_reference.rs). */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "trowel.h"

static uint64_t bits(double x) {
  uint64_t u;
  memcpy(&u, &x, sizeof u);
  return u;
}

static const char *const NAMES[4] = {"constant", "feedforward", "feedback", "adaptive"};
static int failures = 0;

static void expect(int ok, const char *strategy, const char *what) {
  if (!ok) {
    fprintf(stderr, "FAILED: %s: %s\n", strategy, what);
    failures += 1;
  }
}

/* Builds strategy `which` on `cfg` into `ctrl` and its initial state. */
static int build(int which, const TrowelPressConfig *cfg, TrowelController *ctrl,
                 TrowelState *state) {
  TrowelError err;
  TrowelParams params;
  TrowelMortar mortar;
  trowel_mortar_paper(&mortar);
  if (trowel_params_new(cfg, &params, &err) != TROWEL_STATUS_OK) {
    fprintf(stderr, "params: %s\n", err.field);
    return 1;
  }
  TrowelStatus s;
  if (which == 0) {
    s = trowel_controller_constant(&params, cfg->v0, ctrl, &err);
  } else if (which == 1) {
    s = trowel_controller_feedforward(&params, &mortar, 2.3e-3, 0.5e-3, ctrl, &err);
  } else if (which == 2) {
    s = trowel_controller_feedback(&params, &mortar, ctrl, &err);
  } else {
    TrowelAdaptiveConfig adaptive;
    trowel_adaptive_config_for_period(cfg->dt, &adaptive);
    s = trowel_controller_adaptive(&params, &mortar, &adaptive, ctrl, &err);
  }
  return s != TROWEL_STATUS_OK || trowel_controller_initial_state(ctrl, state) != TROWEL_STATUS_OK;
}

static void print(const char *strategy, const char *name, const TrowelOutput *o) {
  printf("%s %s x_ref 0x%016" PRIx64 " v_ref 0x%016" PRIx64 " fault %d stage %d\n", strategy,
         name, bits(o->x_ref), bits(o->v_ref), (int)o->fault, (int)o->stage);
}

/* What a faulty cell reads of the true force f. */
static double read(int row, double f) {
  switch (row) {
    case 0:
      return 0.0; /* stuck at 0 N */
    case 1:
      return f < 4.0 ? f : 4.0; /* saturates at 4 N */
    case 2:
      return f - 5.0; /* a -5 N offset */
    default:
      return f < 3.4e3 * 0.3e-3 ? f : 0.0; /* dies after 0.3 mm */
  }
}

/* xorshift64* (Vigna 2016): the same draws in the Rust reference. */
static uint64_t rng_state = 0x5afe57a920261217ULL;
static double uniform(double lo, double hi) {
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  const uint64_t r = rng_state * 0x2545F4914F6CDD1DULL;
  return lo + (hi - lo) * (double)(r >> 11) * (1.0 / 9007199254740992.0);
}

/* FNV-1a over the bits of every command. */
static uint64_t digest = 0xcbf29ce484222325ULL;
static void fold(double x) {
  const uint64_t b = bits(x);
  for (int i = 0; i < 8; i++) {
    digest ^= (b >> (8 * i)) & 0xff;
    digest *= 0x100000001b3ULL;
  }
}

/* Random presses from 0.2 mm above contact: `kind` 0 reads a quiet cell that never passes the
 * activation force (within the zero tolerance at rest), which must end in NO_CONTACT; kind 1 a
 * cell saturating at a random range below the force on a random stiffness, which must end in
 * SENSOR_SATURATED. Returns the presses that ended otherwise. */
static int random_presses(int which, int kind, int presses) {
  int wrong = 0;
  for (int p = 0; p < presses; p++) {
    TrowelPressConfig cfg;
    TrowelController ctrl;
    TrowelState state;
    TrowelOutput o;
    trowel_press_config_paper(&cfg);
    const double range = uniform(3.7, 5.5), stiffness = uniform(1.0, 2.0);
    const double x_contact = -(uniform(2.0e-3, 3.0e-3) - 0.5e-3);
    if (kind == 1) {
      cfg.sensor_range = range;
    }
    if (build(which, &cfg, &ctrl, &state)) return presses;
    double x = x_contact - 0.2e-3;
    for (int k = 0; k < 40000; k++) {
      const double f = x > x_contact ? 3.555e3 * stiffness * (x - x_contact) : 0.0;
      double r;
      if (kind == 0) {
        r = uniform(-0.28, k < 60 ? 0.28 : 0.45);
      } else {
        r = f < range ? f : range;
      }
      const TrowelMeasurement m = {.x = x, .f_c = r, .dt = cfg.dt};
      trowel_controller_step(&ctrl, &state, &m, &o);
      fold(o.x_ref);
      fold(o.v_ref);
      x = o.x_ref;
      if ((o.stage == TROWEL_STAGE_DONE || o.stage == TROWEL_STAGE_SAFE_STOP) && o.v_ref == 0.0) {
        break;
      }
    }
    const TrowelFault want = kind == 0 ? TROWEL_FAULT_NO_CONTACT : TROWEL_FAULT_SENSOR_SATURATED;
    wrong += !(o.stage == TROWEL_STAGE_SAFE_STOP && o.fault == want);
  }
  return wrong;
}

int main(void) {
  const double x_start = -(2.3e-3 - 0.5e-3) - 0.2e-3, x_contact = -(2.3e-3 - 0.5e-3);
  const char *rows[4] = {"stuck_at_0", "saturates_at_4_n", "offset_minus_5_n", "dies_after_contact"};
  const TrowelFault row_fault[4] = {TROWEL_FAULT_NO_CONTACT, TROWEL_FAULT_SENSOR_SATURATED,
                                    TROWEL_FAULT_BAD_ZERO, TROWEL_FAULT_FORCE_LOST};
  for (int which = 0; which < 4; which++) {
    const char *n = NAMES[which];
    TrowelPressConfig cfg;
    TrowelController ctrl;
    TrowelState state;
    TrowelOutput o;
    trowel_press_config_paper(&cfg);
    const double one_tick = cfg.v_max * cfg.dt + 0.5 * cfg.a_m * cfg.dt * cfg.dt;

    /* A zero period on the first tick: hold this tick's position, at rest. */
    if (build(which, &cfg, &ctrl, &state)) return 1;
    TrowelMeasurement m = {.x = -2e-3, .f_c = 0.0, .dt = 0.0};
    trowel_controller_step(&ctrl, &state, &m, &o);
    expect(o.stage == TROWEL_STAGE_SAFE_STOP && o.fault == TROWEL_FAULT_BAD_DT, n, "bad dt faults");
    expect(o.x_ref == -2e-3 && o.v_ref == 0.0, n, "bad dt on the first tick holds x");
    print(n, "first_tick_bad_dt", &o);

    /* No position on the first tick: hold x_0, and keep holding it. */
    if (build(which, &cfg, &ctrl, &state)) return 1;
    m = (TrowelMeasurement){.x = NAN, .f_c = 0.0, .dt = cfg.dt};
    trowel_controller_step(&ctrl, &state, &m, &o);
    for (int k = 0; k < 5; k++) {
      expect(o.x_ref == x_start && o.v_ref == 0.0, n, "no position read holds x_0");
      m = (TrowelMeasurement){.x = -1e-3, .f_c = 0.0, .dt = cfg.dt};
      trowel_controller_step(&ctrl, &state, &m, &o);
    }
    print(n, "first_tick_nan_x", &o);

    /* 100 good ticks, then +1 mm and -1 mm readings: reported, held, no jump. */
    if (build(which, &cfg, &ctrl, &state)) return 1;
    double x = x_start, x_ref = x_start, v_ref = 0.0;
    for (int k = 0; k < 100; k++) {
      m = (TrowelMeasurement){.x = x, .f_c = 0.0, .dt = cfg.dt};
      trowel_controller_step(&ctrl, &state, &m, &o);
      x = x_ref = o.x_ref;
      v_ref = o.v_ref;
    }
    m = (TrowelMeasurement){.x = x + 1e-3, .f_c = 0.0, .dt = cfg.dt};
    trowel_controller_step(&ctrl, &state, &m, &o);
    expect(o.fault == TROWEL_FAULT_TRACKING_ERROR && o.stage == TROWEL_STAGE_SAFE_STOP, n,
           "a +1 mm reading is a tracking error");
    expect(fabs(o.x_ref - x_ref) <= one_tick, n, "the stop does not jump");
    const double glitch_ref = o.x_ref;
    m = (TrowelMeasurement){.x = x - 1e-3, .f_c = 0.0, .dt = cfg.dt};
    trowel_controller_step(&ctrl, &state, &m, &o);
    expect(fabs(o.x_ref - glitch_ref) <= v_ref * cfg.dt + 1e-12, n, "and holds after -1 mm");
    print(n, "glitch", &o);

    /* The four faulty cells, 0.4 mm above contact on mortar of about 3.4 N/mm. */
    for (int row = 0; row < 4; row++) {
      TrowelPressConfig c = cfg;
      if (row == 1) {
        c.sensor_range = 4.0;
      }
      if (build(which, &c, &ctrl, &state)) return 1;
      x = x_contact - 0.4e-3;
      for (int k = 0; k < 40000; k++) {
        const double f = x > x_contact ? 3.4e3 * (x - x_contact) : 0.0;
        m = (TrowelMeasurement){.x = x, .f_c = read(row, f), .dt = c.dt};
        trowel_controller_step(&ctrl, &state, &m, &o);
        x = o.x_ref;
        if ((o.stage == TROWEL_STAGE_DONE || o.stage == TROWEL_STAGE_SAFE_STOP) && o.v_ref == 0.0) {
          break;
        }
      }
      expect(o.stage == TROWEL_STAGE_SAFE_STOP && o.fault == row_fault[row] && o.v_ref == 0.0 &&
                 o.x_ref <= 0.0,
             n, rows[row]);
      print(n, rows[row], &o);
    }
  }
  /* The load-cell properties on seeded random presses, every strategy. */
  for (int which = 0; which < 4; which++) {
    for (int kind = 0; kind < 2; kind++) {
      digest = 0xcbf29ce484222325ULL;
      const int wrong = random_presses(which, kind, 100);
      expect(wrong == 0, NAMES[which], kind == 0 ? "quiet cells end in no contact"
                                                 : "saturating cells end in sensor saturated");
      printf("%s %s presses 100 wrong %d digest 0x%016" PRIx64 "\n", NAMES[which],
             kind == 0 ? "quiet_cells" : "saturating_cells", wrong, digest);
    }
  }
  return failures != 0;
}
