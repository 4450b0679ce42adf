//! The paper's Figs. 9 and 10 redrawn for a one-column figure: per-trial capture time and energy beside a box plot per contender, as SVG, PNG and PDF.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::Result;
use crate::experiments::contender_order::ContenderOrder;
use crate::experiments::drawing::{
    Drawing, Drawn, LABEL_PX, Style, TICK_PX, style_of, text_style, tick, write_figure,
};
use crate::experiments::survival::KaplanMeier;
use crate::experiments::survival_plot::{Curve, SurvivalFigure};
use crate::experiments::survival_summary::{observation, time_limit_s};
use crate::experiments::trial_result::TrialResult;
use crate::metrics::Outcome;

/// What to draw besides the data.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FigureOptions {
    /// Give each figure a title ("Capture time per trial", ...). Off by
    /// default: a paper's caption says it.
    pub titles: bool,
}

/// One contender's values by trial index (seed order): a capture's value,
/// or for a trial not captured by the time limit its censored value
/// (the limit itself for capture time).
struct Series {
    name: String,
    captured: Vec<(f64, f64)>,
    censored: Vec<(f64, f64)>,
}

fn series(
    rows: &[TrialResult],
    order: &ContenderOrder,
    value: impl Fn(&TrialResult) -> f64,
) -> Vec<Series> {
    let mut seeds: Vec<u64> = rows.iter().map(|r| r.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    order
        .names()
        .iter()
        .map(|name| {
            let mut s = Series {
                name: name.clone(),
                captured: Vec::new(),
                censored: Vec::new(),
            };
            for r in rows.iter().filter(|r| &r.algorithm == name) {
                let trial = seeds.binary_search(&r.seed).expect("seed listed") as f64 + 1.0;
                if r.outcome == Outcome::Captured && r.capture_time_s.is_some() {
                    s.captured.push((trial, value(r)));
                } else {
                    s.censored.push((trial, value(r)));
                }
            }
            s
        })
        .collect()
}

/// Min, quartiles and max (linear interpolation between order statistics).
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

struct Figure<'a> {
    title: Option<&'a str>,
    y_label: &'a str,
    data: &'a [Series],
    trials: usize,
    /// What a censored value is, for the legend ("at the 200 s limit").
    censored_note: &'a str,
}

impl Drawing for Figure<'_> {
    fn title(&self) -> &str {
        self.title.unwrap_or(self.y_label)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, scale: f64) -> Drawn {
        draw_figure(root, scale, self)
    }
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scale: f64,
    figure: &Figure,
) -> Drawn {
    let px = |v: f64| (v * scale).round() as i32;
    let upx = |v: f64| (v * scale).round().max(1.0) as u32;
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let mut area = root.clone();
    if let Some(title) = figure.title {
        area = area
            .titled(title, text_style(LABEL_PX * scale))
            .map_err(err)?;
    }
    // The legend is a strip above the plots, never over the data: one
    // entry per contender (with its count of trials not captured), then
    // what a cross means. Entries wrap into as many rows as they need.
    let marker = px(2.6);
    let font = text_style(TICK_PX * scale);
    let mut entries: Vec<(Option<Style>, String)> = figure
        .data
        .iter()
        .map(|s| {
            let label = if s.censored.is_empty() {
                s.name.clone()
            } else {
                format!("{}, {} not captured", s.name, s.censored.len())
            };
            (Some(style_of(&s.name)), label)
        })
        .collect();
    if figure.data.iter().any(|s| !s.censored.is_empty()) {
        entries.push((None, format!("not captured: {}", figure.censored_note)));
    }
    let width = area.dim_in_pixel().0 as i32;
    let row_height = px(TICK_PX + 4.0);
    let mut placed = Vec::new();
    let (mut x, mut row) = (px(6.0), 0);
    for (style, label) in entries {
        let text_width = area
            .estimate_text_size(&label, &font)
            .map_or(px(60.0), |(w, _)| w as i32);
        let entry_width = 3 * marker + text_width + px(10.0);
        if x > px(6.0) && x + entry_width > width {
            row += 1;
            x = px(6.0);
        }
        placed.push((x, row, style, label));
        x += entry_width;
    }
    let (legend, plots) = area.split_vertically((row + 1) * row_height + px(2.0));
    for (x, row, style, label) in placed {
        let y = row * row_height + row_height / 2 + px(1.0);
        match style {
            Some(style) => {
                let shape = if style.filled {
                    style.color.filled()
                } else {
                    style.color.stroke_width(upx(1.0))
                };
                legend
                    .draw(&Circle::new((x + marker, y), marker, shape))
                    .map_err(err)?;
            }
            None => {
                let cross = RGBColor(90, 90, 90).stroke_width(upx(1.0));
                let (cx, cy) = (x + marker, y);
                legend
                    .draw(&PathElement::new(
                        vec![(cx - marker, cy - marker), (cx + marker, cy + marker)],
                        cross,
                    ))
                    .map_err(err)?;
                legend
                    .draw(&PathElement::new(
                        vec![(cx - marker, cy + marker), (cx + marker, cy - marker)],
                        cross,
                    ))
                    .map_err(err)?;
            }
        }
        legend
            .draw(&Text::new(
                label,
                (x + 3 * marker, y),
                font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(err)?;
    }

    let all = || {
        figure
            .data
            .iter()
            .flat_map(|s| s.captured.iter().chain(&s.censored))
    };
    let y_max = all().map(|p| p.1).fold(0.0_f64, f64::max).max(1e-9) * 1.08;
    let box_share = (0.16 * figure.data.len().max(2) as f64).min(0.45);
    let split = (plots.dim_in_pixel().0 as f64 * (1.0 - box_share)) as u32;
    let (left, right) = plots.split_horizontally(split);
    let mesh_color = RGBColor(225, 225, 225);

    let mut chart = ChartBuilder::on(&left)
        .margin_top(px(4.0))
        .margin_left(px(3.0))
        .margin_right(px(6.0))
        .x_label_area_size(px(3.1 * TICK_PX))
        .y_label_area_size(px(4.4 * TICK_PX))
        .build_cartesian_2d(0.5..(figure.trials as f64 + 0.5), 0.0..y_max)
        .map_err(err)?;
    let trials = figure.trials;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .bold_line_style(mesh_color.stroke_width(upx(0.5)))
        .light_line_style(TRANSPARENT)
        .x_labels(trials.min(8))
        .x_label_formatter(&|x| {
            // Trials are whole numbers: no "2.5", no "2.0".
            let k = x.round();
            if (x - k).abs() < 1e-6 && k >= 1.0 && k <= trials as f64 {
                format!("{k:.0}")
            } else {
                String::new()
            }
        })
        .y_labels(5)
        .y_label_formatter(&|y| tick(*y))
        .label_style(text_style(TICK_PX * scale))
        .axis_desc_style(text_style(LABEL_PX * scale))
        .x_desc("trial (seed order)")
        .y_desc(figure.y_label)
        .axis_style(BLACK.stroke_width(upx(0.75)))
        .draw()
        .map_err(err)?;
    // Contenders side by side within a trial, so equal values stay visible.
    let dodge = |k: usize| 0.18 * (k as f64 - 0.5 * (figure.data.len() as f64 - 1.0));
    for (k, s) in figure.data.iter().enumerate() {
        let style = style_of(&s.name);
        let shape = if style.filled {
            style.color.filled()
        } else {
            style.color.stroke_width(upx(1.0))
        };
        let at = |&(x, y): &(f64, f64)| (x + dodge(k), y);
        chart
            .draw_series(s.captured.iter().map(|p| Circle::new(at(p), marker, shape)))
            .map_err(err)?;
        // A censored trial: a cross.
        let cross = style.color.stroke_width(upx(1.0));
        chart
            .draw_series(s.censored.iter().map(|p| {
                EmptyElement::at(at(p))
                    + PathElement::new(vec![(-marker, -marker), (marker, marker)], cross)
                    + PathElement::new(vec![(-marker, marker), (marker, -marker)], cross)
            }))
            .map_err(err)?;
    }

    let names: Vec<String> = figure.data.iter().map(|s| s.name.clone()).collect();
    let mut boxes = ChartBuilder::on(&right)
        .margin_top(px(4.0))
        .margin_right(px(4.0))
        .x_label_area_size(px(3.1 * TICK_PX))
        .y_label_area_size(px(0.5 * TICK_PX))
        .build_cartesian_2d(-0.5..(figure.data.len() as f64 - 0.5), 0.0..y_max)
        .map_err(err)?;
    boxes
        .configure_mesh()
        .disable_x_mesh()
        .bold_line_style(mesh_color.stroke_width(upx(0.5)))
        .light_line_style(TRANSPARENT)
        .x_labels(figure.data.len().max(1))
        .x_label_formatter(&|x| {
            let k = x.round();
            if (x - k).abs() < 1e-6 && k >= 0.0 {
                names.get(k as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_labels(5)
        .y_label_formatter(&|_| String::new())
        .label_style(text_style(TICK_PX * scale))
        .axis_style(BLACK.stroke_width(upx(0.75)))
        .draw()
        .map_err(err)?;
    for (k, s) in figure.data.iter().enumerate() {
        // Every trial counts: a censored one at its censored value, so a
        // quantile at or above the first censored rank is a lower bound.
        let values: Vec<f64> = s.captured.iter().chain(&s.censored).map(|p| p.1).collect();
        let Some([min, q1, median, q3, max]) = quartiles(&values) else {
            continue;
        };
        let x = k as f64;
        let w = 0.22;
        let color = style_of(&s.name).color;
        let thin = color.stroke_width(upx(0.75));
        boxes
            .draw_series([
                PathElement::new(vec![(x, min), (x, q1)], thin),
                PathElement::new(vec![(x, q3), (x, max)], thin),
                PathElement::new(vec![(x - 0.5 * w, min), (x + 0.5 * w, min)], thin),
                PathElement::new(vec![(x - 0.5 * w, max), (x + 0.5 * w, max)], thin),
                PathElement::new(
                    vec![(x - w, median), (x + w, median)],
                    color.stroke_width(upx(2.0)),
                ),
            ])
            .map_err(err)?;
        boxes
            .draw_series(std::iter::once(Rectangle::new(
                [(x - w, q1), (x + w, q3)],
                thin,
            )))
            .map_err(err)?;
    }
    root.present().map_err(err)
}

/// Write `time`, `survival` and `energy` figures (each as .svg, .png and
/// .pdf) into `dir`: every trial of every contender in `order`, a trial not
/// captured by the time limit as a cross at the limit (time) or at its
/// energy used up to the limit, and counted so in the box plot; the
/// Kaplan-Meier curves with a miss censored at the limit.
pub fn draw(
    dir: &Path,
    rows: &[TrialResult],
    order: &ContenderOrder,
    options: &FigureOptions,
    provenance: &str,
) -> Result<()> {
    let mut seeds: Vec<u64> = rows.iter().map(|r| r.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    let limits: Vec<f64> = rows
        .iter()
        .filter(|r| r.capture_time_s.is_none())
        .map(|r| r.sim_time_s)
        .collect();
    let limit_note = match (
        limits.first(),
        limits.iter().all(|l| Some(l) == limits.first()),
    ) {
        (Some(limit), true) => format!("drawn at the {} s limit", tick(*limit)),
        _ => "drawn at the time limit".to_owned(),
    };
    write_figure(
        &dir.join("time"),
        &Figure {
            title: options.titles.then_some("Capture time per trial"),
            y_label: "capture time (s)",
            data: &series(rows, order, |r| r.capture_time_s.unwrap_or(r.sim_time_s)),
            trials: seeds.len(),
            censored_note: &limit_note,
        },
        provenance,
    )?;
    let limit_s = time_limit_s(rows);
    write_figure(
        &dir.join("survival"),
        &SurvivalFigure {
            title: options.titles.then_some("Targets still free by time"),
            curves: order
                .names()
                .iter()
                .map(|name| Curve {
                    name: name.clone(),
                    estimate: KaplanMeier::fit(
                        &rows
                            .iter()
                            .filter(|r| &r.algorithm == name)
                            .map(|r| observation(r, limit_s))
                            .collect::<Vec<_>>(),
                    ),
                })
                .collect(),
            limit_s,
        },
        provenance,
    )?;
    write_figure(
        &dir.join("energy"),
        &Figure {
            title: options.titles.then_some("Hunter energy used per trial"),
            y_label: "energy used (% budget)",
            data: &series(rows, order, |r| 100.0 * r.energy_used),
            trials: seeds.len(),
            censored_note: "energy up to the time limit",
        },
        provenance,
    )
}
