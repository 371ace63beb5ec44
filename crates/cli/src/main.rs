//! `trowel`: the bricklaying simulator's command line, a shell over `trowel-sim` that parses,
//! calls and renders. Paper defaults everywhere, unit-suffixed flags, `--json` for one
//! machine-readable object. `main` is the only place an outcome becomes an exit code: 0 on
//! success, 2 with one `error: ...` line on bad input or failure.

mod args;
mod render;

use args::{
    scenario, scenario_name, scenario_or, CalibrateArgs, CampaignArgs, Cli, Command, PressArgs,
    SweepArgs, WallArgs,
};
use clap::Parser;
use std::process::ExitCode;
use trowel_sim::envelope::Envelope;
use trowel_sim::report::{
    CampaignReport, EnvelopeReport, FeedforwardReport, MismatchReport, ReachReport, SweepReport,
    UrdfReport,
};
use trowel_sim::wall::{build_wall, Layout, WallSettings};
use trowel_sim::{CampaignSpec, Method, MismatchSweep, PlantKind, SimError, SweepKind};

/// The scenario the main job (campaigns and the mismatch sweep) runs on without `--config`.
const STUDY_SCENARIO: &str = trowel_sim::scenario::MAIN_JOB_SCENARIO;

fn press(a: &PressArgs) -> Result<(), SimError> {
    let index = a.brick.unwrap_or(0);
    if a.brick.is_some() && a.common.config.is_none() {
        // The two commands default to different scenarios, so the same brick number names
        // different bricks unless the scenario is given.
        eprintln!(
            "note: without --config, `trowel press` runs on the paper's settings and `trowel campaign` \
             on the {STUDY_SCENARIO} scenario: add --config {STUDY_SCENARIO} (and the campaign's --seed) \
             to press the campaign's brick {index}"
        );
    }
    let mut s = scenario(&a.common)?;
    s.thickness.brick_mm = a.brick_thickness_mm.or(s.thickness.brick_mm);
    let cfg = s.to_si()?;
    let outputs = render::Outputs::open(&a.out)?;
    let brick = cfg.brick(index)?;
    let calibration = trowel_sim::Calibration::for_methods(&cfg, &[a.method])?;
    let run = trowel_sim::run_press(
        &cfg,
        &calibration,
        a.method,
        a.force_n,
        &brick,
        outputs.any(),
    )?;
    outputs.press(&cfg, &run, a.force_n, &brick)?;
    render::press(&run.summary, a.common.json);
    Ok(())
}

fn campaign(a: &CampaignArgs) -> Result<(), SimError> {
    let cfg = scenario_or(&a.common, Some(STUDY_SCENARIO))?.to_si()?;
    let paper = CampaignSpec::paper();
    let spec = CampaignSpec {
        methods: a.methods.clone().unwrap_or(paper.methods),
        forces_n: a.forces_n.clone().unwrap_or(paper.forces_n),
        runs: a.runs.unwrap_or(paper.runs),
    };
    spec.validate()?;
    let mut outputs = render::Outputs::open(&a.out)?.into_campaign(&cfg, &a.out_table)?;
    let options = trowel_sim::RunOptions {
        keep_traces: outputs.traces_wanted(),
        max_seconds: a.max_seconds,
        oracle_reach: a.oracle_reach,
    };
    // Ctrl-C ends the campaign cleanly with the statistics so far; a second one is the
    // default action again, should the first not be seen.
    let interrupted = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let flag = interrupted.clone();
    let _ = ctrlc::set_handler(move || {
        if flag.swap(true, std::sync::atomic::Ordering::Relaxed) {
            std::process::exit(130);
        }
    });
    let bar = render::progress(spec.presses() as u64, !a.common.json);
    let progress = |done: usize, _total: usize| {
        bar.set_position(done as u64);
        if interrupted.load(std::sync::atomic::Ordering::Relaxed) {
            std::ops::ControlFlow::Break(())
        } else {
            std::ops::ControlFlow::Continue(())
        }
    };
    let mut simulated_s = 0.0;
    let started = std::time::Instant::now();
    let mut run = || {
        trowel_sim::stream_campaign(&cfg, &spec, &options, &progress, &mut |p| {
            simulated_s += p.summary.duration_s;
            outputs.press(p)
        })
    };
    let outcome = match a.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| SimError::Output {
                path: "threads".into(),
                reason: e.to_string(),
            })?
            .install(run)?,
        None => run()?,
    };
    let wall_s = started.elapsed().as_secs_f64();
    bar.finish_and_clear();
    outputs.finish(&spec)?;
    render::campaign(
        &CampaignReport::new(
            scenario_name(&a.common, STUDY_SCENARIO),
            cfg.plant(),
            cfg.seed(),
            outcome,
            spec.runs,
        )?
        .timed(simulated_s, wall_s),
        a.common.json,
    );
    Ok(())
}

fn sweep(a: &SweepArgs) -> Result<(), SimError> {
    if a.kind == SweepKind::Mismatch {
        return mismatch_sweep(a);
    }
    if a.kind == SweepKind::Envelope {
        return envelope_sweep(a);
    }
    if a.oracle_reach {
        return Err(SimError::Parse {
            path: "--oracle-reach".into(),
            reason: format!(
                "the oracle reach is measured by `sweep envelope` and `campaign`, not `sweep {}`",
                a.kind.name()
            ),
        });
    }
    let cfg = scenario(&a.common)?.to_si()?;
    let outputs = render::Outputs::open(&a.out)?;
    let family = trowel_sim::Sweep::of(a.kind, &cfg).ok_or(SimError::UnknownName {
        what: "press family",
        given: a.kind.name().into(),
        known: "thickness, force",
    })?;
    let methods = a.methods.clone().unwrap_or(vec![family.method]);
    let mut runs = Vec::new();
    for method in methods {
        let sweep = trowel_sim::Sweep {
            method,
            ..family.clone()
        };
        runs.extend(trowel_sim::run_sweep(&cfg, &sweep)?);
    }
    outputs.sweep(&family, &runs)?;
    render::sweep(&SweepReport::of(a.kind, &runs), a.common.json);
    Ok(())
}

fn mismatch_sweep(a: &SweepArgs) -> Result<(), SimError> {
    let cfg = scenario_or(&a.common, Some(STUDY_SCENARIO))?.to_si()?;
    let paper = MismatchSweep::paper();
    let sweep = MismatchSweep {
        campaign: CampaignSpec {
            methods: a.methods.clone().unwrap_or(paper.campaign.methods),
            forces_n: a.force_n.map_or(paper.campaign.forces_n, |f| vec![f]),
            runs: a.runs.unwrap_or(paper.campaign.runs),
        },
        ..paper
    };
    sweep.campaign.validate()?;
    // A mismatch sweep logs no presses: only its plot is written.
    let outputs = render::Outputs::open(&args::Outputs {
        mcap: None,
        live: None,
        ..a.out.clone()
    })?;
    let bar = render::progress(
        (sweep.campaign.presses() * sweep.levels.len()) as u64,
        !a.common.json,
    );
    let progress = |done: usize, _: usize| {
        bar.set_position(done as u64);
        std::ops::ControlFlow::Continue(())
    };
    let levels = trowel_sim::run_mismatch_sweep(&cfg, &sweep, &progress)?;
    bar.finish_and_clear();
    let report = MismatchReport {
        scenario: scenario_name(&a.common, STUDY_SCENARIO),
        plant: cfg.plant(),
        f_d_n: sweep.campaign.forces_n[0],
        runs: sweep.campaign.runs,
        levels,
    };
    outputs.mismatch(&report)?;
    render::mismatch(&report, a.common.json);
    Ok(())
}

fn envelope_sweep(a: &SweepArgs) -> Result<(), SimError> {
    let base = scenario_or(&a.common, Some(STUDY_SCENARIO))?;
    let envelope = Envelope {
        axes: a
            .grid
            .iter()
            .map(|g| args::grid_axis(g))
            .collect::<Result<_, _>>()?,
        campaign: CampaignSpec {
            methods: a
                .methods
                .clone()
                .unwrap_or(vec![Method::Feedback, Method::Adaptive]),
            forces_n: a.forces_n.clone().unwrap_or(CampaignSpec::paper().forces_n),
            runs: a.runs.unwrap_or(CampaignSpec::paper().runs),
        },
        oracle_reach: a.oracle_reach,
    };
    envelope.validate(&base)?;
    if a.out.plot.is_some() && envelope.axes.len() > 2 {
        return Err(SimError::Parse {
            path: "--plot".into(),
            reason: format!(
                "the heatmaps show one or two --grid keys, and {} were given: drop --plot or a key",
                envelope.axes.len()
            ),
        });
    }
    // An envelope logs no presses: only its plot is written.
    let outputs = render::Outputs::open(&args::Outputs {
        mcap: None,
        live: None,
        ..a.out.clone()
    })?;
    let points = envelope.points().len();
    let bar = render::progress(
        (envelope.campaign.presses() * points) as u64,
        !a.common.json,
    );
    let progress = |done: usize, _: usize| {
        bar.set_position(done as u64);
        std::ops::ControlFlow::Continue(())
    };
    let rows = trowel_sim::envelope::run_envelope(&base, &envelope, &progress)?;
    bar.finish_and_clear();
    let report = EnvelopeReport {
        scenario: scenario_name(&a.common, STUDY_SCENARIO),
        plant: base.to_si()?.plant(),
        runs: envelope.campaign.runs,
        keys: envelope.axes.iter().map(|x| x.key.clone()).collect(),
        rows,
    };
    outputs.envelope(&report)?;
    render::envelope(&report, a.common.json);
    Ok(())
}

fn wall(a: &WallArgs) -> Result<(), SimError> {
    let mut s = scenario(&a.common)?;
    s.run.plant = PlantKind::Arm;
    let cfg = s.to_si()?;
    let layout = Layout::load(&a.layout, cfg.mortar().gap)?;
    let outputs = render::Outputs::open(&a.out)?;
    let methods = a.method.clone().unwrap_or(Method::ALL.to_vec());
    let settings = WallSettings::paper();
    let walls = methods
        .iter()
        .map(|&m| build_wall(&cfg, &layout, m, a.force_n, &settings))
        .collect::<Result<Vec<_>, _>>()?;
    outputs.walls(&layout, &walls)?;
    render::walls(&layout, &walls, a.common.json)?;
    Ok(())
}

fn calibrate(a: &CalibrateArgs) -> Result<(), SimError> {
    use trowel_sim::plant_fit::{fit, save_fitted, validate, FitSettings, Targets};
    let base = scenario(&a.common)?;
    let targets = Targets::load(&a.targets)?;
    let mut validation = Vec::new();
    for path in &a.validate {
        validation.extend(Targets::load(path)?.cells);
    }
    let mut settings = FitSettings::new(a.fit.clone());
    settings.runs = a.runs.unwrap_or(settings.runs);
    settings.max_iterations = a.max_iterations.unwrap_or(settings.max_iterations);
    settings.seed = base.run.seed;
    // The output is checked before the fit runs, so a bad path fails first.
    if let Some(out) = &a.out {
        let partial = SimError::partial_path(out);
        std::fs::write(&partial, "").map_err(|e| SimError::output(out, e))?;
        let _ = std::fs::remove_file(partial);
    }
    let bar = render::spinner(!a.common.json);
    let mut report = fit(&base, &targets, &settings, &mut |n| {
        bar.set_message(format!("{n} simulated campaigns"))
    })?;
    if !validation.is_empty() {
        report = validate(report, &Targets::new(validation)?, &settings)?;
    }
    bar.finish_and_clear();
    if let Some(out) = &a.out {
        let command: Vec<String> = std::env::args().collect();
        save_fitted(
            &report,
            &a.targets.display().to_string(),
            &command.join(" "),
            out,
        )?;
    }
    render::calibrate(&report, a.common.json);
    Ok(())
}

fn run(cli: &Cli) -> Result<(), SimError> {
    match &cli.command {
        Command::Reach(c) => {
            render::reach(&ReachReport::of(&scenario(c)?.nominal_press()?)?, c.json);
        }
        Command::Feedforward { common, force_n } => {
            let nominal = scenario(common)?.nominal_press()?;
            render::feedforward(&FeedforwardReport::of(&nominal, *force_n)?, common.json);
        }
        Command::Press(a) => press(a)?,
        Command::Campaign(a) => campaign(a)?,
        Command::Sweep(a) => sweep(a)?,
        Command::Wall(a) => wall(a)?,
        Command::Calibrate(a) => calibrate(a)?,
        Command::Urdf { file, json } => {
            let model = trowel_robot::Model::from_urdf_file(file)?;
            render::urdf(&UrdfReport::of(&model), *json);
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(&Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", args::in_flag_terms(&e));
            ExitCode::from(2)
        }
    }
}
