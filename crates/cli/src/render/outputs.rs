//! The files and streams a command writes: the MCAP log and live view, the Parquet table and the
//! PNG plots, opened before any simulation so a bad path fails first.

use std::path::PathBuf;
use trowel_sim::log::{LiveOptions, LogRate, McapLog};
use trowel_sim::plot::{plot_campaign, plot_mismatch, plot_presses, plot_wall_forces, Series};
use trowel_sim::report::{EnvelopeReport, MismatchReport};
use trowel_sim::row::PressRow;
use trowel_sim::sweep::{Sweep, SweepRun};
use trowel_sim::table::PressOutput;
use trowel_sim::wall::{Layout, WallBuild};
use trowel_sim::{
    BrickSpec, CampaignPress, CampaignSpec, PlantKind, PressRun, SimConfig, SimError,
};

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
    /// `table` its row goes into a Parquet file, or a dataset directory when `table` ends in `/`.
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
            table: table.as_deref().map(PressOutput::create).transpose()?,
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

    /// A robustness envelope: heatmaps of each method's worst bias and spread.
    pub fn envelope(self, report: &EnvelopeReport) -> Result<(), SimError> {
        if let Some(p) = &self.plot {
            trowel_sim::envelope_plot::plot_envelope(p, report)?;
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
    table: Option<PressOutput>,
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
