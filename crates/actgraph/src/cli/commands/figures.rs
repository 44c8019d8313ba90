//! The HRI figures: hri's data handed to the render crate (hri does not
//! depend on render), drawn as SVG, and PNG from the same SVG.

use crate::cli::exit::CliError;
use actgraph_hri::field::{Field, FieldGrid, FieldPerson, ObstaclePotential};
use actgraph_hri::figure::{blocked_cells, model_curves, sample_groups};
use actgraph_hri::{ApproachReport, ReliabilityModel};
use actgraph_render::{ApproachFigure, ChartFigure, FieldFigure, GridFrame, PersonMark, Series};
use std::path::Path;

fn frame(g: &FieldGrid) -> GridFrame {
    GridFrame { min: g.min, resolution: g.resolution, width: g.width, height: g.height }
}

fn marks(people: &[FieldPerson]) -> Vec<PersonMark> {
    people
        .iter()
        .map(|p| PersonMark { id: p.id.clone(), position: [p.position.x, p.position.y], facing: p.facing })
        .collect()
}

/// Writes `svg` to `path` as SVG text, or rendered to PNG when `png`.
pub(crate) fn write(path: &Path, svg: &str, png: bool) -> Result<(), CliError> {
    if png {
        let bytes = actgraph_render::svg_to_png(svg, 1.0)
            .map_err(|e| CliError::Other(format!("{}: cannot draw the figure: {e}", path.display())))?;
        super::common::write_figure(path, &bytes)
    } else {
        super::common::write_figure(path, svg.as_bytes())
    }
}

/// The multimodal potential field (eq. 4.11) with its minimum, the people
/// and the robot.
pub(crate) fn field_svg(
    scene: &str,
    field: &Field,
    obstacles: &ObstaclePotential,
    people: &[FieldPerson],
    robot: [f64; 3],
    robot_radius: f64,
    w_s: f64,
) -> String {
    let blocked = blocked_cells(obstacles);
    let people = marks(people);
    let m = field.min_position();
    let lo = f64::from(field.min_value());
    let title = format!("{scene} \u{2014} multimodal potential field");
    let subtitle = format!(
        "eq. 4.11, w_s {w_s}; {} x {} cells of {} m; minimum {lo:.3} at ({:.2}, {:.2}); dark = low = good",
        field.grid.width, field.grid.height, field.grid.resolution, m.x, m.y
    );
    actgraph_render::field_svg(&FieldFigure {
        title: &title,
        subtitle: &subtitle,
        grid: frame(&field.grid),
        values: &field.values,
        blocked: &blocked,
        value_label: "potential P",
        // As before: values above 0 (obstacle repulsion) share the top colour.
        range: Some([lo, 0.0f64.max(lo + 1e-6)]),
        people: &people,
        minimum: Some([m.x, m.y]),
        robot: Some(robot),
        robot_radius,
        candidates: &[],
    })
}

/// The approach run: trajectory over the map, held reliability over time.
pub(crate) fn approach_svg(
    report: &ApproachReport,
    obstacles: &ObstaclePotential,
    people: &[FieldPerson],
    robot_radius: f64,
) -> String {
    let blocked = blocked_cells(obstacles);
    let marks = marks(people);
    let trajectory: Vec<[f64; 3]> = report.trajectory.iter().map(|r| [r[1], r[2], r[3]]).collect();
    // Series in the people's order, so each has its person's colour.
    let held: Vec<(String, Vec<f64>)> = people
        .iter()
        .filter_map(|p| report.reliability.held.get(&p.id).map(|v| (p.id.clone(), v.clone())))
        .collect();
    let title = format!("{} \u{2014} approaching people", report.scene);
    let subtitle = format!(
        "{} after {:.1} s ({}), {} replans, path {:.2} m, w_s {}",
        if report.reached { "reached" } else { "not reached" },
        report.duration_s,
        report.stop_reason,
        report.replans,
        report.path_length,
        report.w_s
    );
    actgraph_render::approach_svg(&ApproachFigure {
        title: &title,
        subtitle: &subtitle,
        grid: frame(obstacles.grid()),
        blocked: &blocked,
        people: &marks,
        trajectory: &trajectory,
        robot_radius,
        destination: Some(report.final_state.destination),
        times: &report.reliability.t,
        held: &held,
        reliability_label: "held image reliability",
    })
}

/// The measured reliability over distance by angle band and the fitted
/// model's curves.
pub(crate) fn fit_svg(
    model_name: &str,
    data: &[actgraph_hri::fit::Sample],
    model: &dyn ReliabilityModel,
    rms: f64,
) -> String {
    let d_max = data.iter().map(|s| s.d).filter(|d| d.is_finite()).fold(1.0, f64::max) * 1.05;
    let to_series = |v: Vec<(String, Vec<[f64; 2]>)>| -> Vec<Series> {
        v.into_iter().map(|(label, points)| Series { label, points }).collect()
    };
    let lines = to_series(model_curves(model, d_max, 200));
    let points = to_series(sample_groups(data, model.uses_angle()));
    let title = format!("reliability model {model_name} fitted to {} rows", data.len());
    let subtitle = format!("least squares, rms residual {rms:.4}; lines: the model, dots: the data");
    actgraph_render::chart_svg(&ChartFigure {
        title: &title,
        subtitle: &subtitle,
        x_label: "distance d (m)",
        y_label: "recognition reliability",
        lines: &lines,
        points: &points,
        x_range: Some([0.0, d_max]),
        y_range: None,
    })
}

/// One action model's field (`field --action`): the potential
/// `-mean r + P^O` around the target people, with the candidate execution
/// positions shaded by reliability and the best one crossed.
#[allow(clippy::too_many_arguments)]
pub(crate) fn model_field_svg(
    scene: &str,
    action: &str,
    model: &str,
    field: &actgraph_hri::action_field::ActionField,
    people: &[(String, actgraph_geometry::Pose2)],
    candidates: &[actgraph_hri::action_field::ActionCandidate],
    robot: [f64; 3],
    robot_radius: f64,
) -> String {
    let blocked: Vec<bool> = field.clearance.iter().map(|c| *c <= 0.0).collect();
    let marks: Vec<PersonMark> = people
        .iter()
        .map(|(id, p)| PersonMark { id: id.clone(), position: [p.x, p.y], facing: p.yaw })
        .collect();
    let lo = field
        .potential
        .iter()
        .zip(&blocked)
        .filter(|(v, b)| !**b && v.is_finite())
        .map(|(v, _)| f64::from(*v))
        .fold(0.0, f64::min);
    let best = candidates.first();
    let shown: Vec<actgraph_render::Candidate> = candidates
        .iter()
        .map(|c| actgraph_render::Candidate {
            layer: 0,
            position: [c.pose.x, c.pose.y],
            reliability: c.reliability,
            chosen: false,
        })
        .collect();
    // the field covers the model's range around the people: the robot is
    // drawn only when it stands on it
    let area = frame(&field.grid).area();
    let robot = Some(robot).filter(|[x, y, _]| area.contains(&actgraph_geometry::Point::new(*x, *y)));
    let title = format!("{scene} \u{2014} action model of {action}");
    let best_text = match best {
        Some(c) => format!("best r {:.3} at ({:.2}, {:.2})", c.reliability, c.pose.x, c.pose.y),
        None => "no feasible candidate".into(),
    };
    let subtitle = format!(
        "{model}; P = -mean r + P^O, dark = low = good; {} candidates, {best_text}",
        candidates.len()
    );
    actgraph_render::field_svg(&FieldFigure {
        title: &title,
        subtitle: &subtitle,
        grid: frame(&field.grid),
        values: &field.potential,
        blocked: &blocked,
        value_label: "potential P",
        range: Some([lo, 0.0f64.max(lo + 1e-6)]),
        people: &marks,
        minimum: best.map(|c| [c.pose.x, c.pose.y]),
        robot,
        robot_radius,
        candidates: &shown,
    })
}
