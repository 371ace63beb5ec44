//! Prints the paper's reachability (Sec. 3.4.2) and the Fig. 9 table on the axis plant, for the
//! three strategies: `cargo run --release -p trowel-fpc --example fig9`.

use trowel_fpc::axis::{run_axis_press, AxisScenario, PressSummary};
use trowel_fpc::{
    ConstantVelocity, Feedback, FeedforwardPlayback, PressConfig, PressParams, PressStrategy,
};
use trowel_mortar::plant::Rate;
use trowel_mortar::Identified;
use trowel_profile::{reachability, PressLimits, Travel};

fn press<S: PressStrategy<f64>>(s: &S, thickness_mm: f64) -> PressSummary<f64> {
    let mut plant = Rate::new(Identified::paper());
    run_axis_press(
        s,
        &mut plant,
        &AxisScenario::with_thickness(thickness_mm * 1e-3),
        |_| {},
    )
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mortar = Identified::paper();
    let reach = reachability(&mortar, &PressLimits::paper(), &Travel::paper())?;
    println!(
        "reachability (2.3 mm mortar, 0.5 mm gap): [{:.2}, {:.2}] N  (paper: 5.96, 9.73)\n",
        reach.low, reach.high
    );
    println!(
        "{:>9} {:>9} | {:>22} | {:>22} | {:>22}",
        "F_d [N]", "l [mm]", "constant 1 mm/s", "feedforward", "feedback"
    );
    println!(
        "{:>9} {:>9} | {:>10} {:>11} | {:>10} {:>11} | {:>10} {:>11}",
        "", "", "F_max [N]", "err x [um]", "F_max [N]", "err x [um]", "F_max [N]", "err x [um]"
    );
    let rows = [
        (8.0, 2.3),
        (8.0, 2.4),
        (8.0, 2.5),
        (8.0, 2.6),
        (8.0, 2.7),
        (6.0, 2.3),
        (7.0, 2.3),
        (9.0, 2.3),
    ];
    for (f_d, l) in rows {
        let params = PressParams::new(PressConfig {
            f_d,
            ..PressConfig::paper()
        })?;
        let c = press(&ConstantVelocity::at_v0(params), l);
        let ff = press(
            &FeedforwardPlayback::new(params, &mortar, 2.3e-3, 0.5e-3)?,
            l,
        );
        let fb = press(&Feedback::new(params, mortar), l);
        println!(
            "{f_d:>9.1} {l:>9.1} | {:>10.4} {:>11.4} | {:>10.4} {:>11.4} | {:>10.4} {:>11.4}",
            c.f_max,
            c.position_error * 1e6,
            ff.f_max,
            ff.position_error * 1e6,
            fb.f_max,
            fb.position_error * 1e6
        );
    }
    Ok(())
}
