//! A plotters drawing backend that writes a one-page vector PDF (lines, shapes and Helvetica text), so figures go into a paper without rasterising.

use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
    FontTransform,
};

use pdf_writer::{Content, Name, Pdf, Rect, Ref, Str, TextStr};

/// Points per backend pixel: plotters draws in CSS pixels (96 per inch),
/// PDF measures in points (72 per inch).
const POINTS_PER_PIXEL: f32 = 0.75;

/// Helvetica's advance widths (1/1000 em) for ASCII 32..=126, from its AFM
/// file: the PDF viewer draws the standard font with exactly these.
const HELVETICA_WIDTHS: [u16; 95] = [
    278, 278, 355, 556, 556, 889, 667, 191, 333, 333, 389, 584, 278, 333, 278, 278, 556, 556, 556,
    556, 556, 556, 556, 556, 556, 556, 278, 278, 584, 584, 584, 556, 1015, 667, 667, 722, 722, 667,
    611, 778, 722, 278, 500, 667, 556, 833, 722, 778, 667, 778, 722, 667, 611, 722, 667, 944, 667,
    667, 611, 278, 278, 278, 469, 556, 333, 556, 556, 500, 556, 556, 278, 556, 556, 222, 222, 500,
    222, 833, 556, 556, 556, 556, 333, 500, 278, 556, 500, 722, 500, 500, 500, 334, 260, 334, 584,
];

/// The width of `text` in Helvetica at `size`, in the size's units; a
/// character outside ASCII is drawn (and measured) as `?`.
fn helvetica_width(text: &str, size: f64) -> f64 {
    text.chars()
        .map(|c| {
            let code = if (' '..='~').contains(&c) { c } else { '?' } as usize;
            f64::from(HELVETICA_WIDTHS[code - 32])
        })
        .sum::<f64>()
        * size
        / 1000.0
}

/// Draws into a PDF content stream; `present` writes the file into the
/// buffer it was given, as plotters' SVG backend writes into a string.
pub struct PdfBackend<'a> {
    size: (u32, u32),
    content: Content,
    out: &'a mut Vec<u8>,
    title: String,
    subject: String,
    presented: bool,
}

/// A colour over white: the PDF is drawn without transparency groups.
fn over_white(color: BackendColor) -> (f32, f32, f32) {
    let (r, g, b) = color.rgb;
    let a = color.alpha.clamp(0.0, 1.0);
    let mix = |c: u8| ((f64::from(c) / 255.0) * a + (1.0 - a)) as f32;
    (mix(r), mix(g), mix(b))
}

impl<'a> PdfBackend<'a> {
    /// A page `size` backend pixels large (0.75 pt each), written into
    /// `out` with `title` and `subject` (the provenance) as its document information.
    pub fn with_buffer(out: &'a mut Vec<u8>, size: (u32, u32), title: &str, subject: &str) -> Self {
        let mut content = Content::new();
        // Backend pixels, y down, onto the page's points, y up.
        content.transform([
            POINTS_PER_PIXEL,
            0.0,
            0.0,
            -POINTS_PER_PIXEL,
            0.0,
            size.1 as f32 * POINTS_PER_PIXEL,
        ]);
        content.set_line_cap(pdf_writer::types::LineCapStyle::RoundCap);
        content.set_line_join(pdf_writer::types::LineJoinStyle::RoundJoin);
        Self {
            size,
            content,
            out,
            title: title.to_owned(),
            subject: subject.to_owned(),
            presented: false,
        }
    }

    fn stroke_style<S: BackendStyle>(&mut self, style: &S) {
        let (r, g, b) = over_white(style.color());
        self.content.set_stroke_rgb(r, g, b);
        self.content
            .set_line_width(style.stroke_width().max(1) as f32);
    }

    fn fill_style(&mut self, color: BackendColor) {
        let (r, g, b) = over_white(color);
        self.content.set_fill_rgb(r, g, b);
    }

    /// The finished PDF.
    fn finish(content: Content, size: (u32, u32), title: &str, subject: &str) -> Vec<u8> {
        let (catalog, pages, page, contents, font, info) = (
            Ref::new(1),
            Ref::new(2),
            Ref::new(3),
            Ref::new(4),
            Ref::new(5),
            Ref::new(6),
        );
        let mut pdf = Pdf::new();
        pdf.catalog(catalog).pages(pages);
        pdf.pages(pages).kids([page]).count(1);
        let (w, h) = (
            size.0 as f32 * POINTS_PER_PIXEL,
            size.1 as f32 * POINTS_PER_PIXEL,
        );
        let mut page_writer = pdf.page(page);
        page_writer
            .parent(pages)
            .media_box(Rect::new(0.0, 0.0, w, h))
            .contents(contents);
        page_writer.resources().fonts().pair(Name(b"F1"), font);
        drop(page_writer);
        pdf.type1_font(font)
            .base_font(Name(b"Helvetica"))
            .encoding_predefined(Name(b"WinAnsiEncoding"));
        pdf.stream(contents, &content.finish());
        pdf.document_info(info)
            .title(TextStr(title))
            .subject(TextStr(subject))
            .creator(TextStr("corral"));
        pdf.finish()
    }
}

/// The only error this backend has: none (it draws into memory).
#[derive(Debug)]
pub struct Never;

impl std::fmt::Display for Never {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("no error")
    }
}

impl std::error::Error for Never {}

type Drawn = Result<(), DrawingErrorKind<Never>>;

impl DrawingBackend for PdfBackend<'_> {
    type ErrorType = Never;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Drawn {
        Ok(())
    }

    fn present(&mut self) -> Drawn {
        if !self.presented {
            self.presented = true;
            let content = std::mem::replace(&mut self.content, Content::new());
            *self.out = Self::finish(content, self.size, &self.title, &self.subject);
        }
        Ok(())
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Drawn {
        if color.alpha > 0.0 {
            self.fill_style(color);
            self.content
                .rect(point.0 as f32, point.1 as f32, 1.0, 1.0)
                .fill_nonzero();
        }
        Ok(())
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Drawn {
        self.draw_path([from, to], style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Drawn {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let (x, y) = (upper_left.0 as f32, upper_left.1 as f32);
        let (w, h) = (
            (bottom_right.0 - upper_left.0) as f32,
            (bottom_right.1 - upper_left.1) as f32,
        );
        if fill {
            self.fill_style(style.color());
            self.content.rect(x, y, w, h).fill_nonzero();
        } else {
            self.stroke_style(style);
            self.content.rect(x, y, w, h).stroke();
        }
        Ok(())
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Drawn {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        self.stroke_style(style);
        for (k, (x, y)) in path.into_iter().enumerate() {
            if k == 0 {
                self.content.move_to(x as f32, y as f32);
            } else {
                self.content.line_to(x as f32, y as f32);
            }
        }
        self.content.stroke();
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Drawn {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        // Four cubic Béziers, the usual 0.5523 control distance.
        let (cx, cy, r) = (center.0 as f32, center.1 as f32, radius as f32);
        let k = 0.552_284_8 * r;
        let c = &mut self.content;
        c.move_to(cx + r, cy);
        c.cubic_to(cx + r, cy + k, cx + k, cy + r, cx, cy + r);
        c.cubic_to(cx - k, cy + r, cx - r, cy + k, cx - r, cy);
        c.cubic_to(cx - r, cy - k, cx - k, cy - r, cx, cy - r);
        c.cubic_to(cx + k, cy - r, cx + r, cy - k, cx + r, cy);
        c.close_path();
        if fill {
            self.fill_style(style.color());
            self.content.fill_nonzero();
        } else {
            self.stroke_style(style);
            self.content.stroke();
        }
        Ok(())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Drawn {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        self.fill_style(style.color());
        for (k, (x, y)) in vert.into_iter().enumerate() {
            if k == 0 {
                self.content.move_to(x as f32, y as f32);
            } else {
                self.content.line_to(x as f32, y as f32);
            }
        }
        self.content.close_path().fill_nonzero();
        Ok(())
    }

    fn draw_text<T: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &T,
        pos: BackendCoord,
    ) -> Drawn {
        if style.color().alpha == 0.0 || text.is_empty() {
            return Ok(());
        }
        // plotters' sizes are 1.24 times the em (as its SVG backend divides).
        let size = style.size() / 1.24;
        let width = helvetica_width(text, size);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Center => -0.5 * width,
            HPos::Right => -width,
        };
        // Baseline offsets from the anchor, in ems (cap height about 0.72).
        let dy = match style.anchor().v_pos {
            VPos::Top => 0.76 * size,
            VPos::Center => 0.36 * size,
            VPos::Bottom => -0.2 * size,
        };
        // Text is drawn y up: flip back the page's flip, then turn.
        let (cos, sin) = match style.transform() {
            FontTransform::Rotate90 => (0.0, 1.0),
            FontTransform::Rotate180 => (-1.0, 0.0),
            FontTransform::Rotate270 => (0.0, -1.0),
            _ => (1.0, 0.0),
        };
        let (x, y) = (f64::from(pos.0), f64::from(pos.1));
        let (ox, oy) = (x + cos * dx - sin * dy, y + sin * dx + cos * dy);
        let bytes: Vec<u8> = text
            .chars()
            .map(|c| {
                if (' '..='~').contains(&c) {
                    c as u8
                } else {
                    b'?'
                }
            })
            .collect();
        self.fill_style(style.color());
        self.content
            .begin_text()
            .set_font(Name(b"F1"), size as f32)
            .set_text_matrix([
                cos as f32,
                sin as f32,
                sin as f32,
                -cos as f32,
                ox as f32,
                oy as f32,
            ])
            .show(Str(&bytes))
            .end_text();
        Ok(())
    }

    fn estimate_text_size<T: BackendTextStyle>(
        &self,
        text: &str,
        style: &T,
    ) -> Result<(u32, u32), DrawingErrorKind<Never>> {
        let size = style.size() / 1.24;
        Ok((
            helvetica_width(text, size).ceil() as u32,
            size.ceil() as u32,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_page_with_text_is_a_pdf_with_helvetica_and_the_subject() {
        use plotters::prelude::*;
        let mut pdf = Vec::new();
        {
            let backend = PdfBackend::with_buffer(
                &mut pdf,
                (336, 230),
                "time",
                "corral 0.1.0; world paper.toml",
            );
            let root = backend.into_drawing_area();
            root.fill(&WHITE).unwrap();
            root.draw(&Text::new("trial 12", (10, 20), ("sans-serif", 12)))
                .unwrap();
            root.draw(&Circle::new((50, 50), 4, BLACK.filled()))
                .unwrap();
            root.present().unwrap();
        }
        let text = String::from_utf8_lossy(&pdf);
        assert!(text.starts_with("%PDF-"), "{}", &text[..20]);
        assert!(text.contains("/Helvetica"));
        assert!(text.contains("(trial 12) Tj"), "the text is drawn as text");
        assert!(text.contains("corral 0.1.0; world paper.toml"));
        // 336 x 230 px is 252 x 172.5 pt: 3.5 inches wide.
        assert!(text.contains("/MediaBox [0 0 252 172.5]"), "{text}");
        assert!((helvetica_width("0", 10.0) - 5.56).abs() < 1e-9);
    }
}
