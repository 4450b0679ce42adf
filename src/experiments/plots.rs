//! The paper's Figs. 9 and 10 redrawn for a one-column figure: per-trial capture time and energy beside a box plot per contender, as SVG, PNG and PDF.

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{CorralError, Result};
use crate::experiments::contender_order::ContenderOrder;
use crate::experiments::pdf_backend::PdfBackend;
use crate::experiments::trial_result::TrialResult;
use crate::files::write_atomically;
use crate::metrics::Outcome;

/// A figure's size in CSS pixels (96 per inch): 3.5 in wide, a journal's
/// column. The PNG is drawn at [`PNG_SCALE`] times this (300 dpi), the PDF
/// at 0.75 pt per pixel, so all three print at the same size.
const FIGURE_PX: (u32, u32) = (336, 240);
const PNG_SCALE: f64 = 300.0 / 96.0;
/// Font sizes in pixels at 3.5 in: 8 pt ticks and legend, 9 pt labels.
pub(crate) const TICK_PX: f64 = 10.7;
pub(crate) const LABEL_PX: f64 = 12.0;

/// What to draw besides the data.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FigureOptions {
    /// Give each figure a title ("Capture time per trial", ...). Off by
    /// default: a paper's caption says it.
    pub titles: bool,
}

/// How one contender is drawn, whatever its rank: the built-ins keep
/// theirs (the paper's hollow and filled circles for adaptive and rigid),
/// other names get a colour chosen by the name itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Style {
    pub(crate) color: RGBColor,
    pub(crate) filled: bool,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(200, 60, 60),
    RGBColor(40, 110, 190),
    RGBColor(30, 150, 90),
    RGBColor(150, 80, 170),
    RGBColor(220, 130, 20),
    RGBColor(90, 90, 90),
];

pub(crate) fn style_of(name: &str) -> Style {
    match name {
        "adaptive" => Style {
            color: BLACK,
            filled: false,
        },
        "rigid" => Style {
            color: BLACK,
            filled: true,
        },
        "patrol" => Style {
            color: PALETTE[1],
            filled: true,
        },
        "scripted" => Style {
            color: PALETTE[2],
            filled: true,
        },
        other => {
            let hash = crate::experiments::world_hash(other);
            let k = u64::from_str_radix(&hash, 16).unwrap_or(0) % PALETTE.len() as u64;
            Style {
                color: PALETTE[k as usize],
                filled: true,
            }
        }
    }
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

/// A tick value without a needless fraction: `200`, `12.5`.
pub(crate) fn tick(value: f64) -> String {
    let rounded = (value * 1000.0).round() / 1000.0;
    if rounded == 0.0 {
        "0".to_owned()
    } else {
        format!("{rounded}")
    }
}

struct Figure<'a> {
    title: Option<&'a str>,
    y_label: &'a str,
    data: &'a [Series],
    trials: usize,
    /// What a censored value is, for the legend ("at the 200 s limit").
    censored_note: &'a str,
}

pub(crate) type Drawn = std::result::Result<(), String>;

pub(crate) fn text_style(size: f64) -> TextStyle<'static> {
    ("sans-serif", size).into_font().color(&BLACK)
}

/// A figure drawn the same way on any backend, `scale` times its size in
/// [`FIGURE_PX`].
pub(crate) trait Drawing {
    fn title(&self) -> &str;
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, scale: f64) -> Drawn;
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

/// The sans-serif face the SVG is laid out with and the PNG drawn in
/// (DejaVu Sans, embedded: no system font is needed).
fn register_font() {
    static REGISTERED: OnceLock<()> = OnceLock::new();
    REGISTERED.get_or_init(|| {
        if plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
            .is_err()
        {
            panic!("the embedded DejaVu Sans is a valid font");
        }
    });
}

/// `figure` as SVG, PNG and PDF at `stem`.{svg,png,pdf}, each with
/// `provenance` embedded (an SVG `<desc>`, a PNG text chunk, the PDF's subject).
pub(crate) fn write_figure(stem: &Path, figure: &impl Drawing, provenance: &str) -> Result<()> {
    register_font();
    // Appended, not replaced: a stem may hold a dot (sweep-hunters.count).
    let path = |ext: &str| {
        let mut name = stem.as_os_str().to_owned();
        name.push(format!(".{ext}"));
        std::path::PathBuf::from(name)
    };
    let plot_error = |ext: &str, e: String| CorralError::Write {
        path: path(ext),
        source: std::io::Error::other(e),
    };
    // Each drawn into memory and written in one rename, so a killed run
    // never leaves half a figure.
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, FIGURE_PX).into_drawing_area();
        figure.draw(&root, 1.0).map_err(|e| plot_error("svg", e))?;
    }
    let description = format!("<desc>{}</desc>", xml_escape(provenance));
    if let Some(end) = svg.find('>') {
        svg.insert_str(end + 1, &description);
    }
    write_atomically(&path("svg"), svg.as_bytes())?;

    let (w, h) = (
        (f64::from(FIGURE_PX.0) * PNG_SCALE).round() as u32,
        (f64::from(FIGURE_PX.1) * PNG_SCALE).round() as u32,
    );
    let mut rgb = vec![0_u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        figure
            .draw(&root, PNG_SCALE)
            .map_err(|e| plot_error("png", e))?;
    }
    let mut png = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut png, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        // 300 dots per inch, so the PNG prints 3.5 inches wide.
        encoder.set_pixel_dims(Some(png::PixelDimensions {
            xppu: 11_811,
            yppu: 11_811,
            unit: png::Unit::Meter,
        }));
        encoder
            .add_text_chunk("Description".to_owned(), provenance.to_owned())
            .map_err(|e| plot_error("png", e.to_string()))?;
        let mut writer = encoder
            .write_header()
            .map_err(|e| plot_error("png", e.to_string()))?;
        writer
            .write_image_data(&rgb)
            .map_err(|e| plot_error("png", e.to_string()))?;
    }
    write_atomically(&path("png"), &png)?;

    let mut pdf = Vec::new();
    {
        let root = PdfBackend::with_buffer(&mut pdf, FIGURE_PX, figure.title(), provenance)
            .into_drawing_area();
        figure.draw(&root, 1.0).map_err(|e| plot_error("pdf", e))?;
    }
    write_atomically(&path("pdf"), &pdf)
}

fn xml_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Write `time` and `energy` figures (each as .svg, .png and .pdf) into
/// `dir`: every trial of every contender in `order`, a trial not captured
/// by the time limit as a cross at the limit (time) or at its energy used
/// up to the limit, and counted so in the box plot.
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_contender_keeps_its_style_whatever_its_rank() {
        assert_eq!(style_of("rigid"), style_of("rigid"));
        assert!(!style_of("adaptive").filled && style_of("rigid").filled);
        assert_ne!(style_of("nearest-chase"), style_of("rigid"));
        assert_eq!(tick(200.0), "200");
        assert_eq!(tick(12.5), "12.5");
        assert_eq!(tick(0.1 + 0.2), "0.3");
    }
}
