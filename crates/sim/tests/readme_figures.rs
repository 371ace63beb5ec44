//! The README's figures about why feedback lands low on realistic.toml, and its mismatch sweep,
//! each run here and held to the figure the README states (its last digit's half-width, widened
//! where the README gives a range). They are the simulator's own results, stated as such in
//! the README; what this adds is that the README cannot drift from them, and that the causal
//! claim they support (the relaxation, not the delay, makes feedback land low) stays true.

use std::ops::ControlFlow;
use trowel_sim::{run_campaign, CampaignSpec, CellStats, Method, PlantKind, Scenario};

fn quiet(_: usize, _: usize) -> ControlFlow<()> {
    ControlFlow::Continue(())
}

fn cell(s: Scenario, method: Method) -> CellStats {
    let spec = CampaignSpec {
        methods: vec![method],
        forces_n: vec![8.0],
        runs: 20,
    };
    let cfg = s.to_si().unwrap();
    run_campaign(&cfg, &spec, false, &quiet)
        .unwrap()
        .cells
        .remove(0)
}

/// realistic.toml without mismatch.
fn realistic(plant: PlantKind) -> Scenario {
    let mut s = Scenario::realistic();
    s.run.plant = plant;
    s.mortar.mismatch = 0.0;
    s
}

/// "Measured on the axis plant at 8 N without mismatch: 3.0 % low on realistic.toml, 1.4 % with
/// the relaxation taken out, 3.2 % with the delay and filter taken out."
#[test]
fn feedback_lands_low_because_of_the_relaxation_not_the_sensor_chain() {
    use trowel_sim::scenario::PlantMortarKind;
    // The README's figure is the cell's mean relative error; every one of these presses is low.
    let low = |c: &CellStats| {
        assert!(c.f_max_mean_n < 8.0, "{c:?}");
        c.rel_error_mean_pct
    };
    let base = cell(realistic(PlantKind::Axis), Method::Feedback);
    let elastic = cell(
        {
            let mut s = realistic(PlantKind::Axis);
            s.mortar.plant = PlantMortarKind::Identified;
            s
        },
        Method::Feedback,
    );
    let direct = cell(
        {
            let mut s = realistic(PlantKind::Axis);
            s.sensor.delay_ms = 0.0;
            s.sensor.filter_hz = 0.0;
            s
        },
        Method::Feedback,
    );
    let (b, e, d) = (low(&base), low(&elastic), low(&direct));
    assert!((2.95..3.05).contains(&b), "realistic: {b:.3} % low");
    assert!((1.35..1.45).contains(&e), "no relaxation: {e:.3} % low");
    assert!(
        (3.15..3.25).contains(&d),
        "no delay or filter: {d:.3} % low"
    );
    // The claim: taking the relaxation out removes most of it, the sensor chain none of it.
    assert!(e < 0.5 * b && d >= b, "{b} {e} {d}");
}

/// "Feedback's error grows from 3.0 % to 4.5 % and its spread from 0.07 N to 0.29 N; the
/// adaptive controller stays at 0.16-0.26 % and 0.018-0.023 N" (arm plant, 8 N, 20 bricks).
#[test]
fn the_mismatch_sweep_ends_as_the_readme_says() {
    let at = |mismatch: f64, method| {
        cell(
            {
                let mut s = Scenario::realistic();
                s.mortar.mismatch = mismatch;
                s
            },
            method,
        )
    };
    let (f0, f30) = (at(0.0, Method::Feedback), at(0.3, Method::Feedback));
    assert!((2.95..3.05).contains(&f0.rel_error_mean_pct), "{f0:?}");
    assert!((4.45..4.55).contains(&f30.rel_error_mean_pct), "{f30:?}");
    assert!((0.065..0.075).contains(&f0.f_max_std_n), "{f0:?}");
    assert!((0.285..0.295).contains(&f30.f_max_std_n), "{f30:?}");
    for a in [at(0.0, Method::Adaptive), at(0.3, Method::Adaptive)] {
        assert!((0.155..0.265).contains(&a.rel_error_mean_pct), "{a:?}");
        assert!((0.0175..0.0235).contains(&a.f_max_std_n), "{a:?}");
    }
}
