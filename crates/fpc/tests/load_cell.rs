//! A load cell that is dead, saturated, off its zero or lost after contact never lets a press
//! report success: every strategy, in f32 and f64, ends in the named fault with the reference
//! held. Healthy presses are unchanged by the checks.
//! Cases: `PROPTEST_CASES` (256 by default; `scripts/test.sh` runs 10⁵).

mod common;

use common::{press, with_strategy, Mortar, Tick, Visit, NAMES};
use proptest::prelude::*;
use trowel_fpc::{Fault, Output, PressConfig, PressStrategy, Real, Stage};

/// Runs a press from `above` m before the contact of `mortar` with the force read through
/// `read(k, true force)`; returns every output.
struct Run<R> {
    above: f64,
    mortar: Mortar,
    read: R,
}

impl<T: Real, R: FnMut(usize, f64) -> f64> Visit<T> for Run<R> {
    type Out = Vec<Output<T>>;
    fn visit<S: PressStrategy<T>>(&mut self, s: &S) -> Self::Out {
        let mut outs = Vec::new();
        press(
            s,
            self.mortar.x_contact - self.above,
            self.mortar,
            &[],
            40_000,
            |_| 0.0,
            &mut self.read,
            |t: &Tick<T>| {
                outs.push(t.out);
                !(matches!(t.out.stage, Stage::Done | Stage::SafeStop)
                    && t.out.command.v_ref == T::zero())
            },
        );
        outs
    }
}

/// The end of a press: its last output, and whether the reference held still from the tick
/// the stop reached rest on.
fn ended<T: Real>(outs: &[Output<T>]) -> Output<T> {
    *outs.last().expect("at least one tick")
}

/// A faulty cell: what it reads at tick k of a true force f.
type Reading = Box<dyn FnMut(usize, f64) -> f64>;

/// The four faulty cells, 0.4 mm above first contact on mortar of about 3.4 N/mm:
/// every strategy ends in the named fault, never done, with the reference at rest.
fn four_rows<T: Real>() {
    let mortar = Mortar::new(2.3e-3, (1.0, 0.95));
    for which in 0..4 {
        let rows: [(&str, PressConfig<T>, Reading); 4] = [
            ("stuck at 0 N", PressConfig::paper(), Box::new(|_, _| 0.0)),
            (
                "saturates at 4 N",
                PressConfig {
                    sensor_range: T::lit(4.0),
                    ..PressConfig::paper()
                },
                Box::new(|_, f: f64| f.min(4.0)),
            ),
            (
                "−5 N offset",
                PressConfig::paper(),
                Box::new(|_, f| f - 5.0),
            ),
            (
                "dies after 0.3 mm",
                PressConfig::paper(),
                // 0.3 mm of penetration on this mortar is about 1.0 N.
                Box::new(|_, f: f64| if f < 1.0 { f } else { 0.0 }),
            ),
        ];
        for (row, cfg, read) in rows {
            let mut run = Run {
                above: 0.4e-3,
                mortar,
                read,
            };
            let outs = with_strategy(which, cfg, &mut run);
            let last = ended(&outs);
            let name = NAMES[which];
            assert_eq!(last.stage, Stage::SafeStop, "{name}, {row}: {last:?}");
            assert_eq!(last.command.v_ref, T::zero(), "{name}, {row}");
            let fault = last.fault.expect("a named fault");
            let expected = match row {
                "stuck at 0 N" => matches!(fault, Fault::NoContact { .. }),
                "saturates at 4 N" => matches!(fault, Fault::SensorSaturated { .. }),
                "−5 N offset" => matches!(fault, Fault::BadZero { .. }),
                _ => matches!(fault, Fault::ForceLost { .. }),
            };
            assert!(expected, "{name}, {row}: ended in {fault}");
            assert!(outs.iter().all(|o| o.stage != Stage::Done), "{name}, {row}");
            // The stop brakes within the travel left: the reference never passes x_d.
            assert!(last.command.x_ref <= T::zero(), "{name}, {row}");
        }
    }
}

#[test]
fn the_four_faulty_cells_each_end_in_their_fault_f64() {
    four_rows::<f64>();
}

#[test]
fn the_four_faulty_cells_each_end_in_their_fault_f32() {
    four_rows::<f32>();
}

#[test]
fn no_contact_stops_within_the_margin() {
    // A dead cell over the paper's nominal mortar: the stop comes once the brick is
    // contact_margin past the planned contact, plus what braking at A_m from v0 adds.
    let mut run = Run {
        above: 0.2e-3,
        mortar: Mortar::new(2.3e-3, (1.0, 1.0)),
        read: |_, _| 0.0,
    };
    let outs: Vec<Output<f64>> = with_strategy(2, PressConfig::paper(), &mut run);
    let cfg = PressConfig::<f64>::paper();
    let Some(Fault::NoContact { depth }) = ended(&outs).fault else {
        panic!("{:?}", ended(&outs));
    };
    // The first reading past the margin trips it: one tick's motion at v0 at most.
    assert!(depth > cfg.contact_margin && depth <= cfg.contact_margin + cfg.v0 * cfg.dt);
    let braking = cfg.v0 * cfg.v0 / (2.0 * cfg.a_m);
    let x_end = ended(&outs).command.x_ref;
    assert!(x_end <= cfg.x_contact + depth + braking + 1e-12, "{x_end}");
}

/// Readings that stay on the zero band and below the activation force.
fn quiet(tol: f64, act: f64) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-0.9 * tol..0.9 * tol.min(act), 1..200)
        .prop_flat_map(move |rest| {
            let n = rest.len();
            (
                Just(rest),
                prop::collection::vec(-0.9 * tol..0.99 * act, n..=n),
            )
        })
        .prop_map(|(at_rest, moving)| at_rest.into_iter().take(60).chain(moving).collect())
}

proptest! {
    #![proptest_config(ProptestConfig::default())]

    /// Any reading sequence that never passes the activation force ends in NoContact, never in
    /// done: no mortar, or a dead cell, is never pressed on blindly.
    #[test]
    fn never_passing_activation_ends_in_no_contact(
        which in 0usize..4, single in any::<bool>(), readings in quiet(0.32, 0.5),
        thickness in 2.0e-3..3.0e-3f64,
    ) {
        let n = readings.len();
        let read = move |k: usize, _| readings[k % n];
        let mut run = Run { above: 0.2e-3, mortar: Mortar::new(thickness, (1.0, 1.0)), read };
        let (stage, fault) = if single {
            let o = ended(&with_strategy::<f32, _>(which, PressConfig::paper(), &mut run));
            (o.stage, o.fault)
        } else {
            let o = ended(&with_strategy::<f64, _>(which, PressConfig::paper(), &mut run));
            (o.stage, o.fault)
        };
        prop_assert_eq!(stage, Stage::SafeStop, "{}", NAMES[which]);
        prop_assert!(matches!(fault, Some(Fault::NoContact { .. })), "{}: {:?}", NAMES[which], fault);
    }

    /// A cell that saturates at its range below the force the press reaches ends in
    /// SensorSaturated, never in done.
    #[test]
    fn a_saturated_cell_ends_in_sensor_saturated(
        which in 0usize..4, single in any::<bool>(),
        range in 3.7..5.5f64, scale in 1.0..2.0f64, noise in prop::collection::vec(-0.05..0.05f64, 1..20),
    ) {
        let n = noise.len();
        let read = move |k: usize, f: f64| (f + noise[k % n]).min(range);
        let mut run = Run { above: 0.2e-3, mortar: Mortar::new(2.5e-3, (scale, scale)), read };
        let (stage, fault) = if single {
            let cfg = PressConfig { sensor_range: range as f32, ..PressConfig::paper() };
            let o = ended(&with_strategy::<f32, _>(which, cfg, &mut run));
            (o.stage, o.fault)
        } else {
            let cfg = PressConfig { sensor_range: range, ..PressConfig::paper() };
            let o = ended(&with_strategy::<f64, _>(which, cfg, &mut run));
            (o.stage, o.fault)
        };
        prop_assert_eq!(stage, Stage::SafeStop, "{}", NAMES[which]);
        prop_assert!(matches!(fault, Some(Fault::SensorSaturated { .. })), "{}: {:?}", NAMES[which], fault);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Healthy presses (noisy readings, mortar within the margin) are the same with the load
    /// cell checks on and off.
    #[test]
    fn healthy_presses_are_unchanged(
        which in 0usize..4, thickness in 2.2e-3..3.0e-3f64, sa in 0.7..1.3f64, sb in 0.7..1.3f64,
        noise in prop::collection::vec(-0.08..0.08f64, 1..30),
    ) {
        let n = noise.len();
        let read = |k: usize, f: f64| f + noise[k % n];
        let mortar = Mortar::new(thickness, (sa, sb));
        let mut run = Run { above: 0.2e-3, mortar, read };
        let on: Vec<Output<f64>> = with_strategy(which, PressConfig::paper(), &mut run);
        let off: Vec<Output<f64>> =
            with_strategy(which, PressConfig { sensor_guard: false, ..PressConfig::paper() }, &mut run);
        prop_assert_eq!(ended(&on).stage, Stage::Done, "{}: {:?}", NAMES[which], ended(&on).fault);
        prop_assert!(on == off, "{}: the checks changed a healthy press", NAMES[which]);
    }
}
