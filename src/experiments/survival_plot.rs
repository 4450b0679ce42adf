//! The Kaplan-Meier figure beside Figs. 9 and 10: the fraction of targets still free by time, one step curve per contender, censoring marks and the number at risk under the axis.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::experiments::drawing::{Drawing, Drawn, LABEL_PX, TICK_PX, style_of, text_style, tick};
use crate::experiments::survival::KaplanMeier;

/// One contender's curve.
pub(crate) struct Curve {
    /// The contender's name.
    pub name: String,
    /// Its estimate, every trial counted.
    pub estimate: KaplanMeier,
}

/// The figure: the curves up to the time limit.
pub(crate) struct SurvivalFigure<'a> {
    /// A title, when asked for.
    pub title: Option<&'a str>,
    /// The curves, in the comparison's order.
    pub curves: Vec<Curve>,
    /// The time axis ends here: the time limit (the longest run), s.
    pub limit_s: f64,
}

/// The times the number-at-risk row is given at: 0 and four more evenly
/// up to the limit, on round tick values.
fn risk_times(limit_s: f64) -> Vec<f64> {
    (0..5).map(|k| f64::from(k) * limit_s / 4.0).collect()
}

/// How many of `estimate`'s trials are still watched (free and not yet
/// censored) at `time_s`.
pub(crate) fn at_risk(estimate: &KaplanMeier, time_s: f64) -> usize {
    let gone: usize = estimate
        .steps
        .iter()
        .take_while(|s| s.time_s < time_s)
        .map(|s| s.captured + s.censored)
        .sum();
    estimate.trials - gone
}

/// The step curve's corners: from (0, 1), down at each capture.
fn corners(estimate: &KaplanMeier, limit_s: f64) -> Vec<(f64, f64)> {
    let mut points = vec![(0.0, 1.0)];
    let mut free = 1.0;
    for step in &estimate.steps {
        if step.captured > 0 {
            points.push((step.time_s, free));
            points.push((step.time_s, step.free));
            free = step.free;
        }
    }
    let end = estimate.steps.last().map_or(limit_s, |s| s.time_s);
    points.push((end, free));
    points
}

impl Drawing for SurvivalFigure<'_> {
    fn title(&self) -> &str {
        self.title.unwrap_or("Targets still free by time")
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, scale: f64) -> Drawn {
        let px = |v: f64| (v * scale).round() as i32;
        let upx = |v: f64| (v * scale).round().max(1.0) as u32;
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        root.fill(&WHITE).map_err(err)?;
        let mut area = root.clone();
        if let Some(title) = self.title {
            area = area
                .titled(title, text_style(LABEL_PX * scale))
                .map_err(err)?;
        }
        let font = text_style(TICK_PX * scale);
        let row_height = px(TICK_PX + 3.0);
        // The legend strip: a line per contender, then the censoring mark.
        let (legend, rest) = area.split_vertically(row_height + px(2.0));
        let mut x = px(6.0);
        let swatch = px(12.0);
        for curve in &self.curves {
            let style = style_of(&curve.name);
            let y = row_height / 2 + px(1.0);
            legend
                .draw(&PathElement::new(
                    vec![(x, y), (x + swatch, y)],
                    style.color.stroke_width(upx(line_width(style.filled))),
                ))
                .map_err(err)?;
            let label = curve.name.clone();
            legend
                .draw(&Text::new(
                    label.clone(),
                    (x + swatch + px(3.0), y),
                    font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
                ))
                .map_err(err)?;
            let width = legend
                .estimate_text_size(&label, &font)
                .map_or(px(50.0), |(w, _)| w as i32);
            x += swatch + width + px(12.0);
        }
        let y = row_height / 2 + px(1.0);
        let grey = RGBColor(90, 90, 90).stroke_width(upx(1.0));
        legend
            .draw(&PathElement::new(
                vec![(x + px(3.0), y - px(3.0)), (x + px(3.0), y + px(3.0))],
                grey,
            ))
            .map_err(err)?;
        legend
            .draw(&Text::new(
                "censored (still free)",
                (x + px(8.0), y),
                font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(err)?;

        // The number at risk: a header and a row per contender under the axis.
        let table_height = row_height * (self.curves.len() as i32 + 1);
        let rest_height = rest.dim_in_pixel().1 as i32;
        let (plot_area, table) = rest.split_vertically(rest_height - table_height);
        let mut chart = ChartBuilder::on(&plot_area)
            .margin_top(px(4.0))
            .margin_left(px(3.0))
            .margin_right(px(10.0))
            .x_label_area_size(px(3.1 * TICK_PX))
            .y_label_area_size(px(4.4 * TICK_PX))
            .build_cartesian_2d(0.0..self.limit_s.max(1e-9), 0.0..1.02)
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .bold_line_style(RGBColor(225, 225, 225).stroke_width(upx(0.5)))
            .light_line_style(TRANSPARENT)
            .x_labels(5)
            .x_label_formatter(&|x| tick(*x))
            .y_labels(6)
            .y_label_formatter(&|y| tick(*y))
            .label_style(text_style(TICK_PX * scale))
            .axis_desc_style(text_style(LABEL_PX * scale))
            .x_desc("time (s)")
            .y_desc("still free")
            .axis_style(BLACK.stroke_width(upx(0.75)))
            .draw()
            .map_err(err)?;
        for curve in &self.curves {
            let style = style_of(&curve.name);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    corners(&curve.estimate, self.limit_s),
                    style.color.stroke_width(upx(line_width(style.filled))),
                )))
                .map_err(err)?;
            let mark = px(2.5);
            let tick_style = style.color.stroke_width(upx(1.0));
            chart
                .draw_series(
                    curve
                        .estimate
                        .steps
                        .iter()
                        .filter(|s| s.censored > 0)
                        .map(|s| {
                            EmptyElement::at((s.time_s, s.free))
                                + PathElement::new(vec![(0, -mark), (0, mark)], tick_style)
                        }),
                )
                .map_err(err)?;
        }

        // Where the plot's time axis lies, in the table's own pixels.
        let x_range = chart.plotting_area().get_pixel_range().0;
        let table_left = table.get_base_pixel().0;
        let x_of = |t: f64| {
            x_range.start - table_left
                + ((t / self.limit_s.max(1e-9)) * f64::from(x_range.end - x_range.start)) as i32
        };
        let label_x = x_range.start - table_left - px(4.0);
        let row_y = |row: i32| row * row_height + row_height / 2;
        table
            .draw(&Text::new(
                "at risk",
                (label_x, row_y(0)),
                font.clone().pos(Pos::new(HPos::Right, VPos::Center)),
            ))
            .map_err(err)?;
        for (k, curve) in self.curves.iter().enumerate() {
            let row = k as i32 + 1;
            let color = style_of(&curve.name).color;
            table
                .draw(&Text::new(
                    curve.name.clone(),
                    (label_x, row_y(row)),
                    font.clone()
                        .color(&color)
                        .pos(Pos::new(HPos::Right, VPos::Center)),
                ))
                .map_err(err)?;
            let times = risk_times(self.limit_s);
            for (j, &t) in times.iter().enumerate() {
                // The first count starts at the axis, clear of the names;
                // the last ends at it; the others centre on their tick.
                let anchor = match j {
                    0 => HPos::Left,
                    j if j + 1 == times.len() => HPos::Right,
                    _ => HPos::Center,
                };
                table
                    .draw(&Text::new(
                        at_risk(&curve.estimate, t).to_string(),
                        (x_of(t), row_y(row)),
                        font.clone().pos(Pos::new(anchor, VPos::Center)),
                    ))
                    .map_err(err)?;
            }
        }
        root.present().map_err(err)
    }
}

/// A filled style (rigid's dots) draws a heavier line than a hollow one,
/// so the curves part in grey print too.
fn line_width(filled: bool) -> f64 {
    if filled { 1.8 } else { 1.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::survival::Observation;

    fn trials(times: &[(f64, bool)]) -> KaplanMeier {
        let observations: Vec<Observation> = times
            .iter()
            .map(|&(time_s, captured)| Observation { time_s, captured })
            .collect();
        KaplanMeier::fit(&observations)
    }

    #[test]
    fn at_risk_counts_those_still_watched_just_before_each_time() {
        let km = trials(&[
            (5.0, true),
            (5.0, true),
            (8.0, false),
            (12.0, true),
            (30.0, false),
        ]);
        assert_eq!(at_risk(&km, 0.0), 5);
        assert_eq!(at_risk(&km, 5.0), 5);
        assert_eq!(at_risk(&km, 6.0), 3);
        assert_eq!(at_risk(&km, 10.0), 2);
        assert_eq!(at_risk(&km, 30.0), 1);
        assert_eq!(at_risk(&km, 31.0), 0);
    }

    #[test]
    fn the_curve_steps_down_only_at_captures() {
        let km = trials(&[(5.0, true), (8.0, false), (12.0, true), (30.0, false)]);
        let points = corners(&km, 30.0);
        // (0, 1) flat to 5, down to 3/4, flat to 12, down to 3/8, flat to 30.
        assert_eq!(
            points,
            [
                (0.0, 1.0),
                (5.0, 1.0),
                (5.0, 0.75),
                (12.0, 0.75),
                (12.0, 0.375),
                (30.0, 0.375)
            ]
        );
    }
}
