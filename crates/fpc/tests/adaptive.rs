//! The adaptive strategy on an axis plant whose mortar is not its prior (plant a and b 20 % off
//! the identified ones, in opposite directions), read through the paper's 0.08 N load cell:
//! the online estimate recovers the plant's a and b, and the press reaches F_d and x_d where
//! feedback on the same prior misses F_d.

use trowel_fpc::{
    Adaptive, AdaptiveConfig, Feedback, Measurement, PressConfig, PressParams, PressStrategy, Real,
    Stage,
};
use trowel_mortar::plant::{MortarPlant, Rate};
use trowel_mortar::Identified;

/// The paper's load-cell resolution, N (Sec. 3.1).
const RESOLUTION: f64 = 0.08;

struct Pressed<S> {
    f_max: f64,
    position_error: f64,
    stage: Stage,
    state: S,
}

/// One press at the paper's 2.3 mm on the axis plant (perfect velocity tracking), with the
/// reading quantised to the load cell's resolution; the strategy's final state is kept.
fn press<T: Real, S: PressStrategy<T>>(
    strategy: &S,
    plant_mortar: Identified<T>,
) -> Pressed<S::State> {
    press_on(strategy, Rate::new(plant_mortar))
}

/// [`press`] on any plant mortar.
fn press_on<T: Real, S: PressStrategy<T>>(
    strategy: &S,
    mut plant: impl MortarPlant<T>,
) -> Pressed<S::State> {
    let cfg = strategy.params().config();
    let x_contact = cfg.x_d - T::lit(trowel_profile::PAPER_THICKNESS - trowel_profile::PAPER_GAP);
    let mut state = strategy.initial_state();
    let (mut x, mut f, mut f_max) = (x_contact - T::lit(0.2e-3), T::zero(), 0.0f64);
    let mut stage = Stage::Approach;
    for _ in 0..30_000 {
        let reading = T::lit((f.to_f64_lossless() / RESOLUTION).round() * RESOLUTION);
        let out = strategy.step(
            &mut state,
            &Measurement {
                x,
                f_c: reading,
                dt: cfg.dt,
            },
        );
        x = out.command.x_ref;
        f = plant.step(x - x_contact, out.command.v_ref, cfg.dt);
        f_max = f_max.max(f.to_f64_lossless());
        stage = out.stage;
        if out.stage == Stage::Done && out.command.v_ref == T::zero() {
            break;
        }
    }
    Pressed {
        f_max,
        position_error: (x - cfg.x_d).to_f64_lossless(),
        stage,
        state,
    }
}

fn params<T: Real>(f_d: f64) -> PressParams<T> {
    PressParams::new(PressConfig {
        f_d: T::lit(f_d),
        ..PressConfig::paper()
    })
    .unwrap()
}

/// The paper's identified mortar (Sec. 3.2): a = 0.305 N·s/mm², b = 3.25 N/mm, in SI.
const A_PAPER: f64 = 0.305e6;
const B_PAPER: f64 = 3.25e3;
/// The plant's a and b: 20 % off the prior, in opposite directions.
const A_PLANT: f64 = 1.2 * A_PAPER;
const B_PLANT: f64 = 0.8 * B_PAPER;

fn off_prior<T: Real>() -> Identified<T> {
    Identified::new(T::lit(A_PLANT), T::lit(B_PLANT)).unwrap()
}

fn recovers_the_plant<T: Real>(what: &str) {
    let p = params::<T>(8.0);
    let adaptive = Adaptive::new(
        p,
        Identified::paper(),
        AdaptiveConfig::for_period(p.config().dt),
    )
    .unwrap();
    let r = press(&adaptive, off_prior::<T>());
    // No relaxation: the relaxing stiffness stays exactly 0 and b_e is the whole of b.
    let (a, b, b_m) = r.state.estimator.stiffness();
    assert_eq!(b_m.to_f64_lossless(), 0.0, "{what}");
    // One press at 1-3 mm/s seen through 0.08 N steps: b carries most of the force (b Δp
    // against a ∫v dp, about 5:1 here) and is pinned tighter than a, which only shows through
    // the speed changes. The prior starts 25 % (b) and 17 % (a) off the plant.
    let (ea, eb) = (
        a.to_f64_lossless() / A_PLANT - 1.0,
        b.to_f64_lossless() / B_PLANT - 1.0,
    );
    assert!(eb.abs() < 0.05, "{what}: b off by {:.2} %", 100.0 * eb);
    assert!(ea.abs() < 0.10, "{what}: a off by {:.2} %", 100.0 * ea);
    assert!(
        (r.f_max - 8.0).abs() < 0.02 * 8.0,
        "{what}: F_max {}",
        r.f_max
    );
    assert!(
        r.position_error.abs() < 1e-6,
        "{what}: {}",
        r.position_error
    );
}

#[test]
fn the_online_estimate_recovers_a_and_b_of_a_plant_off_its_prior() {
    recovers_the_plant::<f64>("f64");
    recovers_the_plant::<f32>("f32");
}

#[test]
fn adaptive_reaches_the_force_that_feedback_on_the_same_prior_misses() {
    for f_d in [7.0, 7.5, 8.0] {
        let p = params::<f64>(f_d);
        let feedback = press(&Feedback::new(p, Identified::paper()), off_prior());
        let adaptive =
            Adaptive::new(p, Identified::paper(), AdaptiveConfig::for_period(1e-3)).unwrap();
        let adaptive = press(&adaptive, off_prior());
        let (e_fb, e_ad) = ((feedback.f_max - f_d).abs(), (adaptive.f_max - f_d).abs());
        // Feedback predicts the remaining force rise with the prior's b, 20 % too stiff...
        assert!(e_fb > 0.02 * f_d, "{f_d} N: feedback {}", feedback.f_max);
        // ...the adaptive one with the estimate: within one load-cell step of F_d.
        assert!(e_ad < RESOLUTION, "{f_d} N: adaptive {}", adaptive.f_max);
        assert!(adaptive.stage == Stage::Done && adaptive.state.as_ref().fault.is_none());
        assert!(adaptive.position_error.abs() < 1e-6);
    }
}

/// A relaxing mortar (τ = 2 s) that keeps ρ = 0.45 of its stiffness, pressed by a controller
/// whose hold test found the batch's ρ = 0.8: the equilibrium and relaxing stiffnesses are
/// fitted apart, so the estimate's ρ = b_e / (b_e + b_m) moves from the prior toward the
/// brick's own.
fn learns_the_bricks_equilibrium_share<T: Real>(what: &str) {
    let (rho_true, rho_prior) = (0.45, 0.8);
    let p = params::<T>(8.0);
    let adaptive = Adaptive::new(
        p,
        Identified::paper(),
        AdaptiveConfig {
            relaxation_time: T::lit(2.0),
            relaxation_equilibrium: T::lit(rho_prior),
            ..AdaptiveConfig::for_period(p.config().dt)
        },
    )
    .unwrap();
    let plant =
        trowel_mortar::plant::Relaxing::new(Identified::paper(), T::lit(2.0), T::lit(rho_true))
            .unwrap();
    let r = press_on(&adaptive, plant);
    let (_, b_e, b_m) = r.state.estimator.stiffness();
    let rho = (b_e / (b_e + b_m)).to_f64_lossless();
    assert!(
        (rho - rho_true).abs() < 0.5 * (rho_prior - rho_true),
        "{what}: ρ {rho}, the brick's {rho_true}, the prior {rho_prior}"
    );
}

#[test]
fn the_online_estimate_learns_a_bricks_own_equilibrium_share() {
    learns_the_bricks_equilibrium_share::<f64>("f64");
    learns_the_bricks_equilibrium_share::<f32>("f32");
}
