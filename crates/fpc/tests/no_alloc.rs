//! "Never allocates", shown on a std target: a counting global allocator sees zero allocations
//! over whole simulated presses of every strategy (the thumbv7em build shows it a second way).

use trowel_alloc_counter::count;
use trowel_fpc::axis::{run_axis_press, AxisScenario};
use trowel_fpc::{
    Adaptive, AdaptiveConfig, AnyStrategy, ConstantVelocity, Feedback, FeedforwardPlayback,
    PressConfig, PressParams, PressStrategy, Stage,
};
use trowel_mortar::plant::Rate;
use trowel_mortar::{HuntCrossley, Identified};

fn press_allocations<S: PressStrategy<f64>>(s: &S) -> (u32, usize) {
    let scenario = AxisScenario::with_thickness(2.6e-3);
    let (summary, n) = count(|| {
        let mut plant = Rate::new(Identified::paper());
        run_axis_press(s, &mut plant, &scenario, |_| {})
    });
    // A press that ended early (a fault, a timeout) would prove little about the regulator.
    assert_eq!(summary.stage, Stage::Done, "the press did not finish");
    (summary.ticks, n)
}

#[test]
fn whole_presses_allocate_nothing() {
    // The counter itself must see an allocation, or the test could not fail.
    let (_, n) = count(|| Box::new(7u64));
    assert_eq!(n, 1);

    let params = PressParams::new(PressConfig::<f64>::paper()).unwrap();
    let hc = HuntCrossley::matched(&Identified::paper(), 1.5, 1.8e-3).unwrap();
    let ff = FeedforwardPlayback::new(params, &Identified::paper(), 2.3e-3, 0.5e-3).unwrap();
    let adaptive = Adaptive::new(
        params,
        Identified::paper(),
        AdaptiveConfig::for_period(params.config().dt),
    )
    .unwrap();
    for (name, (ticks, n)) in [
        (
            "feedback",
            press_allocations(&Feedback::new(params, Identified::paper())),
        ),
        (
            "feedback, Hunt-Crossley estimate",
            press_allocations(&Feedback::new(params, hc)),
        ),
        ("feedforward", press_allocations(&ff)),
        (
            "constant",
            press_allocations(&ConstantVelocity::at_v0(params)),
        ),
        ("adaptive", press_allocations(&adaptive)),
        (
            "adaptive through AnyStrategy",
            press_allocations(&AnyStrategy::Adaptive(adaptive)),
        ),
        (
            "feedback through AnyStrategy",
            press_allocations(&AnyStrategy::Feedback(Feedback::new(
                params,
                Identified::paper(),
            ))),
        ),
    ] {
        assert!(ticks > 300, "{name}: only {ticks} ticks");
        assert_eq!(n, 0, "{name} allocated {n} times over {ticks} ticks");
    }
}
