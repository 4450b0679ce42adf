//! The paper's Figs. 9 and 10 redrawn as SVG: per-trial capture time and
//! energy (hollow circles adaptive, filled dots rigid) beside a box plot per algorithm.

use std::path::Path;

use crate::files::write_atomically;

use plotters::prelude::*;

use crate::error::{CorralError, Result};
use crate::experiments::trial_result::TrialResult;

/// One algorithm's values, by trial index (seed order).
struct Series {
    algorithm: String,
    points: Vec<(f64, f64)>,
}

fn series(rows: &[TrialResult], value: impl Fn(&TrialResult) -> Option<f64>) -> Vec<Series> {
    let mut seeds: Vec<u64> = rows.iter().map(|r| r.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    let mut names: Vec<String> = rows.iter().map(|r| r.algorithm.clone()).collect();
    names.sort();
    names.dedup();
    names
        .into_iter()
        .map(|algorithm| Series {
            points: rows
                .iter()
                .filter(|r| r.algorithm == algorithm)
                .filter_map(|r| {
                    let trial = seeds.binary_search(&r.seed).expect("seed listed") as f64 + 1.0;
                    value(r).map(|v| (trial, v))
                })
                .collect(),
            algorithm,
        })
        .collect()
}

fn quartiles(values: &[f64]) -> Option<[f64; 5]> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let at = |q: f64| {
        let position = q * (v.len() - 1) as f64;
        let (low, high) = (position.floor() as usize, position.ceil() as usize);
        v[low] + (v[high] - v[low]) * (position - low as f64)
    };
    Some([v[0], at(0.25), at(0.5), at(0.75), v[v.len() - 1]])
}

fn draw_figure(
    path: &Path,
    title: &str,
    y_label: &str,
    data: &[Series],
    trials: usize,
) -> Result<()> {
    let plot_error = |e: String| CorralError::Write {
        path: path.to_owned(),
        source: std::io::Error::other(e),
    };
    // Drawn into memory and written in one rename, so a killed run never
    // leaves half a figure.
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 460)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_error(e.to_string()))?;
        let (left, right) = root.split_horizontally(690);
        let y_max = data
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .fold(0.0_f64, f64::max)
            .max(1e-9)
            * 1.1;
        let markers = |k: usize| -> ShapeStyle {
            if k == 0 {
                BLACK.stroke_width(1)
            } else if k == 1 {
                BLACK.filled()
            } else {
                RGBColor(200, 60, 60).filled()
            }
        };

        let mut chart = ChartBuilder::on(&left)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(62)
            .build_cartesian_2d(0.0..(trials as f64 + 1.0), 0.0..y_max)
            .map_err(|e| plot_error(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("trial (seed order)")
            .y_desc(y_label)
            .disable_x_mesh()
            .draw()
            .map_err(|e| plot_error(e.to_string()))?;
        for (k, s) in data.iter().enumerate() {
            let style = markers(k);
            let label = match k {
                0 => format!("{} (hollow)", s.algorithm),
                1 => format!("{} (filled)", s.algorithm),
                _ => s.algorithm.clone(),
            };
            chart
                .draw_series(s.points.iter().map(|&p| Circle::new(p, 4, style)))
                .map_err(|e| plot_error(e.to_string()))?
                .label(label)
                .legend(move |(x, y)| Circle::new((x, y), 4, style));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| plot_error(e.to_string()))?;

        let mut boxes = ChartBuilder::on(&right)
            .caption("distribution", ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(62)
            .build_cartesian_2d(-0.5..(data.len() as f64 - 0.5), 0.0..y_max)
            .map_err(|e| plot_error(e.to_string()))?;
        let names: Vec<String> = data.iter().map(|s| s.algorithm.clone()).collect();
        boxes
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(data.len().max(1))
            .x_label_formatter(&|x| {
                let k = x.round();
                if (x - k).abs() < 1e-6 && k >= 0.0 {
                    names.get(k as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .y_desc(y_label)
            .draw()
            .map_err(|e| plot_error(e.to_string()))?;
        for (k, s) in data.iter().enumerate() {
            let values: Vec<f64> = s.points.iter().map(|p| p.1).collect();
            let Some([min, q1, median, q3, max]) = quartiles(&values) else {
                continue;
            };
            let x = k as f64;
            let w = 0.25;
            let elements: Vec<PathElement<(f64, f64)>> = vec![
                PathElement::new(vec![(x, min), (x, q1)], BLACK.stroke_width(1)),
                PathElement::new(vec![(x, q3), (x, max)], BLACK.stroke_width(1)),
                PathElement::new(
                    vec![(x - 0.5 * w, min), (x + 0.5 * w, min)],
                    BLACK.stroke_width(1),
                ),
                PathElement::new(
                    vec![(x - 0.5 * w, max), (x + 0.5 * w, max)],
                    BLACK.stroke_width(1),
                ),
                PathElement::new(
                    vec![(x - w, median), (x + w, median)],
                    BLACK.stroke_width(3),
                ),
            ];
            boxes
                .draw_series(std::iter::once(Rectangle::new(
                    [(x - w, q1), (x + w, q3)],
                    BLACK.stroke_width(1),
                )))
                .map_err(|e| plot_error(e.to_string()))?;
            boxes
                .draw_series(elements)
                .map_err(|e| plot_error(e.to_string()))?;
        }
        root.present().map_err(|e| plot_error(e.to_string()))?;
    }
    write_atomically(path, svg.as_bytes())
}

/// Write `time.svg` (capture time of captured trials) and `energy.svg` into `dir`.
pub fn draw(dir: &Path, rows: &[TrialResult]) -> Result<()> {
    let mut seeds: Vec<u64> = rows.iter().map(|r| r.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    draw_figure(
        &dir.join("time.svg"),
        "Capture time per trial (cf. the paper's Fig. 9)",
        "capture time (s, simulated)",
        &series(rows, |r| r.capture_time_s),
        seeds.len(),
    )?;
    draw_figure(
        &dir.join("energy.svg"),
        "Hunter energy used per trial (cf. the paper's Fig. 10)",
        "energy used (% of budget)",
        &series(rows, |r| Some(100.0 * r.energy_used)),
        seeds.len(),
    )
}
