//! Shared set-up for the benchmarks: controller states captured in each input class.

use trowel_fpc::{
    Adaptive, AdaptiveConfig, Case, Feedback, Measurement, PressConfig, PressParams, PressStrategy,
    Real, Stage,
};
use trowel_mortar::plant::{MortarPlant, Rate};
use trowel_mortar::Identified;

/// One input class of a step: its name, the state before the tick and the tick's input.
pub type StepClass<T, S> = (&'static str, S, Measurement<T>);

/// From which Case 1 tick on one is kept: past the adaptive strategy's 20 ms settle time. The
/// first from there whose estimator updates is kept (the dearer path); feedback's Case 1 ticks
/// all cost the same.
const CASE1_TICK: usize = 40;
/// Which Case 2 tick is kept: the first (Case 2 is the short final brake, a tick or two on stiff mortar).
const CASE2_TICK: usize = 1;

/// The paper's feedback controller on its identified model.
pub fn feedback<T: Real>() -> Feedback<T, Identified<T>> {
    let params = PressParams::new(PressConfig::<T>::paper()).expect("paper settings are valid");
    Feedback::new(params, Identified::paper())
}

/// The adaptive controller with its defaults, starting from the identified model.
pub fn adaptive<T: Real>() -> Adaptive<T> {
    let params = PressParams::new(PressConfig::<T>::paper()).expect("paper settings are valid");
    let cfg = AdaptiveConfig::for_period(params.config().dt);
    Adaptive::new(params, Identified::paper(), cfg).expect("default settings are valid")
}

/// The adaptive controller told of a batch stiffening as p^1.5 from 0.22 mm (a loading test's
/// power shape, `trowel_fpc`'s `power.rs`): the dearer configuration of its step.
pub fn adaptive_shaped<T: Real>() -> Adaptive<T> {
    let params = PressParams::new(PressConfig::<T>::paper()).expect("paper settings are valid");
    let cfg = AdaptiveConfig {
        stiffening: T::lit(1.5e6),
        stiffening_exponent: T::lit(1.5),
        stiffening_origin: T::lit(2.2e-4),
        ..AdaptiveConfig::for_period(params.config().dt)
    };
    Adaptive::new(params, Identified::paper(), cfg).expect("a valid power shape")
}

/// A tick of each input class of a press at 2.5 mm on the axis plant whose mortar is 15 %
/// stiffer than the controller's model (so the adaptive estimator has something to learn):
/// approach, activation (which also computes reachability), Case 1, Case 2, landing, and a
/// fault. `updated(before, after)` says whether a tick ran the estimator's update: the Case 1
/// tick kept is the first from [`CASE1_TICK`] on that did.
pub fn step_classes<T: Real, S: PressStrategy<T>>(
    controller: &S,
    updated: impl Fn(&S::State, &S::State) -> bool,
) -> Vec<StepClass<T, S::State>> {
    let paper = Identified::<f64>::paper();
    let plant_mortar =
        Identified::new(T::lit(1.15 * paper.a()), T::lit(1.15 * paper.b())).expect("valid mortar");
    let mut plant = Rate::new(plant_mortar);
    let dt = controller.params().config().dt;
    let x_contact = T::lit(-2.0e-3);
    let (mut x, mut f) = (x_contact - T::lit(0.2e-3), T::zero());
    let mut state = controller.initial_state();
    let mut classes: Vec<StepClass<T, S::State>> = Vec::new();
    let (mut in_case1, mut in_case2) = (0usize, 0usize);
    for _ in 0..100_000 {
        let m = Measurement { x, f_c: f, dt };
        let before = state;
        let out = controller.step(&mut state, &m);
        let name = match (before.as_ref().stage, out.stage) {
            (Stage::Approach, Stage::Approach) => Some("approach"),
            (Stage::Approach, Stage::Regulating(_)) => Some("activation"),
            (Stage::Regulating(Case::Case1), Stage::Regulating(Case::Case1)) => {
                in_case1 += 1;
                (in_case1 >= CASE1_TICK && updated(&before, &state)).then_some("case1")
            }
            (Stage::Regulating(Case::Case2), Stage::Regulating(Case::Case2)) => {
                in_case2 += 1;
                (in_case2 == CASE2_TICK).then_some("case2")
            }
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
    for name in ["approach", "activation", "case1", "case2", "landing"] {
        assert!(
            classes.iter().any(|c| c.0 == name),
            "the press met no {name} tick to time"
        );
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
    classes
}
