//! The tables a person reads and the JSON a program reads, one function per command.

use serde::Serialize;
use trowel_sim::report::{
    CampaignReport, EnvelopeReport, FeedforwardReport, MismatchReport, ReachReport, SweepReport,
    UrdfReport, WallReport,
};
use trowel_sim::wall::{Layout, WallBuild};
use trowel_sim::{Method, PressSummary, SimError};

fn json<T: Serialize>(value: &T) {
    println!("{}", serde_json::to_string(value).unwrap_or_default());
}

fn key_values(rows: &[(&str, String)]) {
    let w = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    for (k, v) in rows {
        println!("{k:<w$}  {v}");
    }
}

/// `trowel calibrate`: every fitted key with its uncertainty, every target's residual, and χ².
pub fn calibrate(r: &trowel_sim::plant_fit::FitReport, as_json: bool) {
    if as_json {
        return json(r);
    }
    println!(
        "{:<34} {:>12} {:>12} {:>12}",
        "key", "start", "fitted", "std_err"
    );
    for k in &r.keys {
        println!(
            "{:<34} {:>12.6} {:>12.6} {:>12.6}",
            k.key, k.start, k.value, k.se
        );
    }
    println!();
    println!(
        "{:<12} {:>6} {:>5} {:>10} {:>12} {:>9} {:>7}",
        "method", "F_d_N", "stat", "target_N", "predicted_N", "sigma_N", "z"
    );
    let rows = |residuals: &[trowel_sim::plant_fit::Residual]| {
        for x in residuals {
            println!(
                "{:<12} {:>6.2} {:>5} {:>10.4} {:>12.4} {:>9.4} {:>7.2}",
                x.method.name(),
                x.f_d_n,
                x.statistic,
                x.target_n,
                x.predicted_n,
                x.sigma_n,
                x.z
            );
        }
    };
    rows(&r.residuals);
    println!(
        "chi2 {:.2} on {} degrees of freedom, {} simulated campaigns",
        r.chi2, r.dof, r.evaluations
    );
    if !r.validation.is_empty() {
        println!("\nvalidation, predicted without refitting:");
        rows(&r.validation);
        println!(
            "validation chi2 {:.2} over {} figures",
            r.validation_chi2,
            r.validation.len()
        );
    }
}

/// `trowel reach`.
pub fn reach(r: &ReachReport, as_json: bool) {
    if as_json {
        return json(r);
    }
    key_values(&[
        ("f_low_n", format!("{:.4}", r.f_low_n)),
        ("f_high_n", format!("{:.4}", r.f_high_n)),
        ("v_s_low_mm_s", format!("{:.4}", r.v_s_low_mm_s)),
        ("v_s_high_mm_s", format!("{:.4}", r.v_s_high_mm_s)),
    ]);
}

/// `trowel feedforward`.
pub fn feedforward(r: &FeedforwardReport, as_json: bool) {
    if as_json {
        return json(r);
    }
    key_values(&[
        ("v_s_mm_s", format!("{:.6}", r.v_s_mm_s)),
        ("cruise_s", format!("{:.6}", r.cruise_s)),
        ("duration_s", format!("{:.6}", r.duration_s)),
        ("f_hat_n", format!("{:.6}", r.f_hat_n)),
    ]);
}

/// `trowel press`.
pub fn press(s: &PressSummary, as_json: bool) {
    if as_json {
        return json(s);
    }
    let faults = if s.faults.is_empty() {
        "none".to_string()
    } else {
        let prose: Vec<String> = s.faults.iter().map(ToString::to_string).collect();
        prose.join("; ")
    };
    let unreachable = s.unreachable.map_or("no".into(), |(l, h)| {
        format!("F_d outside [{l:.3}, {h:.3}] N")
    });
    key_values(&[
        ("method", s.method.name().into()),
        ("thickness_mm", format!("{:.4}", s.thickness_mm)),
        ("f_max_n", format!("{:.4}", s.f_max_n)),
        ("position_error_mm", format!("{:.5}", s.position_error_mm)),
        (
            "final_velocity_mm_s",
            format!("{:.5}", s.final_velocity_mm_s),
        ),
        ("duration_s", format!("{:.3}", s.duration_s)),
        ("faults", faults),
        ("unreachable", unreachable),
    ]);
}

/// `trowel campaign`: the Table 3 comparison, with the paper's numbers beside its rows.
pub fn campaign(r: &CampaignReport, as_json: bool) {
    if as_json {
        return json(r);
    }
    println!(
        "scenario {}, {} plant, {} bricks per row, seed {}; paper = Table 3 (real robot and mortar)",
        r.scenario,
        r.plant.name(),
        r.runs,
        r.seed
    );
    println!(
        "{:<12} {:>6} {:>5} {:>7} {:>12} {:>11} {:>7} {:>7} {:>14} {:>12} {:>11} {:>9} {:>13} {:>13}",
        "method",
        "F_d_N",
        "runs",
        "unreach",
        "F_max_mean_N",
        "F_max_std_N",
        "bias_%",
        "mae_%",
        "pos_err_max_mm",
        "paper_bias_%",
        "paper_std_N",
        "tau_s_MPa",
        "tau_s_std_MPa",
        "paper_tau_std"
    );
    for (c, b) in r.cells.iter().zip(&r.bond) {
        let paper = trowel_sim::paper::paper_entry(c.method, c.f_d_n);
        let paper_tau = trowel_sim::paper::paper_tau_s_std(c.method, c.f_d_n);
        println!(
            "{:<12} {:>6.2} {:>5} {:>7} {:>12.4} {:>11.4} {:>7.3} {:>7.3} {:>14.5} {:>12} {:>11} {:>9.4} {:>13.4} {:>13}",
            c.method.name(),
            c.f_d_n,
            c.runs,
            c.unreach,
            c.f_max_mean_n,
            c.f_max_std_n,
            c.bias_pct,
            c.mae_pct,
            c.position_error_max_mm,
            paper.map_or("".into(), |p| format!("{:.2}", p.bias_pct)),
            paper.map_or("".into(), |p| format!("{:.4}", p.f_max_std_n)),
            b.tau_s_mean_mpa,
            b.tau_s_std_mpa,
            paper_tau.map_or("".into(), |t| format!("{t:.4}")),
        );
    }
    println!(
        "every brick counts; unreach = the controller's own verdict (adaptive's after the press, by the law it identified; the others' at activation); bias = |mean - F_d| / F_d (Table 3's metric), mae = mean |F - F_d| / F_d"
    );
    oracle_bound_table(&r.cells);
    if r.cells.iter().any(|c| c.method == Method::Constant) {
        let (mean, std) = trowel_sim::paper::PAPER_CONSTANT_BASELINE;
        let (tau, tau_std) = trowel_sim::paper::PAPER_CONSTANT_TAU_S;
        println!(
            "paper, constant 1 mm/s: F_max_mean_N {mean:.4}, F_max_std_N {std:.4}, tau_s_MPa {tau:.4}, tau_s_std_MPa {tau_std:.4}"
        );
    }
    bond_note(&r.bond_model);
    let faults: usize = r.cells.iter().map(|c| c.faults).sum();
    if faults > 0 {
        println!("{faults} presses ended in a fault; they count with the peak force they reached");
    }
    if r.partial {
        println!(
            "partial: stopped after {} of {} bricks (time limit or Ctrl-C); the rows cover bricks 0-{}",
            r.bricks_done,
            r.runs,
            r.bricks_done.saturating_sub(1)
        );
    }
}

/// With `--oracle-reach`: per closed-loop cell, the statistics had each brick landed at the
/// force nearest F_d that its method reaches with an ideal cell, and how far the method landed
/// from that on its worst brick.
fn oracle_bound_table(cells: &[trowel_sim::CellStats]) {
    if cells.iter().all(|c| c.oracle_bound.is_none()) {
        return;
    }
    println!(
        "oracle bound (diagnostic from each brick's reach with an ideal cell, which no work cell has): bound = every brick at the force nearest F_d in its reach; floor = the least bias and the least spread any forces within the reaches can have"
    );
    println!(
        "{:<12} {:>6} {:>14} {:>12} {:>12} {:>12} {:>13} {:>12} {:>10}",
        "method",
        "F_d_N",
        "oracle_unreach",
        "bound_std_N",
        "bound_bias_%",
        "bound_mae_%",
        "floor_bias_%",
        "floor_std_N",
        "gap_max_N"
    );
    for c in cells {
        if let (Some(b), Some(out)) = (c.oracle_bound, c.oracle_unreach) {
            println!(
                "{:<12} {:>6.2} {:>14} {:>12.4} {:>12.3} {:>12.3} {:>13.3} {:>12} {:>10.4}",
                c.method.name(),
                c.f_d_n,
                out,
                b.f_max_std_n,
                b.bias_pct,
                b.mae_pct,
                b.bias_floor_pct,
                b.std_floor_n.map_or("".into(), |f| format!("{f:.4}")),
                b.gap_max_n
            );
        }
    }
}

/// The bond-strength model the tau_s columns come from, with its uncertainty.
fn bond_note(m: &trowel_sim::bond::BondModel) {
    println!(
        "tau_s = {:.4} ± {:.4} MPa + ({:.4} ± {:.4} MPa/N)(F_max - {:.2} N), scatter {:.4} ± {:.4} MPa: fitted to Sec. 3.5 and Tables 3-4 at n = {} (chi2 {:.1} on {} dof); paper_tau_std = Table 4",
        m.tau_0_mpa,
        m.tau_0_se_mpa,
        m.slope_mpa_per_n,
        m.slope_se_mpa_per_n,
        m.f_ref_n,
        m.scatter_mpa,
        m.scatter_se_mpa,
        m.n_assumed,
        m.chi2,
        m.dof
    );
}

/// `trowel sweep envelope`: one row per grid point and F_d, bias, spread and the controller's
/// unreach count per method.
pub fn envelope(r: &EnvelopeReport, as_json: bool) {
    if as_json {
        return json(r);
    }
    println!(
        "scenario {}, {} plant, {} bricks per cell, every brick counted; bias = |mean - F_d| / F_d",
        r.scenario,
        r.plant.name(),
        r.runs
    );
    let methods: Vec<Method> = r.rows.first().map_or(Vec::new(), |row| row.methods());
    let bounded = r
        .rows
        .iter()
        .any(|row| row.cells.iter().any(|c| c.oracle_bound.is_some()));
    let mut header: Vec<String> = r.keys.iter().map(|k| format!("{k:>16}")).collect();
    header.push(format!("{:>6}", "F_d_N"));
    for m in &methods {
        let n = m.name();
        header.push(format!(
            "{:>16} {:>14} {:>9}",
            format!("{n}_bias_%"),
            format!("{n}_std_N"),
            "unreach"
        ));
        if bounded {
            header.push(format!(
                "{n}_bound_bias_% {n}_bound_std_N {n}_floor_bias_% {n}_floor_std_N"
            ));
        }
    }
    println!("{}", header.join(" "));
    for row in &r.rows {
        let mut forces: Vec<f64> = Vec::new();
        row.cells.iter().for_each(|c| {
            if !forces.contains(&c.f_d_n) {
                forces.push(c.f_d_n)
            }
        });
        for f in forces {
            let mut line: Vec<String> = row
                .point
                .iter()
                .map(|v| match v {
                    serde_json::Value::String(s) => format!("{s:>16}"),
                    other => format!("{:>16}", other.to_string()),
                })
                .collect();
            line.push(format!("{f:>6.2}"));
            for m in &methods {
                if let Some(c) = row.cells.iter().find(|c| c.method == *m && c.f_d_n == f) {
                    line.push(format!(
                        "{:>16.3} {:>14.4} {:>9}",
                        c.bias_pct, c.f_max_std_n, c.unreach
                    ));
                    if bounded {
                        // Right-aligned under their headers, which are as wide as the names.
                        let (w1, w2) = (m.name().len() + 13, m.name().len() + 12);
                        line.push(match c.oracle_bound {
                            Some(b) => format!(
                                "{:>w1$.3} {:>w2$.4} {:>w1$.3} {:>w2$}",
                                b.bias_pct,
                                b.f_max_std_n,
                                b.bias_floor_pct,
                                b.std_floor_n.map_or("".into(), |f| format!("{f:.4}"))
                            ),
                            None => format!("{:>w1$} {:>w2$} {:>w1$} {:>w2$}", "", "", "", ""),
                        });
                    }
                }
            }
            println!("{}", line.join(" "));
        }
    }
}

/// `trowel sweep mismatch`: error and spread against the mortar mismatch.
pub fn mismatch(r: &MismatchReport, as_json: bool) {
    if as_json {
        return json(r);
    }
    println!(
        "scenario {}, {} plant, F_d {} N, {} bricks per cell",
        r.scenario,
        r.plant.name(),
        r.f_d_n,
        r.runs
    );
    println!(
        "{:>10} {:<12} {:>7} {:>12} {:>12} {:>10} {:>9}",
        "mismatch_%", "method", "unreach", "F_max_mean_N", "F_max_std_N", "bias_%", "mae_%"
    );
    for level in &r.levels {
        for c in &level.cells {
            println!(
                "{:>10.1} {:<12} {:>7} {:>12.4} {:>12.4} {:>10.3} {:>9.3}",
                level.mismatch_pct,
                c.method.name(),
                c.unreach,
                c.f_max_mean_n,
                c.f_max_std_n,
                c.bias_pct,
                c.mae_pct
            );
        }
    }
}

/// `trowel sweep`.
pub fn sweep(r: &SweepReport, as_json: bool) {
    if as_json {
        return json(r);
    }
    println!(
        "{:<12} {:>8} {:>14} {:>10} {:>18} {:>10}",
        "method", "F_d_N", "thickness_mm", "f_max_n", "position_error_mm", "duration_s"
    );
    for row in &r.runs {
        let s = &row.summary;
        println!(
            "{:<12} {:>8.2} {:>14.2} {:>10.4} {:>18.6} {:>10.3}",
            s.method.name(),
            row.f_d_n,
            row.thickness_mm,
            s.f_max_n,
            s.position_error_mm,
            s.duration_s
        );
    }
}

/// `trowel wall`: Tables 5-6.
pub fn walls(layout: &Layout, walls: &[WallBuild], as_json: bool) -> Result<(), SimError> {
    let report = WallReport::new(
        layout.name.clone(),
        layout.bricks.len(),
        walls.iter().map(|w| w.summary.clone()).collect(),
    )?;
    if as_json {
        json(&report);
        return Ok(());
    }
    println!(
        "{:<12} {:>7} {:>7} {:>22} {:>14} {:>14} {:>13} {:>8} {:>10} {:>10} {:>14}",
        "method",
        "bricks",
        "unreach",
        "shape_max_dev_mm",
        "shape_rmse_mm",
        "F_max_mean_N",
        "F_max_std_N",
        "bias_%",
        "travel_s",
        "tau_s_MPa",
        "tau_s_std_MPa"
    );
    for (w, b) in report.walls.iter().zip(&report.bond) {
        println!(
            "{:<12} {:>7} {:>7} {:>22.4} {:>14.4} {:>14.4} {:>13.4} {:>8.2} {:>10.2} {:>10.4} {:>14.4}",
            w.method.name(),
            w.bricks,
            w.unreach,
            w.shape_max_deviation_mm,
            w.shape_rmse_mm,
            w.f_max_mean_n,
            w.f_max_std_n,
            w.bias_pct,
            w.travel_s,
            b.tau_s_mean_mpa,
            b.tau_s_std_mpa
        );
    }
    bond_note(&report.bond_model);
    Ok(())
}

/// `trowel urdf`.
pub fn urdf(r: &UrdfReport, as_json: bool) {
    if as_json {
        return json(r);
    }
    println!(
        "robot {}: {} DOF, moving mass {:.3} kg",
        r.name, r.dof, r.total_mass_kg
    );
    println!(
        "{:<18} {:<11} {:<18} {:>9} {:>9} {:>9} {:>9}",
        "joint", "type", "moves", "lower", "upper", "vel", "effort"
    );
    let num = |x: Option<f64>| x.map_or("inf".to_string(), |v| format!("{v:.4}"));
    for j in &r.joints {
        println!(
            "{:<18} {:<11} {:<18} {:>9} {:>9} {:>9} {:>9}",
            j.name,
            j.kind,
            j.link,
            num(j.lower),
            num(j.upper),
            num(j.velocity),
            num(j.effort)
        );
    }
    println!("frames: {}", r.frames.join(", "));
}
