//! Rendering: the tables a person reads, the JSON a program reads, the progress bar, and the
//! MCAP and PNG outputs. Every number printed comes from a report type of `trowel-sim`.

use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::io::IsTerminal;
use std::path::PathBuf;
use trowel_sim::log::{LiveOptions, LogRate, McapLog};
use trowel_sim::plot::{plot_campaign, plot_mismatch, plot_presses, plot_wall_forces, Series};
use trowel_sim::report::{
    CampaignReport, FeedforwardReport, MismatchReport, ReachReport, SweepReport, UrdfReport,
    WallReport,
};
use trowel_sim::row::PressRow;
use trowel_sim::sweep::{Sweep, SweepRun};
use trowel_sim::table::PressTable;
use trowel_sim::wall::{Layout, WallBuild};
use trowel_sim::{
    BrickSpec, CampaignPress, CampaignSpec, Method, PlantKind, PressRun, PressSummary, SimConfig,
    SimError,
};

fn json<T: Serialize>(value: &T) {
    println!("{}", serde_json::to_string(value).unwrap_or_default());
}

fn key_values(rows: &[(&str, String)]) {
    let w = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    for (k, v) in rows {
        println!("{k:<w$}  {v}");
    }
}

/// A progress bar on a terminal, hidden when piped or when JSON is asked for.
pub fn progress(total: u64, visible: bool) -> ProgressBar {
    let bar = if visible && std::io::stderr().is_terminal() {
        ProgressBar::new(total)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:40} {pos}/{len} presses  {per_sec}  {elapsed} (eta {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// A spinner on a terminal for work of unknown length, hidden when piped or for JSON.
pub fn spinner(visible: bool) -> ProgressBar {
    let bar = if visible && std::io::stderr().is_terminal() {
        ProgressBar::new_spinner()
    } else {
        ProgressBar::hidden()
    };
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    bar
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

/// The files a command writes, opened before any simulation so a bad path fails first.
pub struct Outputs {
    mcap: Option<McapLog>,
    plot: Option<PathBuf>,
}

impl Outputs {
    /// Opens the MCAP log (as `NAME.partial`) and the live view, and checks that the plot can
    /// be written.
    pub fn open(out: &crate::args::Outputs) -> Result<Outputs, SimError> {
        let (mcap, plot) = (&out.mcap, &out.plot);
        if let Some(p) = plot {
            let probe = p.with_extension("partial.png");
            std::fs::File::create(&probe).map_err(|e| SimError::Output {
                path: p.display().to_string(),
                reason: e.to_string(),
            })?;
            let _ = std::fs::remove_file(probe);
        }
        let live = out
            .live
            .as_deref()
            .map(|addr| LiveOptions::parse(addr, out.live_speed))
            .transpose()?;
        let log = match (mcap, live) {
            (None, None) => None,
            (mcap, live) => {
                let log = McapLog::open(mcap.as_deref(), live)?;
                if let Some(v) = log.live() {
                    let host = out.live.as_deref().and_then(|a| a.rsplit_once(':'));
                    eprintln!(
                        "live view on ws://{}:{}: waiting for a viewer (Foxglove: Open connection, Foxglove WebSocket)",
                        host.map_or("127.0.0.1", |a| a.0),
                        v.port()
                    );
                    v.wait_for_viewer();
                }
                Some(log)
            }
        };
        Ok(Outputs {
            mcap: log,
            plot: plot.clone(),
        })
    }

    /// Whether any output needs time series.
    pub fn any(&self) -> bool {
        self.mcap.is_some() || self.plot.is_some()
    }

    fn arm_model(cfg: &SimConfig) -> Result<Option<trowel_robot::Model>, SimError> {
        Ok(match cfg.plant() {
            PlantKind::Arm => Some(trowel_robot::arm::model_with_brick()?.0),
            PlantKind::Axis => None,
        })
    }

    /// A single press: every tick logged, and its force and velocity plotted.
    pub fn press(
        self,
        cfg: &SimConfig,
        run: &PressRun,
        f_d: f64,
        brick: &BrickSpec,
    ) -> Result<(), SimError> {
        let thickness = brick.thickness;
        if let Some(mut log) = self.mcap {
            let model = Self::arm_model(cfg)?;
            log.write_press(
                &PressRow::of_press(brick.index, brick.seed, &run.summary),
                &run.trace,
                &run.summary,
                model.as_ref(),
                LogRate::SINGLE_PRESS,
            )?;
            log.finish()?;
        }
        if let Some(p) = &self.plot {
            let m = run.summary.method;
            let title = format!("{m} press, F_d = {f_d} N, mortar {:.3} mm", thickness * 1e3);
            let series = [Series {
                label: m.name().into(),
                trace: &run.trace,
                f_d,
            }];
            plot_presses(p, &title, &series)?;
        }
        Ok(())
    }

    /// The outputs of a streamed campaign: each press is logged as it arrives, and with
    /// `table` its row goes into a Parquet file.
    pub fn into_campaign(
        self,
        cfg: &SimConfig,
        table: &Option<PathBuf>,
    ) -> Result<CampaignOutputs, SimError> {
        let model = match self.mcap {
            Some(_) => Self::arm_model(cfg)?,
            None => None,
        };
        Ok(CampaignOutputs {
            table: table.as_deref().map(PressTable::create).transpose()?,
            mcap: self.mcap,
            model,
            plot: self.plot,
            kept: Vec::new(),
        })
    }

    /// A sweep: its presses one after another, and the Fig. 9 plot.
    pub fn sweep(self, sweep: &Sweep, runs: &[SweepRun]) -> Result<(), SimError> {
        if let Some(mut log) = self.mcap {
            for (k, r) in runs.iter().enumerate() {
                log.write_press(
                    &PressRow::of_press(k as u64, r.seed, &r.run.summary),
                    &r.run.trace,
                    &r.run.summary,
                    None,
                    LogRate::SINGLE_PRESS,
                )?;
            }
            log.finish()?;
        }
        if let Some(p) = &self.plot {
            let series: Vec<Series> = runs
                .iter()
                .map(|r| Series {
                    label: format!(
                        "{} F_d {} N, {:.1} mm",
                        r.run.summary.method,
                        r.point.f_d_n,
                        r.point.thickness * 1e3
                    ),
                    trace: &r.run.trace,
                    f_d: r.point.f_d_n,
                })
                .collect();
            plot_presses(p, &sweep.title, &series)?;
        }
        Ok(())
    }

    /// A mismatch sweep: error and spread against the mismatch.
    pub fn mismatch(self, report: &MismatchReport) -> Result<(), SimError> {
        if let Some(p) = &self.plot {
            plot_mismatch(p, report)?;
        }
        Ok(())
    }

    /// Walls: every build in one log, and the per-brick force maps (Fig. 18).
    pub fn walls(self, layout: &Layout, walls: &[WallBuild]) -> Result<(), SimError> {
        let size = [layout.size.x, layout.size.y, layout.size.z];
        if let Some(mut log) = self.mcap {
            let model = trowel_robot::arm::model_with_brick()?.0;
            for w in walls {
                for (i, b) in w.bricks.iter().enumerate() {
                    let laid: Vec<_> = w.bricks[..=i].iter().map(|b| &b.result).collect();
                    log.write_wall_brick(&model, b, &laid, size)?;
                }
            }
            log.finish()?;
        }
        if let Some(p) = &self.plot {
            let maps: Vec<(String, Vec<_>)> = walls
                .iter()
                .map(|w| {
                    let results = w.bricks.iter().map(|b| b.result.clone()).collect();
                    (w.summary.method.name().to_string(), results)
                })
                .collect();
            plot_wall_forces(p, &maps, size)?;
        }
        Ok(())
    }
}

/// A streamed campaign's outputs: the MCAP log written press by press (each press closes a
/// chunk, so a killed run leaves a readable `.partial`), and for a plot the presses' summaries
/// (without their time series).
pub struct CampaignOutputs {
    table: Option<PressTable>,
    mcap: Option<McapLog>,
    model: Option<trowel_robot::Model>,
    plot: Option<PathBuf>,
    kept: Vec<CampaignPress>,
}

impl CampaignOutputs {
    /// Whether the presses must keep their time series (for the log).
    pub fn traces_wanted(&self) -> bool {
        self.mcap.is_some()
    }

    /// One finished press, in brick order.
    pub fn press(&mut self, mut p: CampaignPress) -> Result<(), SimError> {
        if let Some(t) = self.table.as_mut() {
            t.push(&p)?;
        }
        if let Some(log) = self.mcap.as_mut() {
            log.write_press(
                &PressRow::of(&p),
                &p.trace,
                &p.summary,
                self.model.as_ref(),
                LogRate::CAMPAIGN,
            )?;
            log.flush()?;
        }
        if self.plot.is_some() {
            p.trace = Vec::new();
            self.kept.push(p);
        }
        Ok(())
    }

    /// Finishes the log and draws the peak-force distributions.
    pub fn finish(self, spec: &CampaignSpec) -> Result<(), SimError> {
        if let Some(t) = self.table {
            t.finish()?;
        }
        if let Some(log) = self.mcap {
            log.finish()?;
        }
        if let Some(p) = &self.plot {
            plot_campaign(p, &self.kept, &spec.methods, &spec.forces_n)?;
        }
        Ok(())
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
        "every brick counts; unreach = the controller's own report at activation; bias = |mean - F_d| / F_d (Table 3's metric), mae = mean |F - F_d| / F_d"
    );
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

fn report_bond_model() -> Result<trowel_sim::bond::BondModel, SimError> {
    trowel_sim::bond::BondModel::paper(trowel_sim::paper::PAPER_PRESSES_PER_CELL)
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
    bond_note(&report_bond_model()?);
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
