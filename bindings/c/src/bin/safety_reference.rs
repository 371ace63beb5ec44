//! The Rust side of the C safety test: the cases of `examples/safety.c` through `trowel_fpc`
//! directly, printed in its format, so `scripts/test-firmware.sh` can compare the two outputs
//! byte for byte (`cargo run -p trowel-c --bin safety_reference`).

use trowel_fpc::{
    Adaptive, AdaptiveConfig, ConstantVelocity, Fault, Feedback, FeedforwardPlayback, Measurement,
    Output, PressConfig, PressParams, PressStrategy, Stage,
};
use trowel_mortar::Identified;

fn print(strategy: &str, name: &str, o: &Output<f64>) {
    let (fault, stage) = (o.fault.map_or(0, |f| f.code()), o.stage.code());
    println!(
        "{strategy} {name} x_ref 0x{:016x} v_ref 0x{:016x} fault {fault} stage {stage}",
        o.command.x_ref.to_bits(),
        o.command.v_ref.to_bits()
    );
}

/// What a faulty cell reads of the true force f, as in the C test.
fn read(row: usize, f: f64) -> f64 {
    match row {
        0 => 0.0,
        1 => f.min(4.0),
        2 => f - 5.0,
        _ => {
            if f < 3.4e3 * 0.3e-3 {
                f
            } else {
                0.0
            }
        }
    }
}

fn cases<S: PressStrategy<f64>>(name: &str, build: &dyn Fn(PressConfig<f64>) -> S) {
    let x_start = -(2.3e-3 - 0.5e-3) - 0.2e-3;
    let x_contact = -(2.3e-3 - 0.5e-3);
    let cfg = PressConfig::<f64>::paper();
    let step = |s: &S, st: &mut S::State, x: f64, f_c: f64, dt: f64| {
        s.step(st, &Measurement { x, f_c, dt })
    };

    let s = build(cfg);
    let mut st = s.initial_state();
    print(
        name,
        "first_tick_bad_dt",
        &step(&s, &mut st, -2e-3, 0.0, 0.0),
    );

    let mut st = s.initial_state();
    let mut o = step(&s, &mut st, f64::NAN, 0.0, cfg.dt);
    for _ in 0..5 {
        o = step(&s, &mut st, -1e-3, 0.0, cfg.dt);
    }
    print(name, "first_tick_nan_x", &o);

    let mut st = s.initial_state();
    let mut x = x_start;
    for _ in 0..100 {
        x = step(&s, &mut st, x, 0.0, cfg.dt).command.x_ref;
    }
    step(&s, &mut st, x + 1e-3, 0.0, cfg.dt);
    print(name, "glitch", &step(&s, &mut st, x - 1e-3, 0.0, cfg.dt));

    let rows = [
        "stuck_at_0",
        "saturates_at_4_n",
        "offset_minus_5_n",
        "dies_after_contact",
    ];
    for (row, row_name) in rows.iter().enumerate() {
        let c = if row == 1 {
            PressConfig {
                sensor_range: 4.0,
                ..cfg
            }
        } else {
            cfg
        };
        let s = build(c);
        let mut st = s.initial_state();
        let mut x = x_contact - 0.4e-3;
        let mut last = None;
        for _ in 0..40_000 {
            let f = if x > x_contact {
                3.4e3 * (x - x_contact)
            } else {
                0.0
            };
            let o = step(&s, &mut st, x, read(row, f), c.dt);
            x = o.command.x_ref;
            last = Some(o);
            if matches!(o.stage, Stage::Done | Stage::SafeStop) && o.command.v_ref == 0.0 {
                break;
            }
        }
        print(name, row_name, &last.expect("at least one tick"));
    }
}

/// xorshift64* (Vigna 2016), as the C test draws.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        lo + (hi - lo) * (r >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }
}

/// FNV-1a over the bits of `x`, as the C test folds every command.
fn fold(digest: &mut u64, x: f64) {
    for byte in x.to_bits().to_le_bytes() {
        *digest ^= u64::from(byte);
        *digest = digest.wrapping_mul(0x0000_0100_0000_01b3);
    }
}

/// The C test's random presses: quiet cells (`kind` 0) must end in NoContact, saturating ones
/// (1) in SensorSaturated; prints the count that did not and the commands' digest.
fn random_presses<S: PressStrategy<f64>>(
    name: &str,
    kind: usize,
    rng: &mut Rng,
    build: &dyn Fn(PressConfig<f64>) -> S,
) {
    let mut digest = 0xcbf2_9ce4_8422_2325u64;
    let mut wrong = 0;
    for _ in 0..100 {
        let range = rng.uniform(3.7, 5.5);
        let stiffness = rng.uniform(1.0, 2.0);
        let x_contact = -(rng.uniform(2.0e-3, 3.0e-3) - 0.5e-3);
        let cfg = PressConfig {
            sensor_range: if kind == 1 { range } else { 200.0 },
            ..PressConfig::paper()
        };
        let s = build(cfg);
        let mut st = s.initial_state();
        let mut x = x_contact - 0.2e-3;
        let mut last = None;
        for k in 0..40_000 {
            let f = if x > x_contact {
                3.555e3 * stiffness * (x - x_contact)
            } else {
                0.0
            };
            let r = if kind == 0 {
                rng.uniform(-0.28, if k < 60 { 0.28 } else { 0.45 })
            } else {
                f.min(range)
            };
            let o = s.step(
                &mut st,
                &Measurement {
                    x,
                    f_c: r,
                    dt: cfg.dt,
                },
            );
            fold(&mut digest, o.command.x_ref);
            fold(&mut digest, o.command.v_ref);
            x = o.command.x_ref;
            last = Some(o);
            if matches!(o.stage, Stage::Done | Stage::SafeStop) && o.command.v_ref == 0.0 {
                break;
            }
        }
        let want = |f: Option<Fault>| match kind {
            0 => matches!(f, Some(Fault::NoContact { .. })),
            _ => matches!(f, Some(Fault::SensorSaturated { .. })),
        };
        if !last.is_some_and(|o| o.stage == Stage::SafeStop && want(o.fault)) {
            wrong += 1;
        }
    }
    let what = if kind == 0 {
        "quiet_cells"
    } else {
        "saturating_cells"
    };
    println!("{name} {what} presses 100 wrong {wrong} digest 0x{digest:016x}");
}

fn main() {
    let params = |c| PressParams::new(c).expect("the paper's settings are valid");
    let model = Identified::<f64>::paper();
    cases("constant", &|c: PressConfig<f64>| {
        ConstantVelocity::new(params(c), c.v0).expect("v0 is a valid speed")
    });
    cases("feedforward", &|c| {
        FeedforwardPlayback::new(params(c), &model, 2.3e-3, 0.5e-3).expect("the nominal plan")
    });
    cases("feedback", &|c| Feedback::new(params(c), model));
    let adaptive = |c: PressConfig<f64>| {
        Adaptive::new(params(c), model, AdaptiveConfig::for_period(c.dt))
            .expect("the defaults are valid")
    };
    cases("adaptive", &adaptive);
    // The same draws in the same order as the C test.
    let mut rng = Rng(0x5afe_57a9_2026_1217);
    for kind in 0..2 {
        random_presses("constant", kind, &mut rng, &|c: PressConfig<f64>| {
            ConstantVelocity::new(params(c), c.v0).expect("v0 is a valid speed")
        });
    }
    for kind in 0..2 {
        random_presses("feedforward", kind, &mut rng, &|c| {
            FeedforwardPlayback::new(params(c), &model, 2.3e-3, 0.5e-3).expect("the nominal plan")
        });
    }
    for kind in 0..2 {
        random_presses("feedback", kind, &mut rng, &|c| {
            Feedback::new(params(c), model)
        });
    }
    for kind in 0..2 {
        random_presses("adaptive", kind, &mut rng, &adaptive);
    }
}
