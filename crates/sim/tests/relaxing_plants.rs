//! The relaxing plants beyond one standard linear solid. Relaxation drawn per brick
//! (`relaxation_time_spread`, `relaxation_equilibrium_spread`): each brick's τ and ρ are uniform
//! within their spreads, so over many bricks their mean and standard deviation are the uniform
//! distribution's, s/√3 of the centre, and a spread that would take ρ above 1 is refused. The
//! two-arm plant (`relaxing2`) follows the closed form of a generalised Maxwell solid.

use trowel_sim::plant::PlantMortar;
use trowel_sim::scenario::PlantMortarKind;
use trowel_sim::Scenario;

fn relaxing(tau_spread: f64, ratio_spread: f64) -> Scenario {
    let mut s = Scenario::default();
    s.mortar.plant = PlantMortarKind::Relaxing;
    s.mortar.relaxation_time_s = 2.0;
    s.mortar.relaxation_equilibrium = 0.6;
    s.mortar.relaxation_time_spread = tau_spread;
    s.mortar.relaxation_equilibrium_spread = ratio_spread;
    s
}

fn drawn(s: &Scenario, n: u64) -> Vec<(f64, f64)> {
    let cfg = s.to_si().unwrap();
    (0..n)
        .map(|i| match cfg.brick(i).unwrap().mortar {
            PlantMortar::Relaxing { tau, ratio, .. } => (tau, ratio),
            m => panic!("{m:?}"),
        })
        .collect()
}

#[test]
fn each_brick_draws_its_own_relaxation_within_the_spreads() {
    let n = 4000;
    let bricks = drawn(&relaxing(0.5, 0.3), n);
    let stats = |x: Vec<f64>| {
        let m = x.iter().sum::<f64>() / x.len() as f64;
        let sd = (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt();
        (m, sd)
    };
    for (values, centre, s) in [
        (bricks.iter().map(|b| b.0).collect::<Vec<_>>(), 2.0, 0.5),
        (bricks.iter().map(|b| b.1).collect::<Vec<_>>(), 0.6, 0.3),
    ] {
        assert!(values
            .iter()
            .all(|v| (centre * (1.0 - s)..=centre * (1.0 + s)).contains(v)));
        let (m, sd) = stats(values);
        // Uniform on centre (1 ± s): σ = centre s / √3; the mean within 4 standard errors.
        let sigma = centre * s / 3f64.sqrt();
        assert!(
            (m - centre).abs() < 4.0 * sigma / (n as f64).sqrt(),
            "mean {m}"
        );
        assert!((sd - sigma).abs() < 0.05 * sigma, "sd {sd} vs {sigma}");
    }
    // No spread: every brick has the scenario's τ and ρ.
    assert!(drawn(&relaxing(0.0, 0.0), 50)
        .iter()
        .all(|&b| b == (2.0, 0.6)));
}

#[test]
fn a_spread_that_takes_the_share_above_one_is_refused() {
    let e = relaxing(0.0, 0.8).to_si().unwrap_err().to_string();
    assert!(e.contains("mortar.relaxation_equilibrium_spread"), "{e}");
    let e = relaxing(0.95, 0.0).to_si().unwrap_err().to_string();
    assert!(e.contains("mortar.relaxation_time_spread"), "{e}");
}

#[test]
fn the_two_arm_plant_follows_the_generalised_maxwell_closed_form() {
    use trowel_mortar::plant::MortarPlant;
    let mut s = relaxing(0.0, 0.0);
    s.mortar.plant = PlantMortarKind::Relaxing2;
    s.mortar.relaxation_time2_s = 0.25;
    s.mortar.relaxation_weight2 = 0.4;
    let brick = s.to_si().unwrap().brick(0).unwrap();
    let PlantMortar::Relaxing2 {
        a,
        b,
        tau,
        tau2,
        weight2,
        ratio,
    } = brick.mortar
    else {
        panic!("{:?}", brick.mortar)
    };
    assert_eq!((tau, tau2, weight2, ratio), (2.0, 0.25, 0.4, 0.6));
    // Pressed at constant v from rest for t: F = ρ b v t + Σ w_i k_m v τ_i (1 − e^{−t/τ_i}),
    // k_m = (1 − ρ) b + a v; then held for h, each arm decays by e^{−h/τ_i}.
    let mut plant = brick.mortar.plant().unwrap();
    let (v, dt, steps) = (1.5e-3, 1e-4, 12_000);
    for k in 1..=steps {
        plant.step(v * k as f64 * dt, v, dt);
    }
    let t = steps as f64 * dt;
    let k_m = (1.0 - ratio) * b + a * v;
    let arms = [(tau, 1.0 - weight2), (tau2, weight2)];
    let arm = |tau: f64, w: f64, held: f64| {
        w * k_m * v * tau * (1.0 - (-t / tau).exp()) * (-held / tau).exp()
    };
    let pressed = ratio * b * v * t + arms.iter().map(|&(tau, w)| arm(tau, w, 0.0)).sum::<f64>();
    assert!(
        (plant.force() - pressed).abs() < 1e-9 * pressed,
        "{} vs {pressed}",
        plant.force()
    );
    for _ in 0..5000 {
        plant.step(v * t, 0.0, dt);
    }
    let held = ratio * b * v * t + arms.iter().map(|&(tau, w)| arm(tau, w, 0.5)).sum::<f64>();
    assert!(
        (plant.force() - held).abs() < 1e-9 * held,
        "{} vs {held}",
        plant.force()
    );
    // Its a and b are fitted so that presses at 1-5 mm/s give the identified law's forces:
    // pressed at 3 mm/s over the nominal travel, it is within 5 % of (a v + b) p.
    let travel = 1.8e-3;
    let mut plant = brick.mortar.plant().unwrap();
    let v = 3e-3;
    let n = (travel / v / dt).round() as usize;
    for k in 1..=n {
        plant.step(v * k as f64 * dt, v, dt);
    }
    let identified = (3.05e5 * v + 3.25e3) * travel;
    assert!(
        (plant.force() / identified - 1.0).abs() < 0.05,
        "{} vs {identified}",
        plant.force()
    );
    s.mortar.relaxation_weight2 = 1.0;
    let e = s.to_si().unwrap_err().to_string();
    assert!(e.contains("mortar.relaxation_weight2"), "{e}");
    // The per-brick spreads draw a one-arm solid's τ and ρ: refused on any other plant.
    let mut s = relaxing(0.2, 0.0);
    s.mortar.plant = PlantMortarKind::Relaxing2;
    let e = s.to_si().unwrap_err().to_string();
    assert!(
        e.contains("mortar.relaxation_time_spread") && e.contains("relaxing"),
        "{e}"
    );
}
