//! The MCAP log read back with the `mcap` reader: counts, monotonic log times, a schema on every
//! channel (JSON Schema for `trowel.*`, protobuf for `foxglove.*`), the build's metadata record;
//! and a killed run's `.partial` file whose finished chunks are still readable.

use std::collections::BTreeMap;
use trowel_sim::log::messages::PressForce;
use trowel_sim::log::{LogRate, McapLog};
use trowel_sim::row::PressRow;
use trowel_sim::{run_campaign, CampaignSpec, Method, Scenario};

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("trowel-mcap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn a_campaign_log_reads_back_complete() {
    let cfg = Scenario::default().to_si().unwrap();
    let spec = CampaignSpec {
        methods: vec![Method::Feedback],
        forces_n: vec![8.0],
        runs: 2,
    };
    let presses = run_campaign(
        &cfg,
        &spec,
        &trowel_sim::RunOptions::TRACED,
        &trowel_sim::silent,
    )
    .unwrap()
    .presses;
    let path = tmp("campaign.mcap");
    let mut log = McapLog::create(&path).unwrap();
    let model = trowel_robot::arm::model_with_brick().unwrap().0;
    for p in &presses {
        log.write_press(
            &PressRow::of(p),
            &p.trace,
            &p.summary,
            Some(&model),
            LogRate::SINGLE_PRESS,
        )
        .unwrap();
    }
    log.finish().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut last = 0u64;
    let mut bricks = std::collections::BTreeSet::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        assert!(
            m.log_time >= last,
            "log time went back on {}",
            m.channel.topic
        );
        last = m.log_time;
        let schema = m
            .channel
            .schema
            .as_ref()
            .expect("every channel has a schema");
        *counts.entry(m.channel.topic.clone()).or_default() += 1;
        if schema.name.starts_with("foxglove.") {
            assert_eq!(schema.encoding, "protobuf");
            assert_eq!(m.channel.message_encoding, "protobuf");
            continue;
        }
        assert_eq!(schema.encoding, "jsonschema");
        assert_eq!(m.channel.message_encoding, "json");
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        bricks.insert(v["brick"].as_u64().unwrap());
    }
    let ticks: usize = presses.iter().map(|p| p.trace.len()).sum();
    assert_eq!(counts["/press/force"], ticks);
    assert_eq!(counts["/press/state"], ticks);
    assert_eq!(counts["/summary"], 2);
    let decimated: usize = presses.iter().map(|p| p.trace.len().div_ceil(10)).sum();
    assert_eq!(counts["/tf"], decimated);
    assert_eq!(counts["/joint_states"], decimated);
    assert_eq!(counts["/scene"], decimated);
    assert!(counts["/events"] >= 2);
    assert_eq!(bricks.len(), 2);
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("a finished file has a summary");
    assert_eq!(summary.channels.len(), 7);
    assert!(!summary.chunk_indexes.is_empty());
}

#[test]
fn a_killed_run_leaves_readable_chunks() {
    let path = tmp("killed.mcap");
    let mut log = McapLog::create(&path).unwrap();
    let total = 20_000;
    for k in 0..total {
        let m = PressForce {
            brick: 0,
            measured_n: Some(k as f64),
            true_n: 0.0,
            estimated_n: None,
            desired_n: 8.0,
        };
        log.write(k as f64 * 1e-3, &m).unwrap();
    }
    // A kill: no finish, no flush of the buffered tail, no summary.
    std::mem::forget(log);
    let partial = tmp("killed.mcap.partial");
    assert!(
        !path.exists(),
        "an unfinished log must not carry the final name"
    );
    let bytes = std::fs::read(&partial).unwrap();
    let mut read = 0usize;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        match m {
            Ok(m) => {
                let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
                assert_eq!(
                    v["measured_n"].as_f64().unwrap() as usize,
                    read,
                    "messages in order"
                );
                read += 1;
            }
            Err(_) => break,
        }
    }
    assert!(
        read > 0 && read < total,
        "{read} of {total} messages readable"
    );
}
