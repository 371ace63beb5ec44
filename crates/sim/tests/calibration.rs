//! The cell's calibration experiments against the truth the scenario gave the plant: the hold
//! test must find the relaxing mortar's own τ and ρ from noisy, quantised readings, find no
//! relaxation in a mortar that has none, and run only for the methods that use it; the loading
//! test must find a Hunt-Crossley mortar's exponent and no stiffening where there is none.

use trowel_sim::plant::PlantMortar;
use trowel_sim::scenario::PlantMortarKind;
use trowel_sim::{Calibration, Method, Scenario};

fn relaxing(tau_s: f64, rho: f64) -> Scenario {
    let mut s = Scenario::default();
    s.mortar.plant = PlantMortarKind::Relaxing;
    s.mortar.relaxation_time_s = tau_s;
    s.mortar.relaxation_equilibrium = rho;
    s
}

#[test]
fn the_hold_test_finds_the_plant_mortars_relaxation() {
    for (tau, rho) in [(5.0, 0.6), (2.0, 0.3), (10.0, 0.8)] {
        let cfg = relaxing(tau, rho).to_si().unwrap();
        let r = Calibration::run(&cfg)
            .unwrap()
            .relaxation
            .unwrap_or_else(|| panic!("τ {tau} s, ρ {rho}: no relaxation found"));
        // The plant's τ and ρ are the scenario's; the fit sees only the load cell. The force
        // settles at ρ b_plant p (the solid's equilibrium spring), which the controller reads
        // as a share of its own identified b.
        let PlantMortar::Relaxing { b: b_plant, .. } =
            cfg.with_mismatch(0.0).unwrap().brick(0).unwrap().mortar
        else {
            panic!("not a relaxing plant");
        };
        let share = rho * b_plant / cfg.mortar().model.b();
        assert!(
            (r.tau - tau).abs() < 0.1 * tau,
            "τ {tau} s: found {}",
            r.tau
        );
        assert!(
            (r.equilibrium - share).abs() < 0.03,
            "ρ {rho}: found {} for {share}",
            r.equilibrium
        );
    }
}

#[test]
fn the_loading_test_finds_the_hunt_crossley_exponent_and_no_stiffening_elsewhere() {
    // The plant's n is the scenario's; the fit sees the load cell, with the contact unknown.
    for n in [1.15, 1.3, 1.6] {
        let mut s = Scenario::named("twin").unwrap();
        s.mortar.plant = PlantMortarKind::HuntCrossley;
        s.mortar.hunt_crossley_exponent = n;
        let l = Calibration::run(&s.to_si().unwrap())
            .unwrap()
            .loading
            .unwrap();
        assert!((l.exponent - n).abs() < 0.03, "n {n}: found {}", l.exponent);
        assert!(l.stiffens(), "n {n}");
    }
    // The identified law (the twin's creeping one, straight at 1 mm/s), a Hunt-Crossley mortar
    // of exponent 1 and a relaxing one (whose loading curve bends down) do not stiffen.
    let mut hc1 = Scenario::named("twin").unwrap();
    hc1.mortar.plant = PlantMortarKind::HuntCrossley;
    hc1.mortar.hunt_crossley_exponent = 1.0;
    for (what, s) in [
        ("twin", Scenario::named("twin").unwrap()),
        ("Hunt-Crossley n = 1", hc1),
        ("relaxing", relaxing(2.0, 0.6)),
    ] {
        let l = Calibration::run(&s.to_si().unwrap())
            .unwrap()
            .loading
            .unwrap();
        assert!(
            !l.stiffens(),
            "{what}: n {} ± {}",
            l.exponent,
            l.exponent_sigma
        );
    }
}

#[test]
fn the_hold_test_finds_no_relaxation_in_an_elastic_mortar() {
    let cfg = Scenario::default().to_si().unwrap();
    assert_eq!(Calibration::run(&cfg).unwrap().relaxation, None);
}

#[test]
fn only_the_methods_that_use_it_run_it() {
    let cfg = relaxing(5.0, 0.6).to_si().unwrap();
    let paper = [Method::Constant, Method::Feedforward, Method::Feedback];
    assert_eq!(
        Calibration::for_methods(&cfg, &paper).unwrap(),
        Calibration::none()
    );
    assert!(Calibration::for_methods(&cfg, &Method::ALL)
        .unwrap()
        .relaxation
        .is_some());
}
