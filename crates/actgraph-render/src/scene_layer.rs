//! The scene under the graph: walls, plain obstacles, objects coloured by
//! label (removed ones dashed and faded), object ids, the start footprint
//! and the goal marker.

use crate::canvas::{PathData, Svg, Transform, num};
use crate::palette;
use actgraph_geometry::{ObstacleKind, ObstacleSet, PlacedShape, Point, Pose2, Shape};
use actgraph_scene::Scene;

/// Pixel outline of a placed shape, added to `d`.
pub(crate) fn shape_path(d: &mut PathData, shape: &PlacedShape, t: &Transform) {
    match shape {
        PlacedShape::Circle { center, radius } => {
            d.disc(t.apply(center), t.len(*radius));
        }
        PlacedShape::Polygon { vertices } => {
            let pts: Vec<(f64, f64)> = vertices.iter().map(|v| t.apply(v)).collect();
            d.polygon(&pts);
        }
    }
}

/// The room's wall (solid) or virtual bounds (dashed, light).
pub(crate) fn draw_bounds(svg: &mut Svg, set: &ObstacleSet, virtual_bounds: bool, t: &Transform) {
    let Some(b) = set.bounds() else { return };
    let (x0, y0) = t.apply(&Point::new(b.min.x, b.max.y));
    let (x1, y1) = t.apply(&Point::new(b.max.x, b.min.y));
    let attrs = if virtual_bounds {
        format!("fill=\"none\" stroke=\"{}\" stroke-width=\"1\" stroke-dasharray=\"6 4\"", palette::WALL)
    } else {
        format!("fill=\"none\" stroke=\"{}\" stroke-width=\"3\"", palette::WALL)
    };
    svg.rect((x0, y0), (x1 - x0, y1 - y0), &format!("class=\"bounds\" {attrs}"));
}

/// Plain polygon obstacles (those without semantics), grey.
pub(crate) fn draw_plain_obstacles(svg: &mut Svg, set: &ObstacleSet, t: &Transform) {
    let mut d = PathData::new();
    for o in set.obstacles().filter(|o| o.kind == ObstacleKind::Polygon) {
        shape_path(&mut d, &o.shape, t);
    }
    svg.path(
        &d,
        &format!("class=\"obstacles\" fill=\"{0}\" stroke=\"{0}\" stroke-width=\"0.8\"", palette::OBSTACLE),
    );
}

/// Objects coloured by label. Objects in `removed` are dashed and faded;
/// objects in `replaced` (moved, or in another state such as an open door)
/// are dashed and faded where they were and solid in their shape here;
/// objects that are not base obstacles (standing on or held) are drawn
/// last, solid, so they show on top of their support.
pub(crate) fn draw_objects(
    svg: &mut Svg,
    scene: &Scene,
    removed: &[String],
    replaced: &[actgraph_builder::ReplacedObject],
    t: &Transform,
) {
    let loose = scene.carried_or_supported();
    let is_loose = |id: &str| loose.contains(&id);
    let ordered = scene
        .objects
        .iter()
        .filter(|o| !is_loose(&o.id))
        .chain(scene.objects.iter().filter(|o| is_loose(&o.id)));
    svg.open_group("class=\"objects\"");
    for o in ordered {
        let colour = palette::label_color(&o.label);
        let mut d = PathData::new();
        shape_path(&mut d, &o.shape.placed(&o.pose), t);
        let now = replaced.iter().find(|r| r.id == o.id);
        let gone = removed.contains(&o.id) || now.is_some();
        if let Some(r) = now {
            let mut here = PathData::new();
            shape_path(&mut here, &r.shape, t);
            svg.path(
                &here,
                &format!("fill=\"{colour}\" fill-opacity=\"0.55\" stroke=\"{colour}\" stroke-width=\"1.2\""),
            );
        }
        let style = if gone {
            format!(
                "fill=\"{colour}\" fill-opacity=\"0.12\" stroke=\"{colour}\" stroke-width=\"1.2\" stroke-dasharray=\"4 3\" stroke-opacity=\"0.8\""
            )
        } else if is_loose(&o.id) {
            format!("fill=\"{colour}\" fill-opacity=\"0.95\" stroke=\"#ffffff\" stroke-width=\"1\"")
        } else {
            format!("fill=\"{colour}\" fill-opacity=\"0.55\" stroke=\"{colour}\" stroke-width=\"1.2\"")
        };
        svg.path(&d, &style);
    }
    svg.close_group();
}

/// The font size of object ids at this scale.
pub(crate) fn id_font_size(t: &Transform) -> f64 {
    (0.14 * t.ppm()).clamp(7.0, 11.0)
}

/// A halo so text stays readable over lines.
pub(crate) const HALO: &str =
    "stroke=\"#ffffff\" stroke-width=\"2.5\" stroke-linejoin=\"round\" paint-order=\"stroke\"";

/// Object ids as small text at the objects (below, for objects standing on
/// another, so the two ids do not overlap).
pub(crate) fn draw_object_ids(svg: &mut Svg, scene: &Scene, removed: &[String], t: &Transform) {
    let loose = scene.carried_or_supported();
    let fs = id_font_size(t);
    svg.open_group(&format!(
        "class=\"object-ids\" font-size=\"{}\" text-anchor=\"middle\" fill=\"{}\" {HALO}",
        num(fs),
        palette::TEXT
    ));
    for o in &scene.objects {
        let (x, mut y) = t.apply(&o.pose.position());
        if loose.contains(&o.id.as_str()) {
            y += t.len(o.shape.circumradius()) + fs;
        } else {
            y += 0.35 * fs;
        }
        let gone = removed.contains(&o.id);
        let extra = if gone { "fill-opacity=\"0.6\" font-style=\"italic\"" } else { "" };
        svg.text((x, y), &o.id, extra);
    }
    svg.close_group();
}

/// The robot's footprint outline at `pose` with a heading tick.
pub(crate) fn draw_start(svg: &mut Svg, scene: &Scene, pose: &Pose2, t: &Transform) {
    let fp = &scene.robot.footprint;
    let mut d = PathData::new();
    match fp.shape() {
        Shape::Circle(r) => {
            d.disc(t.apply(&pose.position()), t.len(*r));
        }
        _ => {
            let pts: Vec<(f64, f64)> =
                fp.local_hull().iter().map(|p| t.apply(&pose.transform_point(p))).collect();
            d.polygon(&pts);
        }
    }
    let c = palette::START;
    svg.path(
        &d,
        &format!("class=\"start\" fill=\"{c}\" fill-opacity=\"0.18\" stroke=\"{c}\" stroke-width=\"2\""),
    );
    let tip = pose.transform_point(&Point::new(1.5 * fp.radius(), 0.0));
    svg.line(
        t.apply(&pose.position()),
        t.apply(&tip),
        &format!("stroke=\"{c}\" stroke-width=\"2\" stroke-linecap=\"round\""),
    );
}

/// A five-pointed star path centred at a pixel point.
pub(crate) fn star(d: &mut PathData, (cx, cy): (f64, f64), outer: f64) {
    let inner = outer * 0.45;
    let pts: Vec<(f64, f64)> = (0..10)
        .map(|i| {
            let a = std::f64::consts::FRAC_PI_2 + i as f64 * std::f64::consts::PI / 5.0;
            let r = if i % 2 == 0 { outer } else { inner };
            (cx + r * a.cos(), cy - r * a.sin())
        })
        .collect();
    d.polygon(&pts);
}

/// The star size of the goal marker.
pub(crate) fn goal_radius(t: &Transform) -> f64 {
    t.len(0.2).clamp(7.0, 14.0)
}

/// The goal marker: a gold star.
pub(crate) fn draw_goal(svg: &mut Svg, goal: &Point, t: &Transform) {
    let mut d = PathData::new();
    star(&mut d, t.apply(goal), goal_radius(t));
    svg.path(
        &d,
        &format!(
            "class=\"goal\" fill=\"{}\" stroke=\"#7a5a00\" stroke-width=\"1.2\" stroke-linejoin=\"round\"",
            palette::GOAL
        ),
    );
}

/// Small "start" / "goal" captions next to the markers.
pub(crate) fn draw_start_goal_captions(svg: &mut Svg, scene: &Scene, t: &Transform) {
    let fs = id_font_size(t) + 1.0;
    let attrs = format!("font-size=\"{}\" font-weight=\"bold\" {HALO}", num(fs));
    let start = scene.robot.pose.position();
    let (sx, sy) = t.apply(&start);
    let r = t.len(scene.robot.footprint.radius());
    svg.text((sx + r + 3.0, sy - r * 0.4), "start", &format!("fill=\"{}\" {attrs}", palette::START));
    if let Some(g) = scene.task.goal.position {
        let (gx, gy) = t.apply(&g);
        let gr = goal_radius(t);
        svg.text((gx + gr + 2.0, gy - gr * 0.4), "goal", &format!("fill=\"#8a6500\" {attrs}"));
    }
}
