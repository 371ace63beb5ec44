//! `trowel`: the bricklaying simulator's command line. Paper defaults everywhere, unit-suffixed
//! flags, `--json` for one machine-readable object. `main` is the only place an outcome becomes
//! an exit code: 0 on success, 2 with one `error: ...` line on bad input or failure.

use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use trowel_profile::{feedforward, reachability, Travel};
use trowel_sim::campaign::{run_campaign, CampaignSpec};
use trowel_sim::log::McapLog;
use trowel_sim::plot::{plot_campaign, plot_presses, Series};
use trowel_sim::press::{run_press, BrickSpec, Method};
use trowel_sim::scenario::{PlantKind, Scenario};
use trowel_sim::SimError;

#[derive(Parser)]
#[command(
    name = "trowel",
    version,
    about = "Force-position control of robotic bricklaying with wet mortar (Zhou et al. 2025)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Reachable peak-force range [F_low, F_high] for a press (Eq. 6, 7, 10).
    #[command(allow_negative_numbers = true)]
    Reach(Common),
    /// The feedforward profile whose peak force is F_d (Eq. 11, 12).
    #[command(allow_negative_numbers = true)]
    Feedforward {
        #[command(flatten)]
        common: Common,
        /// Desired peak force, N.
        #[arg(long)]
        force_n: f64,
    },
    /// One simulated press.
    #[command(allow_negative_numbers = true)]
    Press(PressArgs),
    /// Many bricks x methods x forces: the Table 3 / Fig. 13 comparison.
    #[command(allow_negative_numbers = true)]
    Campaign(CampaignArgs),
    /// The Fig. 9 families: feedback presses over thicknesses (a) or forces (b).
    #[command(allow_negative_numbers = true)]
    Sweep(SweepArgs),
    /// Build a wall (Sec. 3.6): pick, dip, plan, press, release for every brick of a layout.
    #[command(allow_negative_numbers = true)]
    Wall(WallArgs),
    /// What a URDF model holds.
    Urdf {
        /// The URDF file.
        file: PathBuf,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Args, Clone)]
struct Common {
    /// Scenario file (TOML, keys as in scenarios/paper.toml); flags override it.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Mortar thickness, mm (paper 2.3).
    #[arg(long)]
    thickness_mm: Option<f64>,
    /// Final joint gap, mm (paper 0.5).
    #[arg(long)]
    gap_mm: Option<f64>,
    /// Contact velocity v0, mm/s (paper 1).
    #[arg(long)]
    v0_mm_s: Option<f64>,
    /// Lowest cruise speed, mm/s (paper 0.2).
    #[arg(long)]
    vmin_mm_s: Option<f64>,
    /// Highest speed, mm/s (paper 8).
    #[arg(long)]
    vmax_mm_s: Option<f64>,
    /// Maximum acceleration A_m, mm/s² (paper 100).
    #[arg(long)]
    accel_mm_s2: Option<f64>,
    /// Mortar a, N·s/mm² (paper 0.305).
    #[arg(long)]
    mortar_a: Option<f64>,
    /// Mortar b, N/mm (paper 3.25).
    #[arg(long)]
    mortar_b: Option<f64>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct Outputs {
    /// Write an MCAP log (Foxglove-ready).
    #[arg(long)]
    mcap: Option<PathBuf>,
    /// Write a PNG plot.
    #[arg(long)]
    plot: Option<PathBuf>,
}

#[derive(Args)]
struct PressArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    out: Outputs,
    /// Press strategy.
    #[arg(long, value_enum, default_value = "feedback")]
    method: Method,
    /// Desired peak force, N.
    #[arg(long, default_value_t = 8.0)]
    force_n: f64,
    /// Thickness of this brick's mortar, mm (the plan keeps the scenario's nominal thickness).
    #[arg(long = "brick-thickness-mm")]
    brick_thickness_mm: Option<f64>,
    /// Plant.
    #[arg(long, value_enum)]
    plant: Option<PlantKind>,
}

#[derive(Args)]
struct CampaignArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    out: Outputs,
    /// Methods to compare.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "constant,feedforward,feedback"
    )]
    methods: Vec<Method>,
    /// Desired peak forces, N.
    #[arg(long, value_delimiter = ',', default_value = "7.5,8,8.5,9")]
    forces_n: Vec<f64>,
    /// Bricks per method and force.
    #[arg(long, default_value_t = 20)]
    runs: usize,
    /// Seed of every draw.
    #[arg(long)]
    seed: Option<u64>,
    /// Plant.
    #[arg(long, value_enum, default_value = "arm")]
    plant: PlantKind,
    /// Worker threads (default: all cores); results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
}

#[derive(Clone, Copy, ValueEnum)]
enum SweepKind {
    /// Fig. 9 (a): F_d = 8 N, thickness 2.3 ... 2.7 mm.
    Thickness,
    /// Fig. 9 (b): thickness 2.3 mm, F_d = 6 ... 9 N.
    Force,
}

#[derive(Args)]
struct SweepArgs {
    /// Which family.
    #[arg(value_enum)]
    kind: SweepKind,
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    out: Outputs,
    /// Plant.
    #[arg(long, value_enum, default_value = "axis")]
    plant: PlantKind,
}

#[derive(Args)]
struct WallArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    out: Outputs,
    /// `corner` (the paper's corner wall, layouts/corner.toml) or a layout TOML file.
    #[arg(long, default_value = "corner")]
    layout: String,
    /// Methods to build with (one wall each).
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "constant,feedforward,feedback"
    )]
    method: Vec<Method>,
    /// Desired peak force, N (the paper builds at 9 N).
    #[arg(long, default_value_t = 9.0)]
    force_n: f64,
}

fn wall_cmd(a: &WallArgs) -> Result<(), SimError> {
    use trowel_sim::wall::{build_wall, Layout};
    let mut s = scenario(&a.common)?;
    s.plant = PlantKind::Arm;
    let layout = Layout::load(&a.layout, s.gap_mm * 1e-3)?;
    let mut log = open_outputs(&a.out)?;
    let size = [layout.size.x, layout.size.y, layout.size.z];
    let mut walls = Vec::new();
    let mut summaries = Vec::new();
    let model = trowel_robot::arm::model_with_brick()?.0;
    for &m in &a.method {
        let trowel_sim::wall::WallBuild {
            results,
            summary,
            moves,
            traces,
        } = build_wall(&s, &layout, m, a.force_n)?;
        if let Some(log) = log.as_mut() {
            log.write_wall(&model, &moves, &results, &traces, size)?;
        }
        walls.push((m.name().to_string(), results));
        summaries.push(summary);
    }
    if let Some(log) = log {
        log.finish()?;
    }
    if let Some(p) = &a.out.plot {
        trowel_sim::plot::plot_wall_forces(p, &walls, size)?;
    }
    if a.common.json {
        println!(
            "{}",
            json!({"layout": layout.name, "bricks": layout.bricks.len(), "walls": summaries})
        );
    } else {
        println!(
            "{:<12} {:>7} {:>22} {:>14} {:>14} {:>13} {:>10}",
            "method",
            "bricks",
            "shape_max_dev_mm",
            "shape_rmse_mm",
            "F_max_mean_N",
            "F_max_std_N",
            "travel_s"
        );
        for w in &summaries {
            println!(
                "{:<12} {:>7} {:>22.4} {:>14.4} {:>14.4} {:>13.4} {:>10.2}",
                w.method.name(),
                w.bricks,
                w.shape_max_deviation_mm,
                w.shape_rmse_mm,
                w.f_max_mean_n,
                w.f_max_std_n,
                w.travel_s
            );
        }
    }
    Ok(())
}

fn scenario(c: &Common) -> Result<Scenario, SimError> {
    let mut s = match &c.config {
        Some(p) => Scenario::from_toml_file(&p.display().to_string())?,
        None => Scenario::default(),
    };
    if let Some(x) = c.thickness_mm {
        s.thickness_mm = x;
        s.thickness_min_mm = s.thickness_min_mm.min(x);
        s.thickness_max_mm = s.thickness_max_mm.max(x);
    }
    let set = |slot: &mut f64, v: Option<f64>| {
        if let Some(x) = v {
            *slot = x;
        }
    };
    set(&mut s.gap_mm, c.gap_mm);
    set(&mut s.v0_mm_s, c.v0_mm_s);
    set(&mut s.vmin_mm_s, c.vmin_mm_s);
    set(&mut s.vmax_mm_s, c.vmax_mm_s);
    set(&mut s.accel_mm_s2, c.accel_mm_s2);
    set(&mut s.mortar_a, c.mortar_a);
    set(&mut s.mortar_b, c.mortar_b);
    s.validate()?;
    // Limits and travel are validated by the crates that own them, with their own messages.
    trowel_profile::PressLimits::new(
        s.v0_mm_s * 1e-3,
        s.vmin_mm_s * 1e-3,
        s.vmax_mm_s * 1e-3,
        s.accel_mm_s2 * 1e-3,
    )?;
    Ok(s)
}

fn print_table(rows: &[(&str, String)]) {
    let w = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    for (k, v) in rows {
        println!("{k:<w$}  {v}");
    }
}

fn reach_cmd(c: &Common) -> Result<(), SimError> {
    let s = scenario(c)?;
    let travel = Travel::from_contact(s.thickness_mm * 1e-3, s.gap_mm * 1e-3)?;
    let r = reachability(&s.mortar()?, &s.limits(), &travel)?;
    if c.json {
        println!(
            "{}",
            json!({"f_low_n": r.low, "f_high_n": r.high, "v_s_low_mm_s": r.v_s_low * 1e3, "v_s_high_mm_s": r.v_s_high * 1e3, "thickness_mm": s.thickness_mm, "gap_mm": s.gap_mm})
        );
    } else {
        print_table(&[
            ("f_low_n", format!("{:.4}", r.low)),
            ("f_high_n", format!("{:.4}", r.high)),
            ("v_s_low_mm_s", format!("{:.4}", r.v_s_low * 1e3)),
            ("v_s_high_mm_s", format!("{:.4}", r.v_s_high * 1e3)),
        ]);
    }
    Ok(())
}

fn feedforward_cmd(c: &Common, f_d: f64) -> Result<(), SimError> {
    let s = scenario(c)?;
    let travel = Travel::from_contact(s.thickness_mm * 1e-3, s.gap_mm * 1e-3)?;
    let ff = feedforward(&s.mortar()?, &s.limits(), &travel, f_d)?;
    let p = ff.profile;
    if c.json {
        println!(
            "{}",
            json!({"v_s_mm_s": p.v_s() * 1e3, "cruise_s": p.cruise_time(), "duration_s": p.duration(), "f_hat_n": ff.f_hat, "iterations": ff.iterations, "shape": format!("{:?}", p.shape()).to_lowercase()})
        );
    } else {
        print_table(&[
            ("v_s_mm_s", format!("{:.6}", p.v_s() * 1e3)),
            ("cruise_s", format!("{:.6}", p.cruise_time())),
            ("duration_s", format!("{:.6}", p.duration())),
            ("f_hat_n", format!("{:.6}", ff.f_hat)),
        ]);
    }
    Ok(())
}

/// Opens the requested outputs first, so an unwritable path fails before any simulation.
fn open_outputs(out: &Outputs) -> Result<Option<McapLog>, SimError> {
    if let Some(p) = &out.plot {
        let probe = p.with_extension("partial.png");
        std::fs::File::create(&probe).map_err(|e| SimError::Output {
            path: p.display().to_string(),
            reason: e.to_string(),
        })?;
        let _ = std::fs::remove_file(probe);
    }
    out.mcap.as_ref().map(|p| McapLog::create(p)).transpose()
}

fn press_cmd(a: &PressArgs) -> Result<(), SimError> {
    let mut s = scenario(&a.common)?;
    if let Some(p) = a.plant {
        s.plant = p;
    }
    let thickness = a.brick_thickness_mm.unwrap_or(s.thickness_mm);
    if !(thickness > s.gap_mm) {
        return Err(SimError::Scenario {
            field: "brick_thickness_mm",
            value: thickness,
            why: "must exceed the gap",
        });
    }
    let mut log = open_outputs(&a.out)?;
    let brick = BrickSpec {
        index: 0,
        thickness: thickness * 1e-3,
        mortar: s.mortar()?,
        seed: s.seed,
    };
    let (summary, trace) = run_press(&s, a.method, a.force_n, &brick, true)?;
    if let Some(log) = log.as_mut() {
        let model = match s.plant {
            PlantKind::Arm => Some(trowel_robot::arm::model_with_brick()?.0),
            PlantKind::Axis => None,
        };
        log.write_press(0, &trace, &summary, model.as_ref(), (1, 10))?;
    }
    if let Some(log) = log {
        log.finish()?;
    }
    if let Some(p) = &a.out.plot {
        let title = format!(
            "{} press, F_d = {} N, mortar {thickness} mm",
            a.method.name(),
            a.force_n
        );
        plot_presses(
            p,
            &title,
            &[Series {
                label: a.method.name().into(),
                trace: &trace,
                f_d: a.force_n,
            }],
        )?;
    }
    if a.common.json {
        println!("{}", serde_json::to_string(&summary).unwrap_or_default());
    } else {
        print_table(&[
            ("method", summary.method.name().into()),
            ("f_max_n", format!("{:.4}", summary.f_max_n)),
            (
                "position_error_mm",
                format!("{:.5}", summary.position_error_mm),
            ),
            (
                "final_velocity_mm_s",
                format!("{:.5}", summary.final_velocity_mm_s),
            ),
            ("duration_s", format!("{:.3}", summary.duration_s)),
            (
                "faults",
                if summary.faults.is_empty() {
                    "none".into()
                } else {
                    summary.faults.join("; ")
                },
            ),
            (
                "unreachable",
                summary.unreachable.map_or("no".into(), |(l, h)| {
                    format!("F_d outside [{l:.3}, {h:.3}] N")
                }),
            ),
        ]);
    }
    Ok(())
}

fn campaign_cmd(a: &CampaignArgs) -> Result<(), SimError> {
    let mut s = scenario(&a.common)?;
    s.plant = a.plant;
    if let Some(seed) = a.seed {
        s.seed = seed;
    }
    if a.runs == 0 {
        return Err(SimError::Scenario {
            field: "runs",
            value: 0.0,
            why: "must be at least 1",
        });
    }
    for &f in &a.forces_n {
        if !(f > 0.0 && f.is_finite()) {
            return Err(SimError::Scenario {
                field: "forces_n",
                value: f,
                why: "desired forces must be positive",
            });
        }
    }
    let mut log = open_outputs(&a.out)?;
    let spec = CampaignSpec {
        methods: a.methods.clone(),
        forces_n: a.forces_n.clone(),
        runs: a.runs,
    };
    let total = (a.runs * a.methods.len() * a.forces_n.len()) as u64;
    let bar = if std::io::stderr().is_terminal() && !a.common.json {
        ProgressBar::new(total)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} presses  {elapsed} (eta {eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let tick = || bar.inc(1);
    let keep = log.is_some();
    let run = || run_campaign(&s, &spec, keep, &tick);
    let (cells, presses) = match a.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()
            .map_err(|e| SimError::Scenario {
                field: "threads",
                value: n as f64,
                why: if e.to_string().is_empty() {
                    "cannot start threads"
                } else {
                    "cannot start that many threads"
                },
            })?
            .install(run)?,
        None => run()?,
    };
    bar.finish_and_clear();
    if let Some(log) = log.as_mut() {
        let model = match s.plant {
            PlantKind::Arm => Some(trowel_robot::arm::model_with_brick()?.0),
            PlantKind::Axis => None,
        };
        for p in &presses {
            log.write_press(p.brick, &p.trace, &p.summary, model.as_ref(), (10, 50))?;
        }
    }
    if let Some(log) = log {
        log.finish()?;
    }
    if let Some(p) = &a.out.plot {
        plot_campaign(p, &presses, &a.methods, &a.forces_n)?;
    }
    if a.common.json {
        println!(
            "{}",
            json!({"plant": format!("{:?}", s.plant).to_lowercase(), "runs": a.runs, "seed": s.seed, "cells": cells})
        );
    } else {
        println!(
            "{:<12} {:>6} {:>6} {:>7} {:>12} {:>12} {:>12} {:>14} {:>14}",
            "method",
            "F_d_N",
            "runs",
            "unreach",
            "F_max_mean_N",
            "F_max_std_N",
            "rel_err_%",
            "pos_err_mean_mm",
            "pos_err_max_mm"
        );
        for c in &cells {
            println!(
                "{:<12} {:>6.2} {:>6} {:>7} {:>12.4} {:>12.4} {:>12.3} {:>14.5} {:>14.5}",
                c.method.name(),
                c.f_d_n,
                c.runs,
                c.unreachable,
                c.f_max_mean_n,
                c.f_max_std_n,
                c.rel_error_mean_pct,
                c.position_error_mean_mm,
                c.position_error_max_mm
            );
        }
        let faults: usize = cells.iter().map(|c| c.faults).sum();
        if faults > 0 {
            println!("{faults} presses ended in a fault and are excluded");
        }
    }
    Ok(())
}

fn sweep_cmd(a: &SweepArgs) -> Result<(), SimError> {
    let mut s = scenario(&a.common)?;
    s.plant = a.plant;
    let family: Vec<(f64, f64)> = match a.kind {
        SweepKind::Thickness => [2.3, 2.4, 2.5, 2.6, 2.7]
            .iter()
            .map(|&l| (8.0, l))
            .collect(),
        SweepKind::Force => [6.0, 7.0, 8.0, 9.0]
            .iter()
            .map(|&f| (f, s.thickness_mm))
            .collect(),
    };
    let mut log = open_outputs(&a.out)?;
    let mut runs = Vec::new();
    for (k, &(f_d, l)) in family.iter().enumerate() {
        let brick = BrickSpec {
            index: k as u64,
            thickness: l * 1e-3,
            mortar: s.mortar()?,
            seed: s.seed,
        };
        let (summary, trace) = run_press(&s, Method::Feedback, f_d, &brick, true)?;
        if let Some(log) = log.as_mut() {
            log.write_press(k as u64, &trace, &summary, None, (1, 10))?;
        }
        runs.push((f_d, l, summary, trace));
    }
    if let Some(log) = log {
        log.finish()?;
    }
    if let Some(p) = &a.out.plot {
        let series: Vec<Series> = runs
            .iter()
            .map(|(f, l, _, t)| Series {
                label: format!("F_d {f} N, {l} mm"),
                trace: t,
                f_d: *f,
            })
            .collect();
        let title = match a.kind {
            SweepKind::Thickness => "Fig. 9 (a): F_d = 8 N at mortar 2.3-2.7 mm",
            SweepKind::Force => "Fig. 9 (b): F_d = 6-9 N at mortar 2.3 mm",
        };
        plot_presses(p, title, &series)?;
    }
    if a.common.json {
        let rows: Vec<_> = runs.iter().map(|(_, _, s, t)| json!({"summary": s, "t_s": t.iter().map(|r| r.t).collect::<Vec<_>>(), "force_n": t.iter().map(|r| r.f_true).collect::<Vec<_>>(), "velocity_mm_s": t.iter().map(|r| r.v * 1e3).collect::<Vec<_>>()})).collect();
        println!(
            "{}",
            json!({"sweep": match a.kind { SweepKind::Thickness => "thickness", SweepKind::Force => "force" }, "runs": rows})
        );
    } else {
        println!(
            "{:>8} {:>14} {:>10} {:>18} {:>10}",
            "F_d_N", "thickness_mm", "f_max_n", "position_error_mm", "duration_s"
        );
        for (f, l, s, _) in &runs {
            println!(
                "{f:>8.2} {l:>14.2} {:>10.4} {:>18.6} {:>10.3}",
                s.f_max_n, s.position_error_mm, s.duration_s
            );
        }
    }
    Ok(())
}

fn urdf_cmd(file: &PathBuf, json_out: bool) -> Result<(), SimError> {
    let m = trowel_robot::Model::from_urdf_file(file)?;
    if json_out {
        let joints: Vec<_> = m.joints.iter().map(|j| json!({"name": j.name, "type": format!("{:?}", j.kind).to_lowercase(), "link": j.link,
            "lower": finite_or_null(j.limits.lower), "upper": finite_or_null(j.limits.upper), "velocity": finite_or_null(j.limits.velocity), "effort": finite_or_null(j.limits.effort)})).collect();
        println!(
            "{}",
            json!({"name": m.name, "dof": m.nv(), "total_mass_kg": m.total_mass(), "bodies": m.joints.iter().map(|j| &j.link).collect::<Vec<_>>(), "joints": joints, "frames": m.frames.iter().map(|f| &f.name).collect::<Vec<_>>()})
        );
    } else {
        println!(
            "robot {}: {} DOF, moving mass {:.3} kg",
            m.name,
            m.nv(),
            m.total_mass()
        );
        println!(
            "{:<18} {:<11} {:<18} {:>9} {:>9} {:>9} {:>9}",
            "joint", "type", "moves", "lower", "upper", "vel", "effort"
        );
        for j in &m.joints {
            println!(
                "{:<18} {:<11} {:<18} {:>9.4} {:>9.4} {:>9.3} {:>9.2}",
                j.name,
                format!("{:?}", j.kind).to_lowercase(),
                j.link,
                j.limits.lower,
                j.limits.upper,
                j.limits.velocity,
                j.limits.effort
            );
        }
        println!(
            "frames: {}",
            m.frames
                .iter()
                .map(|f| f.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(())
}

fn finite_or_null(x: f64) -> serde_json::Value {
    if x.is_finite() {
        json!(x)
    } else {
        serde_json::Value::Null
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Reach(c) => reach_cmd(c),
        Command::Feedforward { common, force_n } => feedforward_cmd(common, *force_n),
        Command::Press(a) => press_cmd(a),
        Command::Campaign(a) => campaign_cmd(a),
        Command::Sweep(a) => sweep_cmd(a),
        Command::Wall(a) => wall_cmd(a),
        Command::Urdf { file, json } => urdf_cmd(file, *json),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
