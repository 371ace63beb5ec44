//! PNG plots with plotters: force (measured, true, estimated, desired) and velocity over time for
//! presses and sweeps (Fig. 9), and peak-force distributions per method for campaigns (Fig. 13).
//! Text uses the bundled DejaVu Sans, so no system font library is needed.

use crate::campaign::CampaignPress;
use crate::press::TraceRow;
use crate::strategy::Method;
use crate::SimError;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

pub(crate) fn fonts() {
    FONT.call_once(|| {
        // The font is valid TrueType bundled with the crate; registration cannot fail at run time.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../assets/DejaVuSans.ttf"),
        );
    });
}

/// One labelled press for [`plot_presses`].
pub struct Series<'a> {
    /// Legend label.
    pub label: String,
    /// The press's ticks.
    pub trace: &'a [TraceRow],
    /// Its desired peak force, N.
    pub f_d: f64,
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Force over time (true and measured; the estimate F_hat and F_d when one press is plotted)
/// above velocity over time, one colour per press. Written to `path.partial` and renamed.
pub fn plot_presses(path: &Path, title: &str, series: &[Series<'_>]) -> Result<(), SimError> {
    fonts();
    let tmp = path.with_extension("partial.png");
    {
        let root = BitMapBackend::new(&tmp, (1200, 900)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| SimError::output(path, e))?;
        let (top, bottom) = root.split_vertically(470);
        let t_max = series
            .iter()
            .filter_map(|s| s.trace.last().map(|r| r.t))
            .fold(0.1, f64::max);
        let f_max = series
            .iter()
            .flat_map(|s| s.trace.iter().map(|r| r.f_true.max(r.f_measured.min(1e3))))
            .fold(1.0f64, f64::max)
            .max(series.iter().map(|s| s.f_d).fold(0.0, f64::max))
            * 1.1;
        let v_max = series
            .iter()
            .flat_map(|s| s.trace.iter().map(|r| r.v * 1e3))
            .fold(0.5f64, f64::max)
            * 1.1;
        let mut fc = ChartBuilder::on(&top)
            .caption(title, ("sans-serif", 24))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_max, 0.0..f_max)
            .map_err(|e| SimError::output(path, e))?;
        fc.configure_mesh()
            .x_desc("time [s]")
            .y_desc("contact force [N]")
            .draw()
            .map_err(|e| SimError::output(path, e))?;
        let single = series.len() == 1;
        for (k, s) in series.iter().enumerate() {
            let c = COLORS[k % COLORS.len()];
            fc.draw_series(LineSeries::new(
                s.trace.iter().map(|r| (r.t, r.f_true)),
                c.stroke_width(2),
            ))
            .map_err(|e| SimError::output(path, e))?
            .label(if single {
                "true force".to_string()
            } else {
                s.label.clone()
            })
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], c.stroke_width(2)));
            if single {
                let m = COLORS[1];
                fc.draw_series(LineSeries::new(
                    s.trace
                        .iter()
                        .filter(|r| r.f_measured.is_finite())
                        .map(|r| (r.t, r.f_measured)),
                    m.mix(0.6),
                ))
                .map_err(|e| SimError::output(path, e))?
                .label("measured (compensated)")
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], m));
                let e = COLORS[2];
                fc.draw_series(LineSeries::new(
                    s.trace
                        .iter()
                        .filter_map(|r| r.f_hat.map(|f| (r.t, f.min(f_max)))),
                    e.stroke_width(2),
                ))
                .map_err(|e| SimError::output(path, e))?
                .label("estimated peak F_hat")
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], e));
            }
            let d = if single { COLORS[3] } else { c };
            fc.draw_series(DashedLineSeries::new(
                [(0.0, s.f_d), (t_max, s.f_d)],
                6,
                4,
                d.into(),
            ))
            .map_err(|e| SimError::output(path, e))?;
        }
        fc.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(|e| SimError::output(path, e))?;
        let mut vc = ChartBuilder::on(&bottom)
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_max, 0.0..v_max)
            .map_err(|e| SimError::output(path, e))?;
        vc.configure_mesh()
            .x_desc("time [s]")
            .y_desc("velocity [mm/s]")
            .draw()
            .map_err(|e| SimError::output(path, e))?;
        for (k, s) in series.iter().enumerate() {
            let c = COLORS[k % COLORS.len()];
            vc.draw_series(LineSeries::new(
                s.trace.iter().map(|r| (r.t, r.v * 1e3)),
                c.stroke_width(2),
            ))
            .map_err(|e| SimError::output(path, e))?;
        }
        root.present().map_err(|e| SimError::output(path, e))?;
    }
    std::fs::rename(&tmp, path).map_err(|e| SimError::output(path, e))
}

/// Peak-force distributions per method (every press, as the statistics count them), one panel
/// per desired force: the spread the paper's Fig. 13 and Table 3 compare.
pub fn plot_campaign(
    path: &Path,
    presses: &[CampaignPress],
    methods: &[Method],
    forces: &[f64],
) -> Result<(), SimError> {
    fonts();
    let tmp = path.with_extension("partial.png");
    {
        let root =
            BitMapBackend::new(&tmp, (1400, 360 * forces.len().max(1) as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| SimError::output(path, e))?;
        let panels = root.split_evenly((forces.len().max(1), 1));
        for (panel, &f_d) in panels.iter().zip(forces) {
            let vals = |m: Method| -> Vec<f64> {
                presses
                    .iter()
                    .filter(|p| p.summary.method == m && p.summary.f_d_n == f_d)
                    .map(|p| p.summary.f_max_n)
                    .collect()
            };
            let all: Vec<f64> = methods.iter().flat_map(|&m| vals(m)).collect();
            let lo = all.iter().cloned().fold(f_d, f64::min) - 0.2;
            let hi = all.iter().cloned().fold(f_d, f64::max) + 0.2;
            let bins = 60usize;
            let width = (hi - lo) / bins as f64;
            let counts = |v: &[f64]| -> Vec<u32> {
                let mut c = vec![0u32; bins];
                for x in v {
                    c[(((x - lo) / width) as usize).min(bins - 1)] += 1;
                }
                c
            };
            let peak = methods
                .iter()
                .map(|&m| counts(&vals(m)).into_iter().max().unwrap_or(0))
                .max()
                .unwrap_or(1)
                .max(1);
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("peak force, F_d = {f_d} N"), ("sans-serif", 20))
                .margin(10)
                .x_label_area_size(34)
                .y_label_area_size(50)
                .build_cartesian_2d(lo..hi, 0u32..peak + 1)
                .map_err(|e| SimError::output(path, e))?;
            chart
                .configure_mesh()
                .x_desc("peak contact force [N]")
                .y_desc("bricks")
                .draw()
                .map_err(|e| SimError::output(path, e))?;
            for (k, &m) in methods.iter().enumerate() {
                let c = COLORS[k % COLORS.len()];
                let cs = counts(&vals(m));
                chart
                    .draw_series(
                        cs.iter()
                            .enumerate()
                            .filter(|(_, &n)| n > 0)
                            .map(|(i, &n)| {
                                let x0 = lo + i as f64 * width;
                                Rectangle::new([(x0, 0), (x0 + width, n)], c.mix(0.5).filled())
                            }),
                    )
                    .map_err(|e| SimError::output(path, e))?
                    .label(m.name())
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 15, y + 5)], c.mix(0.5).filled())
                    });
            }
            chart
                .draw_series(DashedLineSeries::new(
                    [(f_d, 0), (f_d, peak + 1)],
                    6,
                    4,
                    BLACK.into(),
                ))
                .map_err(|e| SimError::output(path, e))?;
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(|e| SimError::output(path, e))?;
        }
        root.present().map_err(|e| SimError::output(path, e))?;
    }
    std::fs::rename(&tmp, path).map_err(|e| SimError::output(path, e))
}

/// Per-brick peak force of a built wall (Fig. 18): each leg unfolded into an elevation, one
/// rectangle per brick coloured from blue (low) to red (high) on the range shared by all panels.
pub fn plot_wall_forces(
    path: &Path,
    walls: &[(String, Vec<crate::wall::BrickResult>)],
    size: [f64; 3],
) -> Result<(), SimError> {
    fonts();
    let tmp = path.with_extension("partial.png");
    let all: Vec<f64> = walls
        .iter()
        .flat_map(|(_, r)| r.iter().map(|b| b.press.f_max_n))
        .collect();
    let (lo, hi) = (
        all.iter().cloned().fold(f64::INFINITY, f64::min),
        all.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
    );
    let color = |f: f64| {
        let t = if hi > lo { (f - lo) / (hi - lo) } else { 0.5 };
        RGBColor(
            (40.0 + 215.0 * t) as u8,
            (60.0 + 60.0 * (1.0 - (2.0 * t - 1.0).abs())) as u8,
            (255.0 - 215.0 * t) as u8,
        )
    };
    {
        let root =
            BitMapBackend::new(&tmp, (1400, 320 * walls.len().max(1) as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| SimError::output(path, e))?;
        for (panel, (name, bricks)) in root.split_evenly((walls.len().max(1), 1)).iter().zip(walls)
        {
            // Unfold: leg A (yaw 0) by x, leg B (yaw 90°) by y, placed after leg A.
            let x0 = bricks
                .iter()
                .map(|b| b.design.center[0])
                .fold(f64::INFINITY, f64::min);
            let y0 = bricks
                .iter()
                .map(|b| b.design.center[1])
                .fold(f64::INFINITY, f64::min);
            let leg_a = bricks
                .iter()
                .map(|b| b.design.center[0])
                .fold(f64::NEG_INFINITY, f64::max)
                - x0
                + size[0];
            let place = |b: &crate::wall::BrickResult| -> (f64, f64) {
                if b.design.yaw.abs() < 0.1 {
                    (b.design.center[0] - x0, b.design.center[2])
                } else {
                    (leg_a + 0.01 + b.design.center[1] - y0, b.design.center[2])
                }
            };
            let xs: Vec<f64> = bricks.iter().map(|b| place(b).0).collect();
            let zs: Vec<f64> = bricks.iter().map(|b| b.design.center[2]).collect();
            let (xmin, xmax) = (
                xs.iter().cloned().fold(f64::INFINITY, f64::min) - size[0],
                xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max) + size[0],
            );
            let (zmin, zmax) = (
                zs.iter().cloned().fold(f64::INFINITY, f64::min) - size[2],
                zs.iter().cloned().fold(f64::NEG_INFINITY, f64::max) + size[2],
            );
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("{name}: peak force per brick [{lo:.2}, {hi:.2}] N (blue to red); legs unfolded"), ("sans-serif", 20))
                .margin(10)
                .x_label_area_size(30)
                .y_label_area_size(50)
                .build_cartesian_2d(xmin * 1e3..xmax * 1e3, zmin * 1e3..zmax * 1e3)
                .map_err(|e| SimError::output(path, e))?;
            chart
                .configure_mesh()
                .x_desc("along the wall [mm]")
                .y_desc("height [mm]")
                .draw()
                .map_err(|e| SimError::output(path, e))?;
            for b in bricks {
                let (x, z) = place(b);
                let (hx, hz) = (size[0] / 2.0 * 1e3, size[2] / 2.0 * 1e3);
                chart
                    .draw_series([Rectangle::new(
                        [(x * 1e3 - hx, z * 1e3 - hz), (x * 1e3 + hx, z * 1e3 + hz)],
                        color(b.press.f_max_n).filled(),
                    )])
                    .map_err(|e| SimError::output(path, e))?;
                chart
                    .draw_series([Text::new(
                        format!("{:.2}", b.press.f_max_n),
                        (x * 1e3 - hx + 2.0, z * 1e3 + 1.5),
                        ("sans-serif", 13),
                    )])
                    .map_err(|e| SimError::output(path, e))?;
            }
        }
        root.present().map_err(|e| SimError::output(path, e))?;
    }
    std::fs::rename(&tmp, path).map_err(|e| SimError::output(path, e))
}

/// The mismatch sweep: mean relative error (%) and peak-force standard deviation (N) of every
/// method against the mortar mismatch (%), one line per method.
pub fn plot_mismatch(path: &Path, report: &crate::report::MismatchReport) -> Result<(), SimError> {
    fonts();
    let tmp = path.with_extension("partial.png");
    let methods: Vec<Method> = report
        .levels
        .first()
        .map_or(Vec::new(), |l| l.cells.iter().map(|c| c.method).collect());
    let x_max = report
        .levels
        .iter()
        .map(|l| l.mismatch_pct)
        .fold(0.0, f64::max)
        .max(1.0);
    {
        let root = BitMapBackend::new(&tmp, (1200, 900)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| SimError::output(path, e))?;
        let (top, bottom) = root.split_vertically(450);
        type Panel<'a, A> = (&'a A, &'a str, fn(&crate::CellStats) -> f64);
        let panels: [Panel<DrawingArea<_, _>>; 2] = [
            (&top, "mean absolute error |F_max - F_d| / F_d [%]", |c| {
                c.mae_pct
            }),
            (&bottom, "standard deviation of the peak force [N]", |c| {
                c.f_max_std_n
            }),
        ];
        for (area, label, value) in panels {
            let y_max = report
                .levels
                .iter()
                .flat_map(|l| l.cells.iter().map(value))
                .filter(|v| v.is_finite())
                .fold(0.0, f64::max)
                * 1.1;
            let mut chart = ChartBuilder::on(area)
                .caption(
                    format!(
                        "{} against the mortar mismatch, F_d = {} N ({} scenario, {} plant)",
                        label.split(" [").next().unwrap_or(label),
                        report.f_d_n,
                        report.scenario,
                        report.plant.name()
                    ),
                    ("sans-serif", 20),
                )
                .margin(10)
                .x_label_area_size(36)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..x_max, 0.0..y_max.max(1e-3))
                .map_err(|e| SimError::output(path, e))?;
            chart
                .configure_mesh()
                .x_desc("mortar mismatch [%]")
                .y_desc(label)
                .draw()
                .map_err(|e| SimError::output(path, e))?;
            for (k, &m) in methods.iter().enumerate() {
                let c = COLORS[k % COLORS.len()];
                let points: Vec<(f64, f64)> = report
                    .levels
                    .iter()
                    .filter_map(|l| {
                        l.cells
                            .iter()
                            .find(|x| x.method == m)
                            .map(|x| (l.mismatch_pct, value(x)))
                    })
                    .filter(|(_, y)| y.is_finite())
                    .collect();
                chart
                    .draw_series(LineSeries::new(points.clone(), c.stroke_width(2)))
                    .map_err(|e| SimError::output(path, e))?
                    .label(m.name())
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 18, y)], c.stroke_width(2))
                    });
                chart
                    .draw_series(points.iter().map(|&p| Circle::new(p, 4, c.filled())))
                    .map_err(|e| SimError::output(path, e))?;
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(|e| SimError::output(path, e))?;
        }
        root.present().map_err(|e| SimError::output(path, e))?;
    }
    std::fs::rename(&tmp, path).map_err(|e| SimError::output(path, e))
}
