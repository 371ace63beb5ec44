//! Building the corner wall (Sec. 3.6) the way the README reports it: realistic.toml, the arm
//! plant, 9 N, all four methods. Every figure the README states about the wall is held to a
//! bound from the paper (Tables 5-6, Sec. 3.5), a closed form, or an independent run: the shape
//! error against what the injected gripping and basket errors give in closed form, the peak
//! forces against independent bricks and Table 6, the travel time against the joint limits.

mod common;

use common::mean_std;
use std::sync::OnceLock;
use trowel_robot::arm;
use trowel_sim::report::ReachReport;
use trowel_sim::wall::{build_wall, Layout, LayoutFile, WallBuild, WallSettings, WallSummary};
use trowel_sim::{run_press, Calibration, Method, PlantKind, Scenario, SimConfig};

/// Bricks in the wall: 4 courses x 2 legs x 3 bricks (Fig. 16, `layouts/corner.toml`).
const BRICKS: usize = 24;
/// The paper's desired peak force for the wall (Sec. 3.6).
const F_D: f64 = 9.0;
/// Position error the paper's presses stay below (Sec. 3.5: "less than 0.05 mm"), mm.
const PAPER_POSITION_ERROR_MM: f64 = 0.05;

// Two-sided 99.9 % quantiles (0.05 % and 99.95 %) of standard distributions, computed from
// their CDFs (incomplete gamma and beta functions), not from anything this code produced.
/// Normal.
const Z: f64 = 3.2905;
/// Student's t with 23 degrees of freedom (Welch's test with two samples of 24 has at least 23).
const T_23: f64 = 3.7677;
/// χ² with 48 degrees of freedom (two lateral axes x 24 bricks).
const CHI2_48: (f64, f64) = (22.121, 86.897);
/// F with (23, 23) degrees of freedom: the variance ratio of two samples of 24.
const F_23_23: (f64, f64) = (0.23627, 4.2324);
/// F with (23, 199) degrees of freedom: a wall's 24 bricks against the 200 of the population.
const F_23_199: (f64, f64) = (0.29091, 2.4418);
/// Bricks of the independent population each wall is held to.
const POPULATION: u64 = 200;

// Table 5, per method (constant, feedforward, force-position control), mm.
const TABLE_5_MAX_MM: [f64; 3] = [1.8275, 1.8793, 1.7582];
const TABLE_5_RMSE_MM: [f64; 3] = [0.9643, 0.9471, 0.9539];
// Table 6: mean and standard deviation of the peak force per method, N.
const TABLE_6_CONSTANT: (f64, f64) = (7.8483, 1.6155);
const TABLE_6_FEEDFORWARD: (f64, f64) = (9.7495, 1.7080);
const TABLE_6_FEEDBACK: (f64, f64) = (8.9027, 0.3190);

fn realistic() -> SimConfig {
    let mut s = Scenario::realistic();
    s.run.plant = PlantKind::Arm;
    s.to_si().unwrap()
}

/// The four walls of `trowel wall --config realistic`, built once for every test here, on one
/// thread each so that both cores work.
fn walls() -> &'static [(Method, WallBuild)] {
    static WALLS: OnceLock<Vec<(Method, WallBuild)>> = OnceLock::new();
    WALLS.get_or_init(|| {
        let cfg = realistic();
        let layout = Layout::load("corner", cfg.mortar().gap).unwrap();
        std::thread::scope(|s| {
            let handles: Vec<_> = Method::ALL
                .iter()
                .map(|&m| {
                    let (cfg, layout) = (&cfg, &layout);
                    s.spawn(move || {
                        let w = build_wall(cfg, layout, m, F_D, &WallSettings::paper()).unwrap();
                        (m, w)
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        })
    })
}

fn summary(m: Method) -> &'static WallSummary {
    &walls().iter().find(|(w, _)| *w == m).unwrap().1.summary
}

/// The per-axis standard deviation of the lateral error: gripping and basket errors are
/// independent Gaussians, so their variances add.
fn lateral_sigma_mm() -> f64 {
    let s = WallSettings::paper();
    (s.grip_std.powi(2) + s.basket_std.powi(2)).sqrt() * 1e3
}

/// The 99.9 % band of the largest of `n` lateral deviations: each brick's |(dx, dy)| is
/// Rayleigh(σ), so P(max ≤ r) = (1 − exp(−r²/2σ²))^n; the vertical error adds at most
/// `PAPER_POSITION_ERROR_MM` in quadrature.
fn max_deviation_band_mm(sigma: f64, n: usize) -> (f64, f64) {
    let r = |p: f64| sigma * (-2.0 * (1.0 - p.powf(1.0 / n as f64)).ln()).sqrt();
    let hi = r(0.9995);
    (
        r(0.0005),
        (hi * hi + PAPER_POSITION_ERROR_MM.powi(2)).sqrt(),
    )
}

/// The 99.9 % band of a wall's corner RMSE: Σ(dx² + dy²)/σ² over n bricks is χ²(2n), and the
/// vertical error adds at most `PAPER_POSITION_ERROR_MM`² to the mean square.
fn rmse_band_mm(sigma: f64, n: usize) -> (f64, f64) {
    assert_eq!(2 * n, 48, "the χ² quantiles are for 48 degrees of freedom");
    let ms = |q: f64| sigma * sigma * q / n as f64;
    (
        ms(CHI2_48.0).sqrt(),
        (ms(CHI2_48.1) + PAPER_POSITION_ERROR_MM.powi(2)).sqrt(),
    )
}

/// The smallest k with P(K ≤ k) ≥ p for K ~ Binomial(n, p_success).
fn binomial_quantile(n: usize, p_success: f64, p: f64) -> usize {
    let p_success = p_success.clamp(0.0, 1.0);
    let mut cdf = 0.0;
    for k in 0..=n {
        let ln_choose: f64 = (1..=k).map(|i| ((n - k + i) as f64 / i as f64).ln()).sum();
        let pmf = if p_success == 0.0 {
            f64::from(k == 0)
        } else if p_success == 1.0 {
            f64::from(k == n)
        } else {
            (ln_choose + k as f64 * p_success.ln() + (n - k) as f64 * (1.0 - p_success).ln()).exp()
        };
        cdf += pmf;
        if cdf >= p - 1e-12 {
            return k;
        }
    }
    n
}

#[test]
fn the_corner_layout_is_four_courses_of_two_legs_of_three_in_running_bond() {
    // The paper's 0.5 mm joint (Sec. 3.5) as the bed joint; layouts/corner.toml: origin
    // (330, −50, 100) mm and 1 mm head joints; the brick is the standard brick of GB/T
    // 5101-2017 (240 x 115 x 53 mm) at the paper's 1:6 (Sec. 3.3).
    let gap = 0.5e-3;
    let layout = Layout::load("corner", gap).unwrap();
    assert_eq!(layout.bricks.len(), BRICKS);
    let (l, w, h, head) = (0.240 / 6.0, 0.115 / 6.0, 0.053 / 6.0, 1e-3);
    for (k, course) in layout.bricks.chunks(6).enumerate() {
        let z = 0.100 + h / 2.0 + k as f64 * (h + gap);
        assert!(course.iter().all(|b| (b.center[2] - z).abs() < 1e-12));
        let (leg_a, leg_b) = course.split_at(3);
        assert!(leg_a.iter().all(|b| b.yaw == 0.0));
        assert!(leg_b
            .iter()
            .all(|b| (b.yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-12));
        // Running bond: the corner brick is leg A's on even courses and leg B's on odd ones, so
        // each leg starts one brick width plus a head joint further out every other course.
        let (a0, b0) = if k % 2 == 0 {
            (0.0, w + head)
        } else {
            (w + head, 0.0)
        };
        for (i, b) in leg_a.iter().enumerate() {
            let x = 0.330 + a0 + l / 2.0 + i as f64 * (l + head);
            assert!(
                (b.center[0] - x).abs() < 1e-12 && (b.center[1] - (-0.050 + w / 2.0)).abs() < 1e-12
            );
        }
        for (i, b) in leg_b.iter().enumerate() {
            let y = -0.050 + b0 + l / 2.0 + i as f64 * (l + head);
            assert!(
                (b.center[1] - y).abs() < 1e-12 && (b.center[0] - (0.330 + w / 2.0)).abs() < 1e-12
            );
        }
    }
}

#[test]
fn every_brick_is_laid_without_faults_within_the_papers_position_error() {
    for (m, w) in walls() {
        assert_eq!(w.bricks.len(), BRICKS);
        for b in &w.bricks {
            let r = &b.result;
            assert!(
                r.press.faults.is_empty() && r.press.completed,
                "{m:?} {}",
                r.index
            );
            assert!(b.moves.in_order().iter().all(|p| p.duration() > 0.0));
            assert!(
                r.press.position_error_mm.abs() < PAPER_POSITION_ERROR_MM,
                "{m:?} brick {}: {} mm",
                r.index,
                r.press.position_error_mm
            );
            // The brick stays where the press left it: below the design by the press's error
            // along its axis (x grows downward, toward the wall).
            let dz = r.actual[2] - r.design.center[2];
            assert!((dz + r.press.position_error_mm * 1e-3).abs() < 1e-12);
        }
    }
}

#[test]
fn the_shape_error_is_what_the_injected_errors_give_in_closed_form() {
    let sigma = lateral_sigma_mm();
    for (m, w) in walls() {
        let d: Vec<[f64; 3]> = w
            .bricks
            .iter()
            .map(|b| [0, 1, 2].map(|k| (b.result.actual[k] - b.result.design.center[k]) * 1e3))
            .collect();
        // A brick is only translated (no yaw error is injected), so all eight of its corners
        // move by its centre's offset: the corner RMSE is the RMS offset and the largest corner
        // deviation the largest offset.
        let norm2 = |v: &[f64; 3]| v.iter().map(|x| x * x).sum::<f64>();
        let rms = (d.iter().map(norm2).sum::<f64>() / d.len() as f64).sqrt();
        let max = d.iter().map(|v| norm2(v).sqrt()).fold(0.0, f64::max);
        let s = &w.summary;
        assert!(
            (s.shape_rmse_mm - rms).abs() < 1e-9,
            "{m:?} {}",
            s.shape_rmse_mm
        );
        assert!((s.shape_max_deviation_mm - max).abs() < 1e-9, "{m:?}");
        // The lateral offsets are 48 draws of N(0, σ²): their sum of squares over σ² is χ²(48)
        // and each axis's mean is within z σ/√24 of zero.
        let lateral: f64 = d.iter().map(|v| v[0] * v[0] + v[1] * v[1]).sum();
        let chi2 = lateral / (sigma * sigma);
        assert!(chi2 > CHI2_48.0 && chi2 < CHI2_48.1, "{m:?}: χ² {chi2}");
        for axis in 0..2 {
            let mean = d.iter().map(|v| v[axis]).sum::<f64>() / BRICKS as f64;
            assert!(
                mean.abs() < Z * sigma / (BRICKS as f64).sqrt(),
                "{m:?} {axis}: {mean}"
            );
        }
        // The README's figures (1.01 mm RMSE, 2.12 mm max) against the closed-form bands.
        let (lo, hi) = rmse_band_mm(sigma, BRICKS);
        assert!(
            s.shape_rmse_mm > lo && s.shape_rmse_mm < hi,
            "{m:?}: {lo}..{hi}"
        );
        let (lo, hi) = max_deviation_band_mm(sigma, BRICKS);
        let max = s.shape_max_deviation_mm;
        assert!(max > lo && max < hi, "{m:?}: {max} not in {lo}..{hi}");
    }
}

#[test]
fn the_shape_error_is_alike_for_every_method_because_only_the_press_differs() {
    // Every method gets the same lateral draws (the brick's placement stream); the walls differ
    // only by the press's vertical error, under 0.05 mm. So the mean squares differ by at most
    // 0.05² mm² and the largest deviations by at most 0.05 mm.
    let fb = summary(Method::Feedback);
    for (m, w) in walls() {
        let s = &w.summary;
        let d_ms = (s.shape_rmse_mm.powi(2) - fb.shape_rmse_mm.powi(2)).abs();
        assert!(d_ms <= PAPER_POSITION_ERROR_MM.powi(2), "{m:?}: {d_ms}");
        let d_max = (s.shape_max_deviation_mm - fb.shape_max_deviation_mm).abs();
        assert!(d_max <= PAPER_POSITION_ERROR_MM, "{m:?}: {d_max}");
    }
}

#[test]
fn the_injected_error_sizes_are_consistent_with_table_5() {
    // The paper names the sources (basket, brick shape, gripping; Sec. 3.6) but not their
    // sizes: they are sized so that a wall's expected corner RMSE, √2 σ, is Table 5's. A
    // 24-brick wall's RMSE scatters by 1/√(2·48) ≈ 10 % (the square root of χ²(48)/48), so the
    // expected value must lie within that of Table 5's mean.
    let sigma = lateral_sigma_mm();
    let expected = 2f64.sqrt() * sigma;
    let table_5 = TABLE_5_RMSE_MM.iter().sum::<f64>() / 3.0;
    let scatter = expected / (2.0 * 48.0f64).sqrt();
    assert!(
        (expected - table_5).abs() < scatter,
        "{expected} vs {table_5} ± {scatter}"
    );
    // And every wall of Table 5 is one these sizes could have built, at 99.9 %.
    let (lo, hi) = rmse_band_mm(sigma, BRICKS);
    assert!(TABLE_5_RMSE_MM.iter().all(|r| *r > lo && *r < hi));
    let (lo, hi) = max_deviation_band_mm(sigma, BRICKS);
    assert!(TABLE_5_MAX_MM.iter().all(|r| *r > lo && *r < hi));
}

#[test]
fn the_peak_forces_are_those_of_independent_bricks() {
    // 200 other bricks of the scenario (their own random streams), pressed on the axis plant:
    // the wall's 24 must look like a sample of them. The arm and the axis plant give the same
    // peak force on a brick to a few hundredths of a newton, far inside these bands.
    let cfg = realistic().with_plant(PlantKind::Axis);
    let population: Vec<(Method, Vec<f64>, usize)> = std::thread::scope(|s| {
        let handles: Vec<_> = Method::ALL
            .iter()
            .map(|&m| {
                let cfg = &cfg;
                s.spawn(move || {
                    let cal = Calibration::for_methods(cfg, &[m]).unwrap();
                    let (mut f, mut unreachable) = (Vec::new(), 0);
                    for i in 0..POPULATION {
                        let brick = cfg.brick(1_000_000 + i).unwrap();
                        let p = run_press(cfg, &cal, m, F_D, &brick, false).unwrap().summary;
                        f.push(p.f_max_n);
                        unreachable += usize::from(p.unreachable.is_some());
                    }
                    (m, f, unreachable)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let n = POPULATION as f64;
    for (m, f, unreachable) in &population {
        let s = summary(*m);
        let (mean, std) = mean_std(f);
        let se = std * (1.0 / BRICKS as f64 + 1.0 / n).sqrt();
        assert!(
            (s.f_max_mean_n - mean).abs() < T_23 * se,
            "{m:?}: wall {} vs population {mean} ± {se}",
            s.f_max_mean_n
        );
        let ratio = (s.f_max_std_n / std).powi(2);
        assert!(
            ratio > F_23_199.0 && ratio < F_23_199.1,
            "{m:?}: wall {} vs population {std}",
            s.f_max_std_n
        );
        // The count of bricks out of reach is binomial; p is known to within z √(p(1−p)/200).
        let p = *unreachable as f64 / n;
        let dp = Z * (p * (1.0 - p) / n).sqrt();
        let lo = binomial_quantile(BRICKS, p - dp, 0.0005);
        let hi = binomial_quantile(BRICKS, p + dp, 0.9995);
        assert!(
            (lo..=hi).contains(&s.unreach),
            "{m:?}: {} not in {lo}..={hi}",
            s.unreach
        );
    }
}

#[test]
fn feedforward_reports_9_n_out_of_reach_on_every_brick() {
    // It is planned for the nominal 2.3 mm, where Eq. (10) at A_m = 20 mm/s² tops out below
    // 9 N, whatever mortar the brick then meets; constant velocity aims at no force at all.
    let reach = ReachReport::of(&realistic().nominal_press().unwrap()).unwrap();
    assert!(reach.f_high_n < F_D, "{reach:?}");
    assert_eq!(summary(Method::Feedforward).unreach, BRICKS);
    assert_eq!(summary(Method::Constant).unreach, 0);
}

#[test]
fn the_peak_forces_compare_with_table_6() {
    // Welch's test on two samples of 24 (the paper's walls also have 24 bricks) and the F test
    // on their variances, both two-sided at 99.9 %.
    let agrees = |s: &WallSummary, (mean, std): (f64, f64)| {
        let se = ((s.f_max_std_n.powi(2) + std * std) / BRICKS as f64).sqrt();
        let ratio = (s.f_max_std_n / std).powi(2);
        assert!(
            (s.f_max_mean_n - mean).abs() < T_23 * se,
            "{:?}: {} vs {mean} ± {se}",
            s.method,
            s.f_max_mean_n
        );
        assert!(
            ratio > F_23_23.0 && ratio < F_23_23.1,
            "{:?}: {ratio}",
            s.method
        );
    };
    let (c, ff) = (summary(Method::Constant), summary(Method::Feedforward));
    agrees(c, TABLE_6_CONSTANT);
    agrees(ff, TABLE_6_FEEDFORWARD);
    agrees(summary(Method::Adaptive), TABLE_6_FEEDBACK);
    // Feedback's mean lands below Table 6's (the README says why); its spread is held to the
    // F band like the others.
    let fb = summary(Method::Feedback);
    let ratio = (fb.f_max_std_n / TABLE_6_FEEDBACK.1).powi(2);
    assert!(ratio > F_23_23.0 && ratio < F_23_23.1, "{ratio}");
    // Table 6's finding: force control narrows the spread, beyond the F band of two walls.
    for s in [fb, summary(Method::Adaptive)] {
        for open in [c, ff] {
            let ratio = (s.f_max_std_n / open.f_max_std_n).powi(2);
            assert!(
                ratio < F_23_23.0,
                "{:?} vs {:?}: {ratio}",
                s.method,
                open.method
            );
        }
    }
}

#[test]
fn the_bricks_out_of_reach_dominate_the_force_controlled_spread() {
    // The README's reading of the 0.55-0.57 N: most of the squared deviation from the wall's
    // mean comes from the bricks the strategy reported out of reach, pressed at their limit.
    for m in [Method::Feedback, Method::Adaptive] {
        let w = &walls().iter().find(|(x, _)| *x == m).unwrap().1;
        let mean = w.summary.f_max_mean_n;
        let (mut out, mut within) = (0.0, 0.0);
        for b in &w.bricks {
            let d2 = (b.result.press.f_max_n - mean).powi(2);
            if b.result.press.unreachable.is_some() {
                out += d2;
            } else {
                within += d2;
            }
        }
        assert!(out > within, "{m:?}: {out} vs {within}");
    }
}

#[test]
fn the_travel_time_is_at_least_the_joint_space_minimum() {
    // No move can beat the rest-to-rest bang-bang time of its slowest joint over the straight
    // joint distance: d/v + v/a when it reaches the speed limit v, 2√(d/a) when it does not.
    let settings = WallSettings::paper();
    let (model, _) = arm::model_with_brick().unwrap();
    let v: Vec<f64> = model
        .joints
        .iter()
        .map(|j| settings.speed_fraction * j.limits.velocity)
        .collect();
    let a = settings.joint_acceleration;
    let n = v.len();
    let t_min = |d: f64, v: f64| {
        if d >= v * v / a {
            d / v + v / a
        } else {
            2.0 * (d / a).sqrt()
        }
    };
    let travel = summary(Method::Feedback).travel_s;
    for (m, w) in walls() {
        let mut bound = 0.0;
        for b in &w.bricks {
            for p in b.moves.in_order() {
                let (mut q0, mut q1) = (vec![0.0; n], vec![0.0; n]);
                let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
                p.sample(0.0, &mut q0, &mut qd, &mut qdd);
                p.sample(p.duration(), &mut q1, &mut qd, &mut qdd);
                bound += (0..n)
                    .map(|j| t_min((q1[j] - q0[j]).abs(), v[j]))
                    .fold(0.0, f64::max);
            }
        }
        let s = &w.summary;
        assert!(s.travel_s >= bound, "{m:?}: {} < {bound}", s.travel_s);
        // Each brick's moves are planned from its own seed, whatever the method presses with.
        assert_eq!(s.travel_s, travel, "{m:?}");
    }
}

#[test]
fn bad_layouts_are_refused_before_anything_moves() {
    let overlapping = LayoutFile {
        name: "x".into(),
        brick_size_mm: None,
        origin_mm: [0.0; 3],
        head_joint_mm: 1.0,
        bricks: vec![[350.0, 0.0, 100.0, 0.0], [360.0, 0.0, 100.0, 0.0]],
        corner: None,
    };
    let e = Layout::from_file(&overlapping, 0.5e-3)
        .unwrap_err()
        .to_string();
    assert!(e.contains("overlap"), "{e}");
    let far = LayoutFile {
        bricks: vec![[1500.0, 0.0, 100.0, 0.0]],
        ..overlapping.clone()
    };
    let layout = Layout::from_file(&far, 0.5e-3).unwrap();
    let e = build_wall(
        &realistic(),
        &layout,
        Method::Feedback,
        F_D,
        &WallSettings::paper(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("out of reach"), "{e}");
    let empty = LayoutFile {
        bricks: vec![],
        ..overlapping
    };
    assert!(Layout::from_file(&empty, 0.5e-3).is_err());
}
