//! What a sweep found: a table per setting and contender, and one figure per swept key (capture rate and median capture time against the key's values).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;

use crate::error::Result;
use crate::experiments::comparison::plural;
use crate::experiments::comparison_summary::{ComparisonSummary, summarize};
use crate::experiments::contender_order::ContenderOrder;
use crate::experiments::drawing::{
    Drawing, Drawn, LABEL_PX, TICK_PX, style_of, text_style, tick, write_figure,
};

use crate::experiments::sweep::SweepAxis;
use crate::experiments::trial_result::TrialResult;
use crate::files::write_atomically;
use crate::provenance::Provenance;

/// One combination of the swept keys and its trials.
#[derive(Debug, Clone)]
pub struct SweepPoint {
    /// The `--set` values of this point.
    pub settings: Vec<(String, String)>,
    /// Its trials.
    pub rows: Vec<TrialResult>,
}

/// `summary.json` of a sweep: the study's record, then each setting's comparison.
#[derive(Serialize)]
struct SweepFile<'a> {
    provenance: &'a Provenance,
    points: Vec<PointSummary<'a>>,
}

#[derive(Serialize)]
struct PointSummary<'a> {
    settings: &'a [(String, String)],
    #[serde(flatten)]
    summary: ComparisonSummary,
}

fn cell(value: Option<f64>, scale: f64, digits: usize) -> String {
    value.map_or_else(|| "-".to_owned(), |v| format!("{:.*}", digits, v * scale))
}

/// The table `corral sweep` prints and writes to `summary.txt`: per
/// setting and contender, trials, captures, and the medians over captures.
pub fn sweep_table(points: &[SweepPoint], order: &ContenderOrder) -> String {
    let keys: Vec<&str> = points
        .first()
        .map(|p| p.settings.iter().map(|(k, _)| k.as_str()).collect())
        .unwrap_or_default();
    let key_width: Vec<usize> = keys
        .iter()
        .enumerate()
        .map(|(k, key)| {
            points
                .iter()
                .map(|p| p.settings[k].1.len())
                .fold(key.len(), usize::max)
        })
        .collect();
    let name_width = order.names().iter().map(String::len).fold(9, usize::max);
    let mut text = String::new();
    for (k, key) in keys.iter().enumerate() {
        text.push_str(&format!("{key:<w$}  ", w = key_width[k]));
    }
    text.push_str(&format!(
        "{:<name_width$}  trials  captured   rate  time median (s)  energy median (%)\n",
        "algorithm"
    ));
    for point in points {
        let summary = summarize(&point.rows, order);
        for a in &summary.algorithms {
            for (k, (_, value)) in point.settings.iter().enumerate() {
                text.push_str(&format!("{value:<w$}  ", w = key_width[k]));
            }
            text.push_str(&format!(
                "{:<name_width$}  {:>6}  {:>8}  {:>4.0}%  {:>15}  {:>17}\n",
                a.algorithm,
                a.trials,
                a.captured,
                100.0 * a.capture_rate,
                cell(a.capture_time_s.median, 1.0, 2),
                cell(a.energy_used.median, 100.0, 1),
            ));
        }
    }
    text
}

/// A contender's name and, per value of a key, its capture rate and
/// median capture time.
type KeySeries = (String, Vec<(f64, Option<f64>)>);

/// One swept key's figure: per value of the key (the other keys pooled),
/// each contender's capture rate and median capture time over captures.
struct KeyFigure<'a> {
    key: &'a str,
    values: &'a [String],
    /// Per contender: its name, then per value (capture rate, median time).
    series: Vec<KeySeries>,
}

impl Drawing for KeyFigure<'_> {
    fn title(&self) -> &str {
        self.key
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, scale: f64) -> Drawn {
        let px = |v: f64| (v * scale).round() as i32;
        let upx = |v: f64| (v * scale).round().max(1.0) as u32;
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        root.fill(&WHITE).map_err(err)?;
        let legend_height = px(LABEL_PX + 4.0);
        let (legend, plots) = root.split_vertically(legend_height);
        let mut x = px(6.0);
        let marker = px(2.6);
        for (name, _) in &self.series {
            let style = style_of(name);
            let shape = if style.filled {
                style.color.filled()
            } else {
                style.color.stroke_width(upx(1.0))
            };
            let y = px(LABEL_PX / 2.0 + 2.0);
            legend
                .draw(&Circle::new((x + marker, y), marker, shape))
                .map_err(err)?;
            legend
                .draw(&Text::new(
                    name.clone(),
                    (x + 3 * marker, y),
                    text_style(TICK_PX * scale).pos(plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Left,
                        plotters::style::text_anchor::VPos::Center,
                    )),
                ))
                .map_err(err)?;
            let width = legend
                .estimate_text_size(name, &text_style(TICK_PX * scale))
                .map_or(px(50.0), |(w, _)| w as i32);
            x += width + 3 * marker + px(10.0);
        }
        let (top, bottom) = plots.split_vertically(plots.dim_in_pixel().1 / 2);
        let n = self.values.len();
        let values = self.values;
        let label = |x: &f64| {
            let k = x.round();
            if (x - k).abs() < 1e-6 && k >= 0.0 {
                values.get(k as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        };
        let time_max = self
            .series
            .iter()
            .flat_map(|(_, v)| v.iter().filter_map(|p| p.1))
            .fold(0.0_f64, f64::max)
            .max(1e-9)
            * 1.1;
        for (panel, y_label, y_max) in [
            (&top, "capture rate (%)", 105.0),
            (&bottom, "median capture (s)", time_max),
        ] {
            let is_rate = y_max == 105.0;
            let mut chart = ChartBuilder::on(panel)
                .margin_top(px(3.0))
                .margin_right(px(8.0))
                .x_label_area_size(if is_rate { px(4.0) } else { px(2.6 * TICK_PX) })
                .y_label_area_size(px(3.6 * TICK_PX))
                .build_cartesian_2d(-0.5..(n as f64 - 0.5), 0.0..y_max)
                .map_err(err)?;
            let mut mesh = chart.configure_mesh();
            mesh.disable_x_mesh()
                .bold_line_style(RGBColor(225, 225, 225).stroke_width(upx(0.5)))
                .light_line_style(TRANSPARENT)
                .x_labels(n.max(1))
                .x_label_formatter(&label)
                .y_labels(4)
                .y_label_formatter(&|y| tick(*y))
                .label_style(text_style(TICK_PX * scale))
                .axis_desc_style(text_style(TICK_PX * scale))
                .y_desc(y_label)
                .axis_style(BLACK.stroke_width(upx(0.75)));
            if !is_rate {
                mesh.x_desc(self.key);
            } else {
                mesh.x_label_formatter(&|_| String::new());
            }
            mesh.draw().map_err(err)?;
            for (name, points) in &self.series {
                let style = style_of(name);
                let shape = if style.filled {
                    style.color.filled()
                } else {
                    style.color.stroke_width(upx(1.0))
                };
                let line: Vec<(f64, f64)> = points
                    .iter()
                    .enumerate()
                    .filter_map(|(k, (rate, time))| {
                        let y = if is_rate { Some(100.0 * rate) } else { *time };
                        y.map(|y| (k as f64, y))
                    })
                    .collect();
                chart
                    .draw_series(LineSeries::new(
                        line.clone(),
                        style.color.stroke_width(upx(0.75)),
                    ))
                    .map_err(err)?;
                chart
                    .draw_series(line.iter().map(|&p| Circle::new(p, marker, shape)))
                    .map_err(err)?;
            }
        }
        root.present().map_err(err)
    }
}

/// Write `sweep.csv`'s companions into `dir`: `summary.txt` (the table),
/// `summary.json` (provenance and each setting's comparison) and one
/// figure per swept key, `sweep-<key>.{svg,png,pdf}`.
pub fn write_sweep_outputs(
    dir: &Path,
    axes: &[SweepAxis],
    points: &[SweepPoint],
    provenance: &Provenance,
) -> Result<String> {
    let order = ContenderOrder::new(&provenance.algorithms, Some(&provenance.reference))?;
    let table = sweep_table(points, &order);
    let header = format!(
        "{} ({}, {} per contender)\n",
        provenance.world,
        plural(points.len(), "setting"),
        plural(provenance.trials, "trial")
    );
    write_atomically(
        &dir.join("summary.txt"),
        (header.clone() + &table).as_bytes(),
    )?;
    let file = SweepFile {
        provenance,
        points: points
            .iter()
            .map(|p| PointSummary {
                settings: &p.settings,
                summary: summarize(&p.rows, &order),
            })
            .collect(),
    };
    let json = serde_json::to_string_pretty(&file).expect("a sweep summary serialises") + "\n";
    write_atomically(&dir.join("summary.json"), json.as_bytes())?;
    for (k, axis) in axes.iter().enumerate() {
        let series = order
            .names()
            .iter()
            .map(|name| {
                let per_value = axis
                    .values
                    .iter()
                    .map(|value| {
                        let pooled: Vec<TrialResult> = points
                            .iter()
                            .filter(|p| &p.settings[k].1 == value)
                            .flat_map(|p| p.rows.iter().filter(|r| &r.algorithm == name).cloned())
                            .collect();
                        let summary = summarize(&pooled, &order);
                        let mine = summary.algorithms.iter().find(|a| &a.algorithm == name);
                        (
                            mine.map_or(0.0, |a| a.capture_rate),
                            mine.and_then(|a| a.capture_time_s.median),
                        )
                    })
                    .collect();
                (name.clone(), per_value)
            })
            .collect();
        let figure = KeyFigure {
            key: &axis.key,
            values: &axis.values,
            series,
        };
        let stem = dir.join(format!("sweep-{}", axis.key.replace(['/', '\\'], "_")));
        write_figure(&stem, &figure, &provenance.one_line())?;
    }
    Ok(header + &table)
}
