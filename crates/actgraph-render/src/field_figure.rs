//! Any scalar field on a regular grid as a heat map (Figs. 4.5-4.7 style):
//! the cells in the colour map (embedded as one PNG, one pixel per cell),
//! blocked cells grey, people in their own colours with their ids, the
//! minimum as a cross, the robot, a colour bar with values, a legend and a
//! scale bar. The data is plain (slices and arrays), so the multimodal
//! field, one action model's field or any other grid can be drawn.

use crate::canvas::{GAP, MARGIN, Svg, TITLE_HEIGHT, Transform, draw_title, fit_text, num};
use crate::legend::{self, Entry, LEGEND_WIDTH, Swatch};
use crate::marks::{self, COLOUR_BAR_WIDTH};
use crate::palette;
use crate::scale_bar::{self, SCALE_HEIGHT};
use actgraph_geometry::{Aabb, Point};

/// A regular grid in the map frame: cell `(ix, iy)` spans
/// `min + [ix, iy] * resolution` to one cell further; row 0 is the bottom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridFrame {
    /// The map-frame corner of cell (0, 0), metres.
    pub min: [f64; 2],
    /// Cell size, metres.
    pub resolution: f64,
    /// Cells per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
}

impl GridFrame {
    /// The map-frame area the grid covers.
    pub fn area(&self) -> Aabb {
        let r = if self.resolution.is_finite() && self.resolution > 0.0 { self.resolution } else { 1.0 };
        Aabb::new(
            Point::new(self.min[0], self.min[1]),
            Point::new(
                self.min[0] + self.width.max(1) as f64 * r,
                self.min[1] + self.height.max(1) as f64 * r,
            ),
        )
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.width * self.height
    }
}

/// A person drawn in a figure.
#[derive(Debug, Clone, PartialEq)]
pub struct PersonMark {
    /// The person's id (shown beside them and in the legend).
    pub id: String,
    /// Position in the map frame, metres.
    pub position: [f64; 2],
    /// Facing direction in the map frame, radians.
    pub facing: f64,
}

/// What [`field_svg`] draws.
#[derive(Debug, Clone, Copy)]
pub struct FieldFigure<'a> {
    /// The figure's title.
    pub title: &'a str,
    /// A grey line under the title (what the field is, its parameters).
    pub subtitle: &'a str,
    /// The grid of `values`.
    pub grid: GridFrame,
    /// One value per cell, row after row from the bottom (`grid.cells()`
    /// of them; missing or non-finite values are drawn as blocked cells).
    pub values: &'a [f32],
    /// Cells drawn as obstacles (grey) instead of their value; empty: none.
    pub blocked: &'a [bool],
    /// The colour bar's caption (what the value is).
    pub value_label: &'a str,
    /// The values at the bottom and the top of the colour map; `None`: the
    /// lowest and highest finite value of the unblocked cells.
    pub range: Option<[f64; 2]>,
    /// People.
    pub people: &'a [PersonMark],
    /// The field's minimum (or the chosen position), map frame.
    pub minimum: Option<[f64; 2]>,
    /// The robot's pose `[x, y, yaw]`.
    pub robot: Option<[f64; 3]>,
    /// The robot's footprint radius, metres.
    pub robot_radius: f64,
    /// Execution-position candidates of an action model, shaded by
    /// reliability (their `layer` is ignored); empty: none.
    pub candidates: &'a [crate::Candidate],
}

/// The longer side of the map area (px) and the largest scale (px per m).
pub(crate) const MAP_PIXELS: f64 = 720.0;
const MAX_PPM: f64 = 120.0;

/// The scale that draws `area` with its longer side at most [`MAP_PIXELS`].
pub(crate) fn map_ppm(area: &Aabb) -> f64 {
    let side = area.width().max(area.height());
    if side.is_finite() && side > 0.0 { (MAP_PIXELS / side).min(MAX_PPM) } else { MAX_PPM }
}

/// The lowest and highest finite value of the unblocked cells.
fn value_range(f: &FieldFigure<'_>) -> [f64; 2] {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for (k, v) in f.values.iter().enumerate().take(f.grid.cells()) {
        if f.blocked.get(k).copied().unwrap_or(false) || !v.is_finite() {
            continue;
        }
        lo = lo.min(f64::from(*v));
        hi = hi.max(f64::from(*v));
    }
    if !lo.is_finite() {
        return [0.0, 1.0];
    }
    if hi - lo < 1e-9 { [lo - 0.5, hi + 0.5] } else { [lo, hi] }
}

/// The cells as an `<image>` (one pixel per cell) covering the grid's area.
pub(crate) fn cells_image(
    grid: &GridFrame,
    t: &Transform,
    colour: impl Fn(usize) -> Option<[u8; 4]>,
) -> String {
    let (w, h) = (grid.width, grid.height);
    if w == 0 || h == 0 {
        return String::new();
    }
    let mut rgba = vec![0u8; w * h * 4];
    for iy in 0..h {
        for ix in 0..w {
            if let Some(c) = colour(iy * w + ix) {
                let k = ((h - 1 - iy) * w + ix) * 4;
                rgba[k..k + 4].copy_from_slice(&c);
            }
        }
    }
    let Some(png) = crate::png::rgba_png(w as u32, h as u32, rgba) else {
        return String::new();
    };
    let area = grid.area();
    let (x0, y0) = t.apply(&Point::new(area.min.x, area.max.y));
    format!(
        "<image x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" \
         image-rendering=\"optimizeSpeed\" xlink:href=\"data:image/png;base64,{}\"/>\n",
        num(x0),
        num(y0),
        num(t.len(area.width())),
        num(t.len(area.height())),
        crate::occupancy::base64(&png)
    )
}

/// Legend rows for people, in their order.
pub(crate) fn people_entries(people: &[PersonMark]) -> Vec<Entry> {
    people
        .iter()
        .enumerate()
        .map(|(i, p)| Entry {
            swatch: Swatch::Person(marks::person_color(i)),
            text: format!("person {}", p.id),
        })
        .collect()
}

/// Draws the people, the robot and a cross at pixel scale `t`.
pub(crate) fn draw_people(svg: &mut Svg, people: &[PersonMark], t: &Transform) {
    svg.open_group("class=\"people\"");
    let r = t.len(0.25).clamp(5.0, 12.0);
    for (i, p) in people.iter().enumerate() {
        let at = t.apply(&Point::new(p.position[0], p.position[1]));
        marks::draw_person(svg, at, p.facing, r, (2.4 * r).max(t.len(0.5)), marks::person_color(i), &p.id);
    }
    svg.close_group();
}

/// The field figure as SVG text (deterministic).
pub fn field_svg(f: &FieldFigure<'_>) -> String {
    let area = f.grid.area();
    let ppm = map_ppm(&area);
    let (mw, mh) = (area.width() * ppm, area.height() * ppm);
    let [lo, hi] =
        f.range.filter(|[a, b]| a.is_finite() && b.is_finite() && b > a).unwrap_or_else(|| value_range(f));

    let mut entries = people_entries(f.people);
    if f.blocked.iter().any(|b| *b) {
        entries.push(Entry {
            swatch: Swatch::Area(palette::OBSTACLE, palette::OBSTACLE, 1.0, false),
            text: "obstacle".into(),
        });
    }
    if f.minimum.is_some() {
        entries.push(Entry { swatch: Swatch::Cross(marks::MINIMUM), text: "minimum".into() });
    }
    if f.robot.is_some() {
        entries.push(Entry { swatch: Swatch::Robot, text: "robot".into() });
    }
    if !f.candidates.is_empty() {
        entries.push(Entry { swatch: Swatch::Reliability, text: "candidate reliability 0\u{2013}1".into() });
        if f.candidates.iter().any(|c| c.chosen) {
            entries.push(Entry { swatch: Swatch::Chosen, text: "chosen candidate".into() });
        }
    }
    let top = MARGIN + TITLE_HEIGHT + 12.0;
    let bar_x = MARGIN + mw + GAP;
    let legend_x = bar_x + COLOUR_BAR_WIDTH;
    let width = legend_x + LEGEND_WIDTH + MARGIN;
    let height = (top + mh + SCALE_HEIGHT).max(top + legend::legend_height(entries.len())) + MARGIN;
    let mut svg = Svg::new(width, height);
    draw_title(&mut svg, f.title, f.subtitle, width - 2.0 * MARGIN);

    let t = Transform::new(&area, ppm, MARGIN, top);
    svg.open_group("class=\"field\"");
    let colour = |k: usize| {
        let v = f.values.get(k).copied().filter(|v| v.is_finite());
        match (f.blocked.get(k).copied().unwrap_or(false), v) {
            (false, Some(v)) => {
                let [r, g, b] = marks::colormap((f64::from(v) - lo) / (hi - lo));
                Some([r, g, b, 255])
            }
            _ => {
                let [r, g, b] = crate::occupancy::hex_rgb(palette::OBSTACLE);
                Some([r, g, b, 255])
            }
        }
    };
    svg.raw(&cells_image(&f.grid, &t, colour));
    svg.rect((MARGIN, top), (mw, mh), "fill=\"none\" stroke=\"#444444\" stroke-width=\"1\"");
    svg.close_group();
    draw_people(&mut svg, f.people, &t);
    if let Some([x, y, yaw]) = f.robot {
        let r = t.len(f.robot_radius).max(4.0);
        marks::draw_robot(&mut svg, t.apply(&Point::new(x, y)), yaw, r);
    }
    crate::candidates::draw_candidates(&mut svg, f.candidates, None, &t);
    if let Some([x, y]) = f.minimum {
        marks::draw_cross(&mut svg, t.apply(&Point::new(x, y)), 7.0, marks::MINIMUM);
    }
    marks::draw_colour_bar(
        &mut svg,
        (bar_x, top),
        mh,
        lo,
        hi,
        &fit_text(f.value_label, COLOUR_BAR_WIDTH + LEGEND_WIDTH, 11.0),
    );
    scale_bar::draw_scale_bar(&mut svg, ppm, (MARGIN, top + mh + 14.0));
    legend::draw_legend(&mut svg, &entries, (legend_x, top));
    svg.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure<'a>(values: &'a [f32], blocked: &'a [bool], people: &'a [PersonMark]) -> FieldFigure<'a> {
        FieldFigure {
            title: "field <test>",
            subtitle: "w_s 1",
            grid: GridFrame { min: [-1.0, 0.0], resolution: 0.5, width: 4, height: 3 },
            values,
            blocked,
            value_label: "potential",
            range: None,
            people,
            minimum: Some([0.0, 0.5]),
            robot: Some([0.5, 1.0, 0.0]),
            robot_radius: 0.2,
            candidates: &[],
        }
    }

    #[test]
    fn field_figure_has_title_colour_bar_legend_and_scale() {
        let values: Vec<f32> = (0..12).map(|k| -(k as f32) / 4.0).collect();
        let mut blocked = vec![false; 12];
        blocked[0] = true;
        let people = vec![
            PersonMark { id: "alice".into(), position: [0.0, 1.0], facing: 0.0 },
            PersonMark { id: "bob".into(), position: [0.5, 0.5], facing: 1.0 },
        ];
        let svg = field_svg(&figure(&values, &blocked, &people));
        assert!(svg.contains(">field &lt;test&gt;<"));
        assert!(svg.contains("class=\"colour-bar\""));
        // Colour bar values: the range is -2.75 .. -0.25 without the blocked cell's 0.
        assert!(svg.contains(">-2.5<") && svg.contains(">-0.5<"), "{svg}");
        assert!(svg.contains(">person alice<") && svg.contains(">person bob<"));
        assert!(svg.contains(">obstacle<") && svg.contains(">minimum<") && svg.contains(">robot<"));
        assert!(svg.contains("class=\"scale-bar\""));
        assert!(svg.contains("data:image/png;base64,"));
        // People in different colours, neither of them the obstacle grey.
        assert!(svg.contains(marks::PEOPLE[0]) && svg.contains(marks::PEOPLE[1]));
        assert_eq!(svg, field_svg(&figure(&values, &blocked, &people)));
    }

    #[test]
    fn candidates_are_drawn_and_explained() {
        let values = [0.0f32; 12];
        let none = field_svg(&figure(&values, &[], &[]));
        assert!(!none.contains("class=\"candidates\"") && !none.contains(">chosen candidate<"));
        let c = |x: f64, r: f64, chosen: bool| crate::Candidate {
            layer: 3,
            position: [x, 0.5],
            reliability: r,
            chosen,
        };
        let candidates = [c(-0.5, 0.2, false), c(0.5, 0.4, true)];
        let svg = field_svg(&FieldFigure { candidates: &candidates, ..figure(&values, &[], &[]) });
        assert!(svg.contains("class=\"candidates\" data-count=\"2\""), "{svg}");
        assert!(svg.contains(">candidate reliability 0\u{2013}1<") && svg.contains(">chosen candidate<"));
    }

    #[test]
    fn degenerate_fields_still_draw() {
        let svg = field_svg(&FieldFigure {
            grid: GridFrame { min: [0.0, 0.0], resolution: 0.0, width: 0, height: 0 },
            values: &[],
            blocked: &[],
            range: Some([f64::NAN, 1.0]),
            ..figure(&[], &[], &[])
        });
        assert!(svg.ends_with("</svg>\n") && !svg.contains("NaN"));
        let flat = [1.0f32; 12];
        let svg = field_svg(&figure(&flat, &[], &[]));
        assert!(svg.contains(">1.0<") || svg.contains(">1<"), "{svg}");
    }
}
