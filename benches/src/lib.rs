//! Shared set-up for the benchmarks: controller states captured in each input class.

use trowel_fpc::{
    Case, Feedback, Measurement, PressConfig, PressParams, PressState, PressStrategy, Real, Stage,
};
use trowel_mortar::plant::{MortarPlant, Rate};
use trowel_mortar::Identified;

/// One input class of a feedback step: its name, the state before the tick and the tick's input.
pub type StepClass<T> = (&'static str, PressState<T>, Measurement<T>);

/// The paper's feedback controller and the first tick of each input class of a press at
/// 2.5 mm on the axis plant: approach, activation (which also computes reachability), Case 1,
/// Case 2, landing, and a fault.
pub fn step_classes<T: Real>() -> (Feedback<T, Identified<T>>, Vec<StepClass<T>>) {
    let params = PressParams::new(PressConfig::<T>::paper()).expect("paper settings are valid");
    let controller = Feedback::new(params, Identified::paper());
    let mut plant = Rate::new(Identified::<T>::paper());
    let dt = T::lit(1e-3);
    let x_contact = T::lit(-2.0e-3);
    let (mut x, mut f) = (x_contact - T::lit(0.2e-3), T::zero());
    let mut state = controller.initial_state();
    let mut classes: Vec<StepClass<T>> = Vec::new();
    for _ in 0..100_000 {
        let m = Measurement { x, f_c: f, dt };
        let before = state;
        let out = controller.step(&mut state, &m);
        let name = match (before.stage, out.stage) {
            (Stage::Approach, Stage::Approach) => Some("approach"),
            (Stage::Approach, Stage::Regulating(_)) => Some("activation"),
            (Stage::Regulating(Case::Case1), Stage::Regulating(Case::Case1)) => Some("case1"),
            (Stage::Regulating(Case::Case2), Stage::Regulating(Case::Case2)) => Some("case2"),
            (Stage::Regulating(_), Stage::Done) => Some("landing"),
            _ => None,
        };
        if let Some(name) = name {
            if !classes.iter().any(|c| c.0 == name) {
                classes.push((name, before, m));
            }
        }
        x = out.command.x_ref;
        f = plant.step(x - x_contact, out.command.v_ref, dt);
        if out.stage == Stage::Done {
            break;
        }
    }
    classes.push((
        "fault",
        controller.initial_state(),
        Measurement {
            x: T::nan(),
            f_c: T::one(),
            dt,
        },
    ));
    (controller, classes)
}
