//! Streamed campaigns (issue 12): a time-limited run is exactly the campaign of the bricks it
//! finished, the sink sees every press once in brick order, and the quantiles agree with the
//! exact order statistics of the presses.

use std::ops::ControlFlow;
use trowel_sim::{
    run_campaign, stream_campaign, CampaignSpec, Method, PlantKind, RunOptions, Scenario,
};

fn scenario() -> trowel_sim::SimConfig {
    let mut s = Scenario::default();
    s.run.plant = PlantKind::Axis;
    s.mortar.mismatch = 0.1;
    s.to_si().unwrap()
}

#[test]
fn a_time_limited_campaign_is_the_campaign_of_the_bricks_it_finished() {
    let cfg = scenario();
    let spec = CampaignSpec {
        methods: vec![Method::Feedback, Method::Constant],
        forces_n: vec![7.5, 8.5],
        runs: usize::MAX / 4,
    };
    let mut seen = Vec::new();
    let limits = RunOptions {
        max_seconds: Some(0.5),
        ..RunOptions::default()
    };
    let outcome = stream_campaign(&cfg, &spec, &limits, &trowel_sim::silent, &mut |p| {
        seen.push((p.brick, p.summary.method, p.summary.f_d_n));
        Ok(())
    })
    .unwrap();
    assert!(outcome.partial);
    assert!(outcome.bricks >= 2, "{} bricks in 0.5 s", outcome.bricks);
    // Every press of every finished brick, once, in (brick, method, force) order.
    let expected: Vec<_> = (0..outcome.bricks)
        .flat_map(|b| {
            spec.methods
                .iter()
                .flat_map(move |&m| [7.5, 8.5].into_iter().map(move |f| (b, m, f)))
        })
        .collect();
    assert_eq!(seen, expected);
    // The partial statistics are those of a campaign of exactly those bricks.
    let prefix = CampaignSpec {
        runs: outcome.bricks as usize,
        ..spec.clone()
    };
    let whole = run_campaign(
        &cfg,
        &prefix,
        &trowel_sim::RunOptions::SUMMARIES,
        &trowel_sim::silent,
    )
    .unwrap();
    assert_eq!(
        serde_json::to_string(&outcome.cells).unwrap(),
        serde_json::to_string(&whole.cells).unwrap()
    );
}

/// A stop after the 50th press.
fn stop_at_50(done: usize) -> ControlFlow<()> {
    if done >= 50 {
        ControlFlow::Break(())
    } else {
        ControlFlow::Continue(())
    }
}

/// `spec` streamed on `cfg` with no time limit and no sink, until `progress` stops it.
fn until_stopped(
    cfg: &trowel_sim::SimConfig,
    spec: &CampaignSpec,
    progress: &(dyn Fn(usize, usize) -> ControlFlow<()> + Sync),
) -> trowel_sim::CampaignOutcome {
    stream_campaign(cfg, spec, &RunOptions::default(), progress, &mut |_| Ok(())).unwrap()
}

#[test]
fn a_stop_from_progress_ends_partial_and_a_bad_limit_is_refused() {
    let cfg = scenario();
    let spec = CampaignSpec {
        methods: vec![Method::Constant],
        forces_n: vec![8.0],
        runs: 10_000,
    };
    let outcome = until_stopped(&cfg, &spec, &|done, _| stop_at_50(done));
    // One press per brick: the 50 presses done when the stop came include one of brick 49 or
    // later, and every brick below the highest finished one is finished too.
    assert!(
        outcome.partial && outcome.bricks >= 50 && outcome.bricks < 10_000,
        "{} bricks",
        outcome.bricks
    );
    let bad = RunOptions {
        max_seconds: Some(-1.0),
        ..RunOptions::default()
    };
    assert!(stream_campaign(&cfg, &spec, &bad, &trowel_sim::silent, &mut |_| Ok(())).is_err());
}

#[test]
fn a_stop_keeps_the_bricks_finished_behind_a_stalled_worker() {
    // One worker stalls inside its first brick until the other has raised the stop, as a
    // preempted thread on a loaded machine does. The bricks the other finished are kept: the
    // stalled brick is below them, so it is finished rather than cut.
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};
    let cfg = scenario();
    let spec = CampaignSpec {
        methods: vec![Method::Constant],
        forces_n: vec![7.5, 8.5],
        runs: 10_000,
    };
    let (raised, gave_up) = (AtomicBool::new(false), AtomicBool::new(false));
    let stall_then_stop_at_50 = |done: usize, _: usize| {
        if done == 1 {
            let give_up = Instant::now() + Duration::from_secs(30);
            while !raised.load(Ordering::Acquire) {
                if Instant::now() >= give_up {
                    gave_up.store(true, Ordering::Release);
                    break;
                }
                std::thread::sleep(Duration::from_millis(1));
            }
        }
        if done >= 50 {
            raised.store(true, Ordering::Release);
        }
        stop_at_50(done)
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let outcome = pool.install(|| until_stopped(&cfg, &spec, &stall_then_stop_at_50));
    // Without a second worker the stalled one would press all 50 itself, and test nothing.
    assert!(
        !gave_up.load(Ordering::Acquire),
        "no other worker raised the stop in 30 s"
    );
    // Press 1 is the stalled brick's first; the other worker's 49 fill 24 bricks and one
    // press of a 25th, which the stop cuts. A stop that cut the stalled brick kept 0 or 1.
    assert!(
        outcome.partial && outcome.bricks >= 25 && outcome.bricks < 10_000,
        "{} bricks",
        outcome.bricks
    );
}

#[test]
fn the_quantiles_agree_with_the_exact_order_statistics() {
    let cfg = scenario();
    let spec = CampaignSpec {
        methods: vec![Method::Constant],
        forces_n: vec![8.0],
        runs: 300,
    };
    let r = run_campaign(
        &cfg,
        &spec,
        &trowel_sim::RunOptions::SUMMARIES,
        &trowel_sim::silent,
    )
    .unwrap();
    let mut f: Vec<f64> = r.presses.iter().map(|p| p.summary.f_max_n).collect();
    f.sort_by(f64::total_cmp);
    let exact = |q: f64| f[(q * (f.len() - 1) as f64).floor() as usize];
    let c = &r.cells[0];
    for (q, got) in [
        (0.5, c.f_max_p50_n),
        (0.95, c.f_max_p95_n),
        (0.99, c.f_max_p99_n),
    ] {
        assert!(
            (got - exact(q)).abs() <= 0.005 * exact(q),
            "q {q}: {got} against {}",
            exact(q)
        );
    }
}

#[test]
fn a_shared_setup_is_built_once_per_configuration_and_presses_the_same() {
    use trowel_sim::{stream_campaign_bricks, stream_campaign_bricks_with, CampaignSetup};
    let cfg = scenario();
    let methods = [Method::Adaptive, Method::Feedback];
    let spec = CampaignSpec {
        methods: methods.to_vec(),
        forces_n: vec![8.0],
        runs: 1, // a chunk presses its own range of bricks
    };
    let first = CampaignSetup::shared(&cfg, &methods, false).unwrap();
    // Equal content (another value built the same way) finds it; any changed key does not.
    let again = CampaignSetup::shared(&scenario(), &methods, false).unwrap();
    assert!(std::sync::Arc::ptr_eq(&first, &again));
    let mut other = Scenario::default();
    other.run.plant = PlantKind::Axis;
    other.mortar.mismatch = 0.1 + 1e-12;
    let other = CampaignSetup::shared(&other.to_si().unwrap(), &methods, false).unwrap();
    assert!(!std::sync::Arc::ptr_eq(&first, &other));
    assert!(first.probe.is_none());
    let probed = CampaignSetup::shared(&cfg, &methods, true).unwrap();
    assert!(probed.probe.is_some() && !std::sync::Arc::ptr_eq(&first, &probed));
    // A chunk on the shared setup gives the presses a fresh one gives, bit for bit.
    let chunk = |with: Option<&CampaignSetup>| {
        let mut rows = Vec::new();
        let mut sink = |p: trowel_sim::CampaignPress| {
            rows.push(serde_json::to_string(&p.summary).unwrap());
            Ok(())
        };
        match with {
            Some(s) => stream_campaign_bricks_with(
                &cfg,
                s,
                &spec,
                5..9,
                &RunOptions::SUMMARIES,
                &trowel_sim::silent,
                &mut sink,
            ),
            None => stream_campaign_bricks(
                &cfg,
                &spec,
                5..9,
                &RunOptions::SUMMARIES,
                &trowel_sim::silent,
                &mut sink,
            ),
        }
        .unwrap();
        rows
    };
    assert_eq!(chunk(Some(&first)), chunk(None));
}
