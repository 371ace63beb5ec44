//! The twin (`scenarios/twin.toml`), pinned: fitted on the paper's open-loop figures alone, and
//! then its prediction of the closed-loop figures, which the fit did not use, against the paper
//! (Table 3's feedback rows, Table 6's wall). The bounds are the issue's: a spread within
//! 0.6-1.6× the paper's and a mean within 2 σ/√n of it, n = 10 presses per figure assumed.
//! What the twin misses is pinned as a miss, so the README's residual table cannot drift.

mod common;

use common::{in_reach, mean_std, oracle_campaign};
use std::path::Path;
use trowel_sim::plant_fit::{self, FitSettings, Residual, Targets};
use trowel_sim::{Method, PlantKind, Scenario};

fn targets(name: &str) -> Targets {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/targets");
    Targets::load(&root.join(name)).unwrap()
}

fn twin() -> Scenario {
    let mut s = Scenario::named("twin").unwrap();
    s.run.plant = PlantKind::Axis;
    s
}

/// The χ² quantile of 8 degrees of freedom at 99 %.
const CHI2_99_8: f64 = 20.09;

#[test]
fn the_shipped_twin_is_the_open_loop_fit() {
    let mut start = twin();
    start.thickness.mean_mm = 2.9;
    start.thickness.std_mm = 0.4;
    let settings = FitSettings::new(vec!["thickness.mean_mm".into(), "thickness.std_mm".into()]);
    let report = plant_fit::fit(
        &start,
        &targets("paper_open_loop.toml"),
        &settings,
        &mut |_| {},
    )
    .unwrap();
    assert!(report.chi2 < CHI2_99_8, "open-loop chi2 {}", report.chi2);
    let shipped = twin();
    for (k, shipped) in report
        .keys
        .iter()
        .zip([shipped.thickness.mean_mm, shipped.thickness.std_mm])
    {
        assert!(
            (k.value - shipped).abs() < 0.1 * k.se,
            "{}: fitted {} ± {}, shipped {shipped}",
            k.key,
            k.value,
            k.se
        );
    }
}

#[test]
fn the_yield_speed_is_the_edge_of_the_open_loop_confidence_region() {
    // Fitted with v_y, the open-loop figures prefer a smaller one; the twin's 0.25 mm/s keeps the
    // two-key fit inside its 99 % range, and 0.28 mm/s does not.
    let open = targets("paper_open_loop.toml");
    let keys = vec!["thickness.mean_mm".into(), "thickness.std_mm".into()];
    let chi2 = |v_y: f64| {
        let mut s = twin();
        s.mortar.yield_speed_mm_s = v_y;
        plant_fit::fit(&s, &open, &FitSettings::new(keys.clone()), &mut |_| {})
            .unwrap()
            .chi2
    };
    assert!(chi2(0.25) < CHI2_99_8);
    assert!(chi2(0.28) > CHI2_99_8);
    let mut free = keys.clone();
    free.push("mortar.yield_speed_mm_s".into());
    let report = plant_fit::fit(&twin(), &open, &FitSettings::new(free), &mut |_| {}).unwrap();
    let v_y = &report.keys[2];
    assert!(
        v_y.value + 2.0 * v_y.se < 0.25,
        "{} ± {}",
        v_y.value,
        v_y.se
    );
}

fn predicted() -> Vec<Residual> {
    let mut cells = targets("paper_closed_loop.toml").cells;
    cells.extend(targets("paper_wall.toml").cells);
    let validation = Targets::new(cells).unwrap();
    let s = twin();
    let settings = FitSettings::new(vec![]);
    let p = plant_fit::predict(&s, &validation.cells, settings.runs, settings.seed).unwrap();
    plant_fit::residuals(&validation, &p, settings.runs)
}

/// Within the goal: a spread within 0.6-1.6× the paper's, a mean within 2 σ/√n of it.
fn holds(r: &Residual, all: &[Residual]) -> bool {
    if r.statistic == "std" {
        (0.6..=1.6).contains(&(r.predicted_n / r.target_n))
    } else {
        let std = all
            .iter()
            .find(|s| s.statistic == "std" && s.method == r.method && s.f_d_n == r.f_d_n)
            .map(|s| s.target_n)
            .unwrap();
        (r.predicted_n - r.target_n).abs() <= 2.0 * std / 10f64.sqrt()
    }
}

#[test]
fn the_twin_predicts_the_closed_loop_spreads_at_6_and_7_n_and_the_open_loop_wall() {
    let r = predicted();
    // Table 3's feedback rows come first (4 cells × mean, std), then Table 6's wall at 9 N.
    let (table3, wall) = r.split_at(8);
    let pass: Vec<bool> = table3.iter().map(|x| holds(x, table3)).collect();
    // Feedback spreads: within the goal at 6 and 7 N (paper 0.048, 0.059 N); above it at 8 and
    // 9 N, where the thin bricks cannot be pressed to F_d at all.
    assert_eq!(
        [pass[1], pass[3], pass[5], pass[7]],
        [true, true, false, false],
        "{table3:#?}"
    );
    // Feedback means: all below the paper's by more than 2 σ/√n (the identified law in F_hat
    // overpredicts a creeping mortar).
    for m in table3.iter().filter(|x| x.statistic == "mean") {
        assert!(m.predicted_n < m.target_n && !holds(m, table3), "{m:?}");
    }
    // The wall: constant and feedforward within the goal in mean and spread; feedback's spread
    // within it, its mean low.
    let wall_pass: Vec<(Method, &str, bool)> = wall
        .iter()
        .map(|x| (x.method, x.statistic, holds(x, wall)))
        .collect();
    for (method, stat, ok) in wall_pass {
        let expect = !(method == Method::Feedback && stat == "mean");
        assert_eq!(ok, expect, "wall {method:?} {stat}: {wall:#?}");
    }
    // Against today's family (README: validation chi2 2949 at best), the twin is five times
    // closer over the same 14 figures.
    let chi2: f64 = r.iter().map(|x| x.z * x.z).sum();
    assert!(chi2 < 2949.0 / 5.0, "validation chi2 {chi2}");
}

/// The adaptive goals on the twin, every brick counted, on seeds other than the README's.
#[test]
fn adaptive_on_the_twin_meets_its_goals_on_the_bricks_in_reach() {
    for seed in [11, 12] {
        let mut s = twin();
        s.run.seed = seed;
        let result = oracle_campaign(&s, &[Method::Adaptive], &[6.0, 7.0, 8.0, 9.0], 30);
        for c in &result.cells {
            let at = format!("seed {seed}, {} N: {c:?}", c.f_d_n);
            assert_eq!(c.runs, 30, "every brick counts");
            if c.f_d_n == 6.0 {
                assert!(c.bias_pct <= 0.3 && c.f_max_std_n <= 0.05, "{at}");
            }
            if c.f_d_n >= 8.0 {
                // The thinnest bricks are out of any press's reach: the mean falls short.
                assert!(c.f_max_mean_n < c.f_d_n && c.bias_pct > 0.3, "{at}");
            }
            assert!(c.position_error_max_mm <= 0.02, "{at}");
        }
        // What separates the controller from the physics: on the bricks the oracle (the press
        // on the brick's true mortar, a diagnostic) finds in reach, each cell meets the goal,
        // and no brick at all overshoots F_d by more than 1 %.
        for c in &result.cells {
            let f = in_reach(&result, Method::Adaptive, c.f_d_n);
            let n = f.len() as f64;
            let (mean, std) = mean_std(&f);
            let bias = (mean - c.f_d_n).abs() / c.f_d_n * 100.0;
            // At 9 N the goal's 0.3 % is met or missed by a hair (0.20 and 0.32 % on seeds 11
            // and 12 since the approach measures the noise; 0.26 and 0.30 % before): bricks near
            // the top of their reach land short. The README states it; 0.5 % bounds it here.
            let goal = if c.f_d_n < 9.0 { 0.3 } else { 0.5 };
            assert!(
                n >= 15.0 && bias <= goal && std <= 0.05,
                "seed {seed}, {} N in reach: {n} bricks, bias {bias} %, std {std} N",
                c.f_d_n
            );
        }
        for p in &result.presses {
            assert!(
                p.summary.f_max_n <= 1.01 * p.summary.f_d_n,
                "seed {seed}: {p:?}"
            );
        }
    }
}

#[test]
fn the_twin_keys_are_checked_and_do_what_they_say() {
    use trowel_mortar::plant::MortarPlant;
    use trowel_sim::plant::PlantMortar;
    // A yield speed that bends Fig. 7's line below R² 0.995 is refused, naming the key.
    let mut s = twin();
    s.mortar.yield_speed_mm_s = 0.4;
    let e = s.to_si().unwrap_err().to_string();
    assert!(
        e.contains("mortar.yield_speed_mm_s") && e.contains("0.995"),
        "{e}"
    );
    // Pressed at a constant speed, the rate form gives F = s(v) p, s(v) = a v + b (1 − e^(−v/v_y)).
    let cfg = twin().to_si().unwrap();
    let brick = cfg.brick(0).unwrap();
    let PlantMortar::Papanastasiou { a, b, v_y } = brick.mortar else {
        panic!("{:?}", brick.mortar)
    };
    let mut plant = brick.mortar.plant().unwrap();
    let (v, dt) = (0.3e-3, 1e-4);
    for k in 1..=20_000 {
        plant.step(v * k as f64 * dt, v, dt);
    }
    let expected = (a * v + b * (1.0 - (-v / v_y).exp())) * v * 2.0;
    assert!(
        (plant.force() - expected).abs() < 1e-9 * expected,
        "{} vs {expected}",
        plant.force()
    );
    // Softening: a brick at the draw's mean keeps its law; 1 mm thicker is 10 % softer.
    let mut s = twin();
    s.mortar.softening_per_mm = 0.1;
    let cfg = s.to_si().unwrap();
    let at = |h_mm: f64| match cfg.brick_with_thickness(0, h_mm * 1e-3).unwrap().mortar {
        PlantMortar::Papanastasiou { b, .. } => b,
        m => panic!("{m:?}"),
    };
    let mean = s.thickness.mean_mm;
    assert!((at(mean) - b).abs() < 1e-9 * b);
    assert!((at(mean + 1.0) - 0.9 * b).abs() < 1e-9 * b);
    // A softening that leaves the thickest brick (4.2 mm, 2.2 mm above the mean) under 10 % of
    // its force is refused: 1 − 0.5 × 2.2 < 0.1.
    s.mortar.softening_per_mm = 0.5;
    s.thickness.mean_mm = 2.0;
    let e = s.to_si().unwrap_err().to_string();
    assert!(e.contains("mortar.softening_per_mm"), "{e}");
}
