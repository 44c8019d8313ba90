//! The SVG writer: the world → pixel transform (y up in the map, down in
//! SVG), fixed-precision numbers, XML escaping and a small element builder.

use actgraph_geometry::{Aabb, Point};
use std::fmt::Write as _;

/// Formats a number with two decimals; `-0.00` becomes `0.00` and
/// non-finite values become `0.00`, so output is byte-stable.
pub(crate) fn num(v: f64) -> String {
    if !v.is_finite() {
        return "0.00".to_string();
    }
    let s = format!("{v:.2}");
    if s == "-0.00" { "0.00".to_string() } else { s }
}

/// Escapes text for XML content and attribute values.
pub(crate) fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Control characters are not allowed in XML 1.0.
            c if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// `text` cut (with an ellipsis) so that it is about at most `max_px` wide
/// at `font_size` (an average glyph is taken as 0.56 em).
pub(crate) fn fit_text(text: &str, max_px: f64, font_size: f64) -> String {
    let max = (max_px / (0.56 * font_size)).max(1.0) as usize;
    if text.chars().count() <= max {
        text.to_string()
    } else {
        let mut s: String = text.chars().take(max.saturating_sub(1)).collect();
        s.push('\u{2026}');
        s
    }
}

/// Maps map-frame metres to panel pixels: `view.min.x` goes to `ox`,
/// `view.max.y` to `oy`, and y is flipped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Transform {
    min_x: f64,
    max_y: f64,
    ppm: f64,
    ox: f64,
    oy: f64,
}

impl Transform {
    /// The transform of `view` at `ppm` pixels per metre, offset by `(ox, oy)`.
    pub(crate) fn new(view: &Aabb, ppm: f64, ox: f64, oy: f64) -> Self {
        Self { min_x: view.min.x, max_y: view.max.y, ppm, ox, oy }
    }

    /// Pixel coordinates of a map-frame point.
    pub(crate) fn apply(&self, p: &Point) -> (f64, f64) {
        (self.ox + (p.x - self.min_x) * self.ppm, self.oy + (self.max_y - p.y) * self.ppm)
    }

    /// A length in metres as pixels.
    pub(crate) fn len(&self, metres: f64) -> f64 {
        metres * self.ppm
    }

    /// Pixels per metre.
    pub(crate) fn ppm(&self) -> f64 {
        self.ppm
    }
}

/// Builds the `d` attribute of a `<path>`.
#[derive(Debug, Default, Clone)]
pub(crate) struct PathData {
    d: String,
}

impl PathData {
    /// An empty path.
    pub(crate) fn new() -> Self {
        Self::default()
    }

    /// Whether nothing was added.
    pub(crate) fn is_empty(&self) -> bool {
        self.d.is_empty()
    }

    fn sep(&mut self) {
        if !self.d.is_empty() {
            self.d.push(' ');
        }
    }

    /// Starts a subpath at pixel `(x, y)`.
    pub(crate) fn move_to(&mut self, (x, y): (f64, f64)) -> &mut Self {
        self.sep();
        let _ = write!(self.d, "M{} {}", num(x), num(y));
        self
    }

    /// A straight line to pixel `(x, y)`.
    pub(crate) fn line_to(&mut self, (x, y): (f64, f64)) -> &mut Self {
        self.sep();
        let _ = write!(self.d, "L{} {}", num(x), num(y));
        self
    }

    /// Closes the subpath.
    pub(crate) fn close(&mut self) -> &mut Self {
        self.d.push('Z');
        self
    }

    /// A closed polygon through pixel points.
    pub(crate) fn polygon(&mut self, pts: &[(f64, f64)]) -> &mut Self {
        if let Some((first, rest)) = pts.split_first() {
            self.move_to(*first);
            for p in rest {
                self.line_to(*p);
            }
            self.close();
        }
        self
    }

    /// A full circle as two arcs (so `<circle>` stays reserved for graph
    /// nodes and can be counted).
    pub(crate) fn disc(&mut self, (cx, cy): (f64, f64), r: f64) -> &mut Self {
        self.sep();
        let (r_s, x0, x1, y) = (num(r), num(cx - r), num(cx + r), num(cy));
        let _ = write!(self.d, "M{x0} {y}A{r_s} {r_s} 0 1 0 {x1} {y}A{r_s} {r_s} 0 1 0 {x0} {y}Z");
        self
    }

    /// The finished attribute value.
    pub(crate) fn as_str(&self) -> &str {
        &self.d
    }
}

/// An SVG document under construction. Attribute strings passed in are
/// written as given (callers build them from constants and [`num`]); text
/// content is escaped here.
#[derive(Debug)]
pub(crate) struct Svg {
    buf: String,
}

/// The font used for all text.
pub(crate) const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";

impl Svg {
    /// Starts a document of `width x height` pixels with a white background.
    pub(crate) fn new(width: f64, height: f64) -> Self {
        let (w, h) = (num(width), num(height));
        let mut buf = String::new();
        let _ = writeln!(
            buf,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" \
             version=\"1.1\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" \
             font-family=\"{FONT}\">"
        );
        let _ = writeln!(buf, "<rect x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>");
        Self { buf }
    }

    /// Writes raw markup (already escaped).
    pub(crate) fn raw(&mut self, markup: &str) {
        self.buf.push_str(markup);
    }

    /// Opens `<g ...>` with the given attributes.
    pub(crate) fn open_group(&mut self, attrs: &str) {
        if attrs.is_empty() {
            self.buf.push_str("<g>\n");
        } else {
            let _ = writeln!(self.buf, "<g {attrs}>");
        }
    }

    /// Closes the innermost group.
    pub(crate) fn close_group(&mut self) {
        self.buf.push_str("</g>\n");
    }

    /// A `<path>`; nothing is written for empty data.
    pub(crate) fn path(&mut self, d: &PathData, attrs: &str) {
        if d.is_empty() {
            return;
        }
        let _ = writeln!(self.buf, "<path d=\"{}\" {attrs}/>", d.as_str());
    }

    /// A `<circle>` (used only for graph node dots).
    pub(crate) fn circle(&mut self, (cx, cy): (f64, f64), r: f64, attrs: &str) {
        let _ =
            writeln!(self.buf, "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" {attrs}/>", num(cx), num(cy), num(r));
    }

    /// A `<rect>`.
    pub(crate) fn rect(&mut self, (x, y): (f64, f64), (w, h): (f64, f64), attrs: &str) {
        let _ = writeln!(
            self.buf,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" {attrs}/>",
            num(x),
            num(y),
            num(w),
            num(h)
        );
    }

    /// A `<line>`.
    pub(crate) fn line(&mut self, a: (f64, f64), b: (f64, f64), attrs: &str) {
        let _ = writeln!(
            self.buf,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" {attrs}/>",
            num(a.0),
            num(a.1),
            num(b.0),
            num(b.1)
        );
    }

    /// A `<text>` at pixel `(x, y)`; `content` is escaped.
    pub(crate) fn text(&mut self, (x, y): (f64, f64), content: &str, attrs: &str) {
        let _ =
            writeln!(self.buf, "<text x=\"{}\" y=\"{}\" {attrs}>{}</text>", num(x), num(y), escape(content));
    }

    /// Closes the document.
    pub(crate) fn finish(mut self) -> String {
        self.buf.push_str("</svg>\n");
        self.buf
    }
}

/// Outer margin of every figure (px).
pub(crate) const MARGIN: f64 = 16.0;
/// Gap between panels, and between the panels and the legend (px).
pub(crate) const GAP: f64 = 18.0;
/// Height of a figure's title block (px).
pub(crate) const TITLE_HEIGHT: f64 = 42.0;

/// The figure title (bold) and a grey subtitle line under it.
pub(crate) fn draw_title(svg: &mut Svg, title: &str, subtitle: &str, max_width: f64) {
    svg.text(
        (MARGIN, MARGIN + 14.0),
        &fit_text(title, max_width, 16.0),
        &format!("font-size=\"16\" font-weight=\"bold\" fill=\"{}\"", crate::palette::TEXT),
    );
    svg.text(
        (MARGIN, MARGIN + 31.0),
        &fit_text(subtitle, max_width, 11.0),
        "font-size=\"11\" fill=\"#555555\"",
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn y_axis_is_flipped() {
        let view = Aabb::new(Point::new(-1.0, 2.0), Point::new(3.0, 6.0));
        let t = Transform::new(&view, 10.0, 5.0, 7.0);
        assert_eq!(t.apply(&Point::new(-1.0, 6.0)), (5.0, 7.0));
        assert_eq!(t.apply(&Point::new(-1.0, 2.0)), (5.0, 47.0));
        assert_eq!(t.apply(&Point::new(3.0, 2.0)), (45.0, 47.0));
        // Going up in the map goes up on the page (smaller SVG y).
        let (_, low) = t.apply(&Point::new(0.0, 3.0));
        let (_, high) = t.apply(&Point::new(0.0, 4.0));
        assert!(high < low);
        assert_eq!(t.len(0.5), 5.0);
    }

    #[test]
    fn numbers_are_fixed_precision() {
        assert_eq!(num(1.0), "1.00");
        assert_eq!(num(-0.001), "0.00");
        assert_eq!(num(2.345_678), "2.35");
        assert_eq!(num(f64::NAN), "0.00");
        assert_eq!(num(f64::INFINITY), "0.00");
    }

    #[test]
    fn xml_is_escaped() {
        assert_eq!(escape("a<b & c>\"d\" 'e'"), "a&lt;b &amp; c&gt;&quot;d&quot; &apos;e&apos;");
        assert_eq!(escape("chair1"), "chair1");
        assert_eq!(escape("x\u{1}y"), "x y");
        let mut svg = Svg::new(10.0, 10.0);
        svg.text((1.0, 2.0), "<script>", "");
        let s = svg.finish();
        assert!(s.contains("&lt;script&gt;"));
        assert!(!s.contains("<script>"));
    }

    #[test]
    fn disc_path_is_two_arcs() {
        let mut d = PathData::new();
        d.disc((10.0, 20.0), 5.0);
        assert_eq!(d.as_str(), "M5.00 20.00A5.00 5.00 0 1 0 15.00 20.00A5.00 5.00 0 1 0 5.00 20.00Z");
    }
}
