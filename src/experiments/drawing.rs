//! How every figure is drawn: each contender's style, tick labels, the [`Drawing`] trait that draws a figure the same on any backend, and writing it as SVG, PNG and PDF with its provenance.

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{CorralError, Result};
use crate::experiments::pdf_backend::PdfBackend;
use crate::files::write_atomically;

/// A figure's size in CSS pixels (96 per inch): 3.5 in wide, a journal's
/// column. The PNG is drawn at [`PNG_SCALE`] times this (300 dpi), the PDF
/// at 0.75 pt per pixel, so all three print at the same size.
const FIGURE_PX: (u32, u32) = (336, 240);
const PNG_SCALE: f64 = 300.0 / 96.0;
/// Font sizes in pixels at 3.5 in: 8 pt ticks and legend, 9 pt labels.
pub(crate) const TICK_PX: f64 = 10.7;
pub(crate) const LABEL_PX: f64 = 12.0;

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
        // iTXt (UTF-8), not tEXt (Latin-1 only): a world may be named
        // in any script.
        encoder
            .add_itxt_chunk("Description".to_owned(), provenance.to_owned())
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

/// A tick value without a needless fraction: `200`, `12.5`.
pub(crate) fn tick(value: f64) -> String {
    let rounded = (value * 1000.0).round() / 1000.0;
    if rounded == 0.0 {
        "0".to_owned()
    } else {
        format!("{rounded}")
    }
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
