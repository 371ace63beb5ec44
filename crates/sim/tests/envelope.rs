//! The robustness envelope (`trowel sweep envelope`): its grid is the Cartesian product of its
//! axes, last axis fastest, each point's cells are the campaign on the scenario with those keys
//! set, and a bad value is refused, naming its key, before anything runs.

use serde_json::json;
use std::ops::ControlFlow;
use trowel_sim::envelope::{run_envelope, Envelope, EnvelopeAxis};
use trowel_sim::{run_campaign, CampaignSpec, Method, PlantKind, Scenario};

fn envelope(axes: Vec<(&str, Vec<serde_json::Value>)>) -> Envelope {
    Envelope {
        axes: axes
            .into_iter()
            .map(|(key, values)| EnvelopeAxis {
                key: key.into(),
                values,
            })
            .collect(),
        campaign: CampaignSpec {
            methods: vec![Method::Feedback, Method::Adaptive],
            forces_n: vec![6.0, 8.0],
            runs: 4,
        },
        oracle_reach: false,
    }
}

fn base() -> Scenario {
    let mut s = Scenario::named("twin").unwrap();
    s.run.plant = PlantKind::Axis;
    s
}

/// The envelope's campaign run alone on `s`, to compare a point's cells with.
fn campaign_of(
    s: &Scenario,
    env: &Envelope,
    options: &trowel_sim::RunOptions,
) -> trowel_sim::CampaignResult {
    run_campaign(
        &s.to_si().unwrap(),
        &env.campaign,
        options,
        &trowel_sim::silent,
    )
    .unwrap()
}

#[test]
fn each_point_is_the_campaign_with_its_keys_set() {
    let env = envelope(vec![
        ("mortar.mismatch", vec![json!(0.0), json!(0.2)]),
        (
            "controller_sensor_delay_ms",
            vec![json!(0.0), json!(2.0), json!(4.0)],
        ),
    ]);
    let points = env.points();
    assert_eq!(points.len(), 6);
    assert_eq!(
        points[1],
        vec![json!(0.0), json!(2.0)],
        "the last axis fastest"
    );
    assert_eq!(points[3], vec![json!(0.2), json!(0.0)]);
    let rows = run_envelope(&base(), &env, &trowel_sim::silent).unwrap();
    assert_eq!(rows.len(), 6);
    let mut s = base();
    s.mortar.mismatch = 0.2;
    s.controller.sensor_delay_ms = Some(4.0);
    let alone = campaign_of(&s, &env, &trowel_sim::RunOptions::SUMMARIES);
    assert_eq!(rows[5].point, vec![json!(0.2), json!(4.0)]);
    assert_eq!(rows[5].cells, alone.cells);
    assert!(rows
        .iter()
        .all(|r| r.cells.len() == 4 && r.cells.iter().all(|c| c.runs == 4)));
}

#[test]
fn with_the_oracle_every_cell_carries_the_campaigns_bound_and_the_same_presses() {
    let mut env = envelope(vec![("mortar.mismatch", vec![json!(0.3)])]);
    let plain = run_envelope(&base(), &env, &trowel_sim::silent).unwrap();
    env.oracle_reach = true;
    let probed = run_envelope(&base(), &env, &trowel_sim::silent).unwrap();
    let mut s = base();
    s.mortar.mismatch = 0.3;
    let alone = campaign_of(&s, &env, &trowel_sim::RunOptions::ORACLE);
    assert_eq!(probed[0].cells, alone.cells);
    for (p, q) in plain[0].cells.iter().zip(&probed[0].cells) {
        assert!(p.oracle_bound.is_none() && q.oracle_bound.is_some());
        // A diagnostic: the presses, so the statistics, are the same either way.
        assert_eq!(
            (p.f_max_mean_n, p.f_max_std_n),
            (q.f_max_mean_n, q.f_max_std_n)
        );
    }
}

#[test]
fn a_bad_point_is_refused_before_anything_runs() {
    let env = envelope(vec![("mortar.mismatch", vec![json!(0.1), json!(0.95)])]);
    let ran = std::sync::atomic::AtomicUsize::new(0);
    let e = run_envelope(&base(), &env, &|n, _| {
        ran.fetch_max(n, std::sync::atomic::Ordering::Relaxed);
        ControlFlow::Continue(())
    })
    .unwrap_err()
    .to_string();
    assert!(e.contains("mortar.mismatch") && e.contains("0.95"), "{e}");
    assert_eq!(ran.into_inner(), 0, "nothing ran");
    let e = run_envelope(
        &base(),
        &envelope(vec![("no_such_key", vec![json!(1)])]),
        &trowel_sim::silent,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("no_such_key"), "{e}");
    let e = run_envelope(&base(), &envelope(vec![]), &trowel_sim::silent)
        .unwrap_err()
        .to_string();
    assert!(e.contains("--grid"), "{e}");
    // The report names one plant: a grid over it is refused.
    let plants = envelope(vec![("plant", vec![json!("axis"), json!("arm")])]);
    let e = run_envelope(&base(), &plants, &trowel_sim::silent)
        .unwrap_err()
        .to_string();
    assert!(e.contains("--plant"), "{e}");
}
