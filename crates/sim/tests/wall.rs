//! Building the corner wall (Sec. 3.6): layout checks before anything moves, and the Tables 5-6
//! comparison — feedback's peak-force spread several times smaller while the shape errors stay
//! alike.

use trowel_sim::wall::{build_wall, Layout, LayoutFile, WallSettings};
use trowel_sim::{Method, Scenario, SimConfig};

fn scenario() -> SimConfig {
    Scenario::default().to_si().unwrap()
}

#[test]
fn the_corner_wall_is_built_like_tables_5_and_6() {
    let s = scenario();
    let layout = Layout::load("corner", s.mortar().gap).unwrap();
    assert_eq!(layout.bricks.len(), 24);
    let mut summaries = Vec::new();
    for m in [Method::Constant, Method::Feedforward, Method::Feedback] {
        let build = build_wall(&s, &layout, m, 9.0, &WallSettings::paper()).unwrap();
        let summary = build.summary;
        assert_eq!(build.bricks.len(), 24);
        assert!(
            build.bricks.iter().all(|b| b.result.press.faults.is_empty()
                && b.moves.in_order().iter().all(|m| m.duration() > 0.0)),
            "{m:?}"
        );
        println!("{summary:?}");
        summaries.push(summary);
    }
    let (c, ff, fb) = (&summaries[0], &summaries[1], &summaries[2]);
    assert!(fb.f_max_std_n * 3.0 < c.f_max_std_n && fb.f_max_std_n * 3.0 < ff.f_max_std_n);
    assert!((fb.f_max_mean_n - 9.0).abs() < 0.1);
    // The shape error comes from gripping and basket errors (σ 0.4 and 0.6 mm per axis), the same
    // draws for every method, so the three walls agree within a few per cent.
    for s in [c, ff] {
        assert!(
            (s.shape_rmse_mm - fb.shape_rmse_mm).abs() < 0.05 * fb.shape_rmse_mm,
            "{} vs {}",
            s.shape_rmse_mm,
            fb.shape_rmse_mm
        );
    }
    assert!(fb.shape_rmse_mm > 0.2 && fb.shape_rmse_mm < 2.0);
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
        &scenario(),
        &layout,
        Method::Feedback,
        9.0,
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
