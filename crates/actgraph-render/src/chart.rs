//! Line and scatter charts with labelled axes: the fitted reliability model
//! over its data (`fit-model --png`) and the held reliability over time
//! (the lower part of the approach figure). Series `i` (a line and the
//! points of the same index) is drawn in colour `i`.

use crate::canvas::{GAP, MARGIN, PathData, Svg, TITLE_HEIGHT, draw_title, fit_text, num};
use crate::legend::{self, Entry, LEGEND_WIDTH, Swatch};
use crate::marks::{self, tick_label, ticks};
use crate::palette;

/// A named series of `[x, y]` points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The legend text.
    pub label: String,
    /// The points, in drawing order; non-finite points are skipped.
    pub points: Vec<[f64; 2]>,
}

/// What [`chart_svg`] draws.
#[derive(Debug, Clone, Copy)]
pub struct ChartFigure<'a> {
    /// The figure's title.
    pub title: &'a str,
    /// A grey line under the title.
    pub subtitle: &'a str,
    /// The x axis caption (with its unit).
    pub x_label: &'a str,
    /// The y axis caption (with its unit).
    pub y_label: &'a str,
    /// Series drawn as lines (colour `i` for series `i`).
    pub lines: &'a [Series],
    /// Series drawn as dots (colour `i` for series `i`, as the lines).
    pub points: &'a [Series],
    /// The x range; `None`: from the data (starting at 0 when all x ≥ 0).
    pub x_range: Option<[f64; 2]>,
    /// The y range; `None`: from the data (starting at 0 when all y ≥ 0).
    pub y_range: Option<[f64; 2]>,
}

/// Space for the tick labels and captions around the plot area (px).
const LEFT: f64 = 58.0;
const BOTTOM: f64 = 42.0;

/// The range of one coordinate of every finite point, from 0 when all are
/// non-negative, never empty.
fn data_range(c: &ChartFigure<'_>, axis: usize) -> [f64; 2] {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in c.lines.iter().chain(c.points).flat_map(|s| &s.points) {
        if p[0].is_finite() && p[1].is_finite() {
            lo = lo.min(p[axis]);
            hi = hi.max(p[axis]);
        }
    }
    if !lo.is_finite() {
        return [0.0, 1.0];
    }
    if lo >= 0.0 {
        lo = 0.0;
    }
    if hi - lo < 1e-9 {
        hi = lo + 1.0;
    }
    [lo, hi + 0.04 * (hi - lo)]
}

fn valid(r: Option<[f64; 2]>) -> Option<[f64; 2]> {
    r.filter(|[a, b]| a.is_finite() && b.is_finite() && b > a)
}

/// Legend rows of a chart's series.
pub(crate) fn chart_entries(c: &ChartFigure<'_>) -> Vec<Entry> {
    let mut out: Vec<Entry> = c
        .lines
        .iter()
        .enumerate()
        .map(|(i, s)| Entry {
            swatch: Swatch::Line(marks::person_color(i), 2.5, None),
            text: s.label.clone(),
        })
        .collect();
    out.extend(
        c.points
            .iter()
            .enumerate()
            .map(|(i, s)| Entry { swatch: Swatch::Dot(marks::person_color(i), 3.5), text: s.label.clone() }),
    );
    out
}

/// Draws the axes, grid, ticks, captions and series of `c` with the whole
/// block (tick labels included) at `(x, y)`, `w x h` px.
pub(crate) fn draw_chart(svg: &mut Svg, c: &ChartFigure<'_>, (x, y): (f64, f64), (w, h): (f64, f64)) {
    let [x0, x1] = valid(c.x_range).unwrap_or_else(|| data_range(c, 0));
    let [y0, y1] = valid(c.y_range).unwrap_or_else(|| data_range(c, 1));
    let (px, py, pw, ph) = (x + LEFT, y, (w - LEFT).max(10.0), (h - BOTTOM).max(10.0));
    let to = |vx: f64, vy: f64| (px + (vx - x0) / (x1 - x0) * pw, py + ph - (vy - y0) / (y1 - y0) * ph);
    svg.open_group("class=\"chart\"");
    svg.rect((px, py), (pw, ph), "fill=\"#ffffff\" stroke=\"none\"");
    let text = format!("font-size=\"11\" fill=\"{}\"", palette::TEXT);
    let (xs, xstep) = ticks(x0, x1, 8);
    for v in xs {
        let (gx, gy) = to(v, y0);
        svg.line((gx, py), (gx, gy), "stroke=\"#e2e2e2\" stroke-width=\"1\"");
        svg.line((gx, gy), (gx, gy + 4.0), "stroke=\"#444444\" stroke-width=\"1\"");
        svg.text((gx, gy + 16.0), &tick_label(v, xstep), &format!("{text} text-anchor=\"middle\""));
    }
    let (ys, ystep) = ticks(y0, y1, 6);
    for v in ys {
        let (gx, gy) = to(x0, v);
        svg.line((gx, gy), (px + pw, gy), "stroke=\"#e2e2e2\" stroke-width=\"1\"");
        svg.line((gx - 4.0, gy), (gx, gy), "stroke=\"#444444\" stroke-width=\"1\"");
        svg.text((gx - 7.0, gy + 4.0), &tick_label(v, ystep), &format!("{text} text-anchor=\"end\""));
    }
    svg.rect((px, py), (pw, ph), "fill=\"none\" stroke=\"#444444\" stroke-width=\"1\"");
    svg.text(
        (px + pw / 2.0, py + ph + 34.0),
        &fit_text(c.x_label, pw, 12.0),
        &format!("font-size=\"12\" font-weight=\"bold\" fill=\"{}\" text-anchor=\"middle\"", palette::TEXT),
    );
    let (lx, ly) = (x + 14.0, py + ph / 2.0);
    svg.text(
        (lx, ly),
        &fit_text(c.y_label, ph, 12.0),
        &format!(
            "font-size=\"12\" font-weight=\"bold\" fill=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 {} {})\"",
            palette::TEXT,
            num(lx),
            num(ly)
        ),
    );
    let inside = |p: &[f64; 2]| p[0].is_finite() && p[1].is_finite();
    for (i, s) in c.lines.iter().enumerate() {
        let mut d = PathData::new();
        let mut open = false;
        for p in &s.points {
            if !inside(p) {
                open = false;
                continue;
            }
            let q = to(p[0], p[1].clamp(y0, y1));
            if open {
                d.line_to(q);
            } else {
                d.move_to(q);
                open = true;
            }
        }
        svg.path(
            &d,
            &format!(
                "fill=\"none\" stroke=\"{}\" stroke-width=\"2.5\" stroke-linejoin=\"round\"",
                marks::person_color(i)
            ),
        );
    }
    for (i, s) in c.points.iter().enumerate() {
        let mut d = PathData::new();
        for p in s.points.iter().filter(|p| inside(p) && p[1] >= y0 && p[1] <= y1 && p[0] >= x0 && p[0] <= x1)
        {
            d.disc(to(p[0], p[1]), 3.0);
        }
        svg.path(&d, &format!("fill=\"{}\" stroke=\"#333333\" stroke-width=\"0.6\"", marks::person_color(i)));
    }
    svg.close_group();
}

/// A chart with title, labelled axes and a legend, as SVG text.
pub fn chart_svg(c: &ChartFigure<'_>) -> String {
    let (w, h) = (720.0, 440.0);
    let entries = chart_entries(c);
    let top = MARGIN + TITLE_HEIGHT;
    let width = MARGIN + w + GAP + LEGEND_WIDTH + MARGIN;
    let height = (top + h).max(top + legend::legend_height(entries.len())) + MARGIN;
    let mut svg = Svg::new(width, height);
    draw_title(&mut svg, c.title, c.subtitle, width - 2.0 * MARGIN);
    draw_chart(&mut svg, c, (MARGIN, top), (w, h));
    legend::draw_legend(&mut svg, &entries, (MARGIN + w + GAP, top));
    svg.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chart_has_axes_labels_ticks_and_legend() {
        let lines = [Series {
            label: "model at 0\u{b0}".into(),
            points: vec![[0.0, 0.5], [2.0, 0.3], [4.0, f64::NAN]],
        }];
        let points = [Series { label: "data 0-30\u{b0}".into(), points: vec![[1.0, 0.45], [3.0, 0.2]] }];
        let c = ChartFigure {
            title: "fit",
            subtitle: "2 rows",
            x_label: "distance d (m)",
            y_label: "reliability",
            lines: &lines,
            points: &points,
            x_range: None,
            y_range: None,
        };
        let svg = chart_svg(&c);
        assert!(svg.contains(">distance d (m)<") && svg.contains(">reliability<"));
        assert!(svg.contains(">model at 0\u{b0}<") && svg.contains(">data 0-30\u{b0}<"));
        // x from 0 to 3 (the NaN point is left out) in steps of 0.5, y from 0 in steps of 0.1.
        assert!(svg.contains(">3.0<") && !svg.contains(">4.0<") && svg.contains(">0.1<"), "{svg}");
        assert!(svg.contains("rotate(-90"));
        assert!(!svg.contains("NaN"));
        assert_eq!(svg, chart_svg(&c));
    }

    #[test]
    fn empty_chart_draws_unit_axes() {
        let c = ChartFigure {
            title: "empty",
            subtitle: "",
            x_label: "x",
            y_label: "y",
            lines: &[],
            points: &[],
            x_range: Some([1.0, 1.0]),
            y_range: None,
        };
        let svg = chart_svg(&c);
        assert!(svg.contains(">1.0<") || svg.contains(">1<"), "{svg}");
    }
}
