//! The README's figures about why feedback lands low on realistic.toml, and its mismatch sweep,
//! every brick counted, each run here and held to the figure the README states (its last
//! digit's half-width). They are the simulator's own results, stated as such in the README; what
//! this adds is that the README cannot drift from them, and that the claims they support (the
//! sensor chain does not make feedback land low; adaptive errs and spreads less) stay true.

use trowel_sim::{run_campaign, CampaignSpec, CellStats, Method, PlantKind, Scenario};

fn cell(s: Scenario, method: Method) -> CellStats {
    let spec = CampaignSpec {
        methods: vec![method],
        forces_n: vec![8.0],
        runs: 20,
    };
    let cfg = s.to_si().unwrap();
    run_campaign(
        &cfg,
        &spec,
        &trowel_sim::RunOptions::SUMMARIES,
        &trowel_sim::silent,
    )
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

/// "Measured on the axis plant at 8 N without mismatch, every brick counted: 4.1 % low with a
/// 0.30 N spread on realistic.toml, 4.3 % low with the delay and filter taken out; with the
/// relaxation taken out, 6.6 % high with a 1.02 N spread."
#[test]
fn feedback_lands_low_whatever_the_sensor_chain() {
    use trowel_sim::scenario::PlantMortarKind;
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
    assert!(
        base.f_max_mean_n < 8.0 && direct.f_max_mean_n < 8.0,
        "{base:?} {direct:?}"
    );
    assert!(elastic.f_max_mean_n > 8.0, "{elastic:?}");
    assert!((4.05..4.15).contains(&base.bias_pct), "realistic: {base:?}");
    assert!(
        (0.295..0.305).contains(&base.f_max_std_n),
        "realistic: {base:?}"
    );
    assert!(
        (4.25..4.35).contains(&direct.bias_pct),
        "no delay or filter: {direct:?}"
    );
    assert!(
        (6.55..6.65).contains(&elastic.bias_pct),
        "no relaxation: {elastic:?}"
    );
    assert!(
        (1.015..1.025).contains(&elastic.f_max_std_n),
        "no relaxation: {elastic:?}"
    );
    // The claim: the sensor chain does not make it land low (taking it out changes < 0.5 %).
    assert!(
        (direct.bias_pct - base.bias_pct).abs() < 0.5,
        "{base:?} {direct:?}"
    );
}

/// "Feedback's bias stays at 4.1-4.5 % while its spread grows from 0.30 N to 0.76 N and its
/// mean absolute error from 4.1 % to 7.0 %; the adaptive controller's spread grows from 0.26 N
/// to 0.62 N and its mean absolute error from 1.0 % to 2.7 %" (arm plant, 8 N, 20 bricks).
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
    assert!((4.05..4.15).contains(&f0.bias_pct), "{f0:?}");
    assert!((4.5..4.6).contains(&f30.bias_pct), "{f30:?}");
    assert!((0.295..0.305).contains(&f0.f_max_std_n), "{f0:?}");
    assert!((0.755..0.765).contains(&f30.f_max_std_n), "{f30:?}");
    assert!((4.05..4.15).contains(&f0.mae_pct) && (6.95..7.05).contains(&f30.mae_pct));
    let (a0, a30) = (at(0.0, Method::Adaptive), at(0.3, Method::Adaptive));
    assert!((0.255..0.265).contains(&a0.f_max_std_n), "{a0:?}");
    assert!((0.615..0.625).contains(&a30.f_max_std_n), "{a30:?}");
    assert!((0.95..1.05).contains(&a0.mae_pct) && (2.65..2.75).contains(&a30.mae_pct));
    // At every end the adaptive controller errs and spreads less than feedback.
    for (a, f) in [(&a0, &f0), (&a30, &f30)] {
        assert!(a.mae_pct < f.mae_pct && a.f_max_std_n < f.f_max_std_n);
    }
}

/// "A Herschel-Bulkley law (b_y + k v^m) p that reproduces the identified law over Fig. 7's
/// speeds (R² ≥ 99.5 %) needs m ≥ 0.69, and then gives s(8 mm/s) / s(0.2 mm/s) at most 1.745,
/// against 1.72 for the linear law": the least-squares match over a fine grid of exponents.
#[test]
fn a_rate_law_through_fig_7_cannot_widen_the_reach() {
    use trowel_mortar::{HerschelBulkley, Identified};
    let id = Identified::<f64>::PAPER;
    let s = |v: f64| id.a() * v + id.b();
    let linear = s(8e-3) / s(0.2e-3);
    assert!((linear - 1.72).abs() < 0.005, "{linear}");
    let (mut best, mut m_min) = (0.0, f64::INFINITY);
    for i in 1..=10_000 {
        let m = i as f64 / 10_000.0;
        let Ok(hb) = HerschelBulkley::matched(&id, m) else {
            continue; // a negative yield part is no squeeze flow
        };
        if hb.r_squared(&id) < 0.995 {
            continue;
        }
        m_min = m_min.min(m);
        best = f64::max(best, hb.stiffness(8e-3) / hb.stiffness(0.2e-3));
    }
    assert!((m_min - 0.69).abs() < 0.005, "{m_min}");
    assert!((best - 1.745).abs() < 0.001, "{best}");
}
