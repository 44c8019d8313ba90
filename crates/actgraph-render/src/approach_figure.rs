//! The approach (Fig. 4.17 c style): the map with obstacles grey, people in
//! their colours with ids, the robot's trajectory from its start to its
//! final pose, the last destination; below it the held reliability of each
//! person over time in the same colours. Title, legend and scale bar.

use crate::canvas::{GAP, MARGIN, PathData, Svg, TITLE_HEIGHT, Transform, draw_title};
use crate::chart::{self, ChartFigure, Series};
use crate::field_figure::{GridFrame, PersonMark, cells_image, draw_people, map_ppm, people_entries};
use crate::legend::{self, Entry, LEGEND_WIDTH, Swatch};
use crate::marks;
use crate::palette;
use crate::scale_bar::{self, SCALE_HEIGHT};
use actgraph_geometry::Point;

/// What [`approach_svg`] draws.
#[derive(Debug, Clone, Copy)]
pub struct ApproachFigure<'a> {
    /// The figure's title.
    pub title: &'a str,
    /// A grey line under the title (outcome, duration).
    pub subtitle: &'a str,
    /// The grid of `blocked`.
    pub grid: GridFrame,
    /// Cells that are obstacles (`grid.cells()` of them; empty: none).
    pub blocked: &'a [bool],
    /// People.
    pub people: &'a [PersonMark],
    /// The robot's poses `[x, y, yaw]` over time, first to last.
    pub trajectory: &'a [[f64; 3]],
    /// The robot's footprint radius, metres.
    pub robot_radius: f64,
    /// The last destination.
    pub destination: Option<[f64; 2]>,
    /// Time of each reliability sample, seconds.
    pub times: &'a [f64],
    /// Held reliability per person (same order and colours as `people`),
    /// one value per time.
    pub held: &'a [(String, Vec<f64>)],
    /// The y axis caption of the reliability chart.
    pub reliability_label: &'a str,
}

const CHART_HEIGHT: f64 = 280.0;

/// The approach figure as SVG text (deterministic).
pub fn approach_svg(a: &ApproachFigure<'_>) -> String {
    let area = a.grid.area();
    let ppm = map_ppm(&area);
    let (mw, mh) = (area.width() * ppm, area.height() * ppm);
    let chart_w = mw.max(480.0);
    let series: Vec<Series> = a
        .held
        .iter()
        .map(|(id, v)| Series {
            label: format!("held reliability, {id}"),
            points: a.times.iter().zip(v).map(|(t, r)| [*t, *r]).collect(),
        })
        .collect();
    let c = ChartFigure {
        title: "",
        subtitle: "",
        x_label: "time (s)",
        y_label: a.reliability_label,
        lines: &series,
        points: &[],
        x_range: None,
        y_range: None,
    };
    let mut entries = people_entries(a.people);
    if a.blocked.iter().any(|b| *b) {
        entries.push(Entry {
            swatch: Swatch::Area(palette::OBSTACLE, palette::OBSTACLE, 1.0, false),
            text: "obstacle".into(),
        });
    }
    if !a.trajectory.is_empty() {
        entries
            .push(Entry { swatch: Swatch::Line(marks::ROBOT, 2.5, None), text: "robot trajectory".into() });
        entries.push(Entry { swatch: Swatch::Dot(marks::ROBOT, 4.0), text: "start".into() });
        entries.push(Entry { swatch: Swatch::Robot, text: "robot at the end".into() });
    }
    if a.destination.is_some() {
        entries.push(Entry { swatch: Swatch::Cross(marks::MINIMUM), text: "last destination".into() });
    }
    entries.extend(chart::chart_entries(&c));

    let top = MARGIN + TITLE_HEIGHT;
    let chart_y = top + mh + SCALE_HEIGHT + GAP;
    let legend_x = MARGIN + chart_w + GAP;
    let width = legend_x + LEGEND_WIDTH + MARGIN;
    let height = (chart_y + CHART_HEIGHT).max(top + legend::legend_height(entries.len())) + MARGIN;
    let mut svg = Svg::new(width, height);
    draw_title(&mut svg, a.title, a.subtitle, width - 2.0 * MARGIN);

    let t = Transform::new(&area, ppm, MARGIN, top);
    svg.open_group("class=\"map\"");
    let obstacle = crate::occupancy::hex_rgb(palette::OBSTACLE);
    let colour = |k: usize| {
        a.blocked.get(k).copied().unwrap_or(false).then_some([obstacle[0], obstacle[1], obstacle[2], 255])
    };
    svg.rect((MARGIN, top), (mw, mh), "fill=\"#ffffff\"");
    svg.raw(&cells_image(&a.grid, &t, colour));
    svg.rect((MARGIN, top), (mw, mh), "fill=\"none\" stroke=\"#444444\" stroke-width=\"1\"");
    svg.close_group();
    draw_people(&mut svg, a.people, &t);
    if let (Some(first), Some(last)) = (a.trajectory.first(), a.trajectory.last()) {
        let mut d = PathData::new();
        for (i, p) in a.trajectory.iter().enumerate() {
            let q = t.apply(&Point::new(p[0], p[1]));
            if i == 0 {
                d.move_to(q);
            } else {
                d.line_to(q);
            }
        }
        svg.open_group("class=\"trajectory\"");
        svg.path(
            &d,
            &format!(
                "fill=\"none\" stroke=\"{}\" stroke-width=\"2.5\" stroke-linejoin=\"round\"",
                marks::ROBOT
            ),
        );
        let mut s = PathData::new();
        s.disc(t.apply(&Point::new(first[0], first[1])), 4.0);
        svg.path(&s, &format!("fill=\"{}\"", marks::ROBOT));
        marks::draw_robot(
            &mut svg,
            t.apply(&Point::new(last[0], last[1])),
            last[2],
            t.len(a.robot_radius).max(4.0),
        );
        svg.close_group();
    }
    if let Some([x, y]) = a.destination {
        marks::draw_cross(&mut svg, t.apply(&Point::new(x, y)), 7.0, marks::MINIMUM);
    }
    scale_bar::draw_scale_bar(&mut svg, ppm, (MARGIN, top + mh + 14.0));
    chart::draw_chart(&mut svg, &c, (MARGIN, chart_y), (chart_w, CHART_HEIGHT));
    legend::draw_legend(&mut svg, &entries, (legend_x, top));
    svg.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn approach_figure_has_map_chart_and_legend() {
        let grid = GridFrame { min: [0.0, 0.0], resolution: 0.5, width: 6, height: 4 };
        let mut blocked = vec![false; 24];
        blocked[5] = true;
        let people = [PersonMark { id: "p1".into(), position: [2.0, 1.5], facing: 3.1 }];
        let held = [("p1".to_string(), vec![0.1, 0.3, 0.5])];
        let a = ApproachFigure {
            title: "approach",
            subtitle: "reached",
            grid,
            blocked: &blocked,
            people: &people,
            trajectory: &[[0.3, 0.3, 0.0], [1.0, 1.0, 0.5], [1.4, 1.4, 0.8]],
            robot_radius: 0.2,
            destination: Some([1.4, 1.5]),
            times: &[0.0, 1.0, 2.0],
            held: &held,
            reliability_label: "held image reliability",
        };
        let svg = approach_svg(&a);
        for s in [
            ">approach<",
            ">person p1<",
            ">robot trajectory<",
            ">last destination<",
            ">time (s)<",
            ">held image reliability<",
            ">held reliability, p1<",
            "class=\"scale-bar\"",
            "class=\"trajectory\"",
        ] {
            assert!(svg.contains(s), "{s} missing");
        }
        assert_eq!(svg, approach_svg(&a));
    }
}
