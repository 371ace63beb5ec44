//! The robustness envelope as heatmaps (`trowel sweep envelope --plot`): for every method, its
//! worst bias |mean − F_d| / F_d and its worst F_max spread over the desired forces at each point
//! of a one- or two-key grid, every brick counted.

use crate::plot::fonts;
use crate::report::EnvelopeReport;
use crate::strategy::Method;
use crate::SimError;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// A value shown as text on its cell, its colour from white (0) to red (the panel's largest).
fn shade(value: f64, max: f64) -> RGBColor {
    let t = if max > 0.0 {
        (value / max).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let fade = |c: f64| (255.0 - t * (255.0 - c)) as u8;
    RGBColor(fade(214.0), fade(39.0), fade(40.0))
}

/// Heatmaps of `report`: one row of panels per method (worst bias, worst spread), the first key
/// across and the second (if any) down. Written to `path.partial` and renamed.
pub fn plot_envelope(path: &Path, report: &EnvelopeReport) -> Result<(), SimError> {
    if report.keys.len() > 2 {
        return Err(SimError::Parse {
            path: "--plot".into(),
            reason: format!(
                "the heatmaps show one or two --grid keys, and {} were given: drop --plot or a key",
                report.keys.len()
            ),
        });
    }
    fonts();
    let label = |v: &serde_json::Value| match v {
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    };
    let axis = |k: usize| -> Vec<String> {
        let mut seen: Vec<String> = Vec::new();
        for r in &report.rows {
            let v = r.point.get(k).map_or_else(String::new, label);
            if !seen.contains(&v) {
                seen.push(v);
            }
        }
        seen
    };
    let (xs, ys) = (
        axis(0),
        if report.keys.len() == 2 {
            axis(1)
        } else {
            vec![String::new()]
        },
    );
    let methods: Vec<Method> = report.rows.first().map_or(Vec::new(), |r| r.methods());
    // The worst over the forces of `method` at row `r`.
    let worst = |r: &crate::envelope::EnvelopeRow, m: Method, f: fn(&crate::CellStats) -> f64| {
        r.cells
            .iter()
            .filter(|c| c.method == m)
            .map(f)
            .fold(f64::NAN, f64::max)
    };
    let tmp = path.with_extension("partial.png");
    {
        let height = 120 + 330 * methods.len().max(1) as u32;
        let root = BitMapBackend::new(&tmp, (1300, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| SimError::output(path, e))?;
        let title = format!(
            "worst over F_d of bias and spread, every brick counted ({} scenario, {} plant, {} bricks)",
            report.scenario,
            report.plant.name(),
            report.runs
        );
        let root = root
            .titled(&title, ("sans-serif", 22))
            .map_err(|e| SimError::output(path, e))?;
        let panels = root.split_evenly((methods.len().max(1), 2));
        type Stat = (&'static str, fn(&crate::CellStats) -> f64);
        let stats: [Stat; 2] = [
            ("bias [%]", |c| c.bias_pct),
            ("F_max spread [N]", |c| c.f_max_std_n),
        ];
        for (i, &m) in methods.iter().enumerate() {
            for (j, (name, f)) in stats.iter().enumerate() {
                let area = &panels[2 * i + j];
                let max = report
                    .rows
                    .iter()
                    .map(|r| worst(r, m, *f))
                    .filter(|v| v.is_finite())
                    .fold(0.0, f64::max);
                let mut chart = ChartBuilder::on(area)
                    .caption(format!("{}: {name}", m.name()), ("sans-serif", 18))
                    .margin(12)
                    .x_label_area_size(40)
                    .y_label_area_size(70)
                    .build_cartesian_2d(
                        (0..xs.len().saturating_sub(1)).into_segmented(),
                        (0..ys.len().max(2) - 1).into_segmented(),
                    )
                    .map_err(|e| SimError::output(path, e))?;
                let key_y = report.keys.get(1).cloned().unwrap_or_default();
                let name_of = |names: &[String], v: &SegmentValue<usize>| match v {
                    SegmentValue::CenterOf(k) => names.get(*k).cloned().unwrap_or_default(),
                    _ => String::new(),
                };
                chart
                    .configure_mesh()
                    .disable_mesh()
                    .x_desc(report.keys[0].as_str())
                    .y_desc(key_y.as_str())
                    .x_labels(xs.len())
                    .y_labels(ys.len())
                    .x_label_formatter(&|v| name_of(&xs, v))
                    .y_label_formatter(&|v| name_of(&ys, v))
                    .draw()
                    .map_err(|e| SimError::output(path, e))?;
                let centred = ("sans-serif", 16)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Center, VPos::Center));
                for r in &report.rows {
                    let at = |k: usize, names: &[String]| {
                        let v = r.point.get(k).map_or_else(String::new, label);
                        names.iter().position(|n| *n == v).unwrap_or(0)
                    };
                    let x = at(0, &xs);
                    // One key: a single row spanning both segments of the y range.
                    let one = report.keys.len() == 1;
                    let (y, span) = if one { (0, 2) } else { (at(1, &ys), 1) };
                    let v = worst(r, m, *f);
                    chart
                        .draw_series([Rectangle::new(
                            [
                                (SegmentValue::Exact(x), SegmentValue::Exact(y)),
                                (SegmentValue::Exact(x + 1), SegmentValue::Exact(y + span)),
                            ],
                            shade(v, max).filled(),
                        )])
                        .map_err(|e| SimError::output(path, e))?;
                    let text = if j == 0 {
                        format!("{v:.2}")
                    } else {
                        format!("{v:.3}")
                    };
                    chart
                        .draw_series([Text::new(
                            text,
                            (
                                SegmentValue::CenterOf(x),
                                if one {
                                    SegmentValue::Exact(1)
                                } else {
                                    SegmentValue::CenterOf(y)
                                },
                            ),
                            centred.clone(),
                        )])
                        .map_err(|e| SimError::output(path, e))?;
                }
            }
        }
        root.present().map_err(|e| SimError::output(path, e))?;
    }
    std::fs::rename(&tmp, path).map_err(|e| SimError::output(path, e))
}
