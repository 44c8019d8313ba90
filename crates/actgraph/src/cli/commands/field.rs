//! `actgraph field`: the multimodal potential field (eq. 4.11) of a scene,
//! its minimum and the people's expected reliabilities there.

use crate::cli::context::{Input, load};
use crate::cli::exit::CliError;
use actgraph_hri::HriSetup;
use actgraph_hri::field::{distance_and_angle, evaluate_parallel};
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// A field grid in the `--json` reports (`field`, `field --action`).
#[derive(Serialize)]
pub(crate) struct GridOut {
    pub(crate) min: [f64; 2],
    pub(crate) resolution: f64,
    pub(crate) width: usize,
    pub(crate) height: usize,
}

impl GridOut {
    /// The report of `g`.
    pub(crate) fn of(g: &actgraph_hri::field::FieldGrid) -> Self {
        Self { min: g.min, resolution: g.resolution, width: g.width, height: g.height }
    }
}

#[derive(Serialize)]
struct MinimumOut {
    position: [f64; 2],
    value: f64,
}

#[derive(Serialize)]
struct PersonOut {
    id: String,
    distance: f64,
    image_reliability: f64,
    voice_reliability: f64,
    held_reliability: f64,
}

#[derive(Serialize)]
struct TimingOut {
    field: f64,
    obstacles: f64,
    potential: f64,
    tables: f64,
}

#[derive(Serialize)]
pub(crate) struct FieldReport {
    scene: String,
    grid: GridOut,
    minimum: MinimumOut,
    people: Vec<PersonOut>,
    timing_ms: TimingOut,
    w_s: f64,
    w_s_source: String,
    r_held_ave: f64,
    minimum_footprint_free: Option<MinimumOut>,
    knowledge: Option<String>,
}

/// The scene's HRI setup; every problem is bad input naming file and field.
pub(crate) fn setup(
    planner: &crate::Planner,
    input: &Input<'_>,
) -> Result<(actgraph_scene::Scene, HriSetup), CliError> {
    let session = load(planner, input)?;
    let setup = session.hri()?;
    let scene = session.scene().clone();
    if setup.people.is_empty() {
        return Err(CliError::BadInput(format!(
            "{}: objects: no object labelled 'person' (the field needs people)",
            input.path.display()
        )));
    }
    Ok((scene, setup))
}

/// `v` rounded to `digits` decimals (the reports' precision).
pub(crate) fn r(v: f64, digits: i32) -> f64 {
    let s = 10f64.powi(digits);
    (v * s).round() / s
}

/// The field of a scene's setup with its report (what `field --json`
/// prints) and the obstacle potential it was computed on.
pub(crate) struct FieldRun {
    /// The report.
    pub(crate) report: FieldReport,
    /// The field.
    pub(crate) field: actgraph_hri::field::Field,
    /// The obstacle potential.
    pub(crate) po: actgraph_hri::ObstaclePotential,
}

/// Computes the field of `setup` and its report.
pub(crate) fn compute(scene: &actgraph_scene::Scene, setup: &HriSetup) -> FieldRun {
    let t0 = Instant::now();
    let kernel = setup.kernel();
    let t1 = Instant::now();
    let po = setup.obstacle_potential();
    let t2 = Instant::now();
    let field = evaluate_parallel(&po, &kernel, &setup.people, setup.w_s);
    let t3 = Instant::now();
    let ms = |a: Instant, b: Instant| r((b - a).as_secs_f64() * 1e3, 4);
    let m = field.min_position();
    let free = field.min_where_clear(&po, setup.footprint_radius).map(|k| MinimumOut {
        position: {
            let p = setup.grid.center_of(k);
            [r(p.x, 6), r(p.y, 6)]
        },
        value: r(f64::from(field.values[k]), 6),
    });
    let r_ave = setup.people.iter().map(|p| p.held).sum::<f64>() / setup.people.len() as f64;
    let people = setup
        .people
        .iter()
        .map(|p| {
            let (d, phi) = distance_and_angle(p, &m);
            PersonOut {
                id: p.id.clone(),
                distance: r(d, 4),
                image_reliability: r(setup.image.evaluate(d, phi), 4),
                voice_reliability: r(setup.voice.evaluate(d, phi), 4),
                held_reliability: p.held,
            }
        })
        .collect();
    let report = FieldReport {
        scene: scene.name.clone(),
        grid: GridOut::of(&setup.grid),
        minimum: MinimumOut { position: [r(m.x, 6), r(m.y, 6)], value: r(f64::from(field.min_value()), 6) },
        people,
        timing_ms: TimingOut {
            field: ms(t1, t3),
            obstacles: ms(t1, t2),
            potential: ms(t2, t3),
            tables: ms(t0, t1),
        },
        w_s: setup.w_s,
        w_s_source: setup.w_s_source.clone(),
        r_held_ave: r(r_ave, 6),
        minimum_footprint_free: free,
        knowledge: setup.knowledge_file.as_ref().map(|p| p.display().to_string()),
    };
    FieldRun { report, field, po }
}

pub(crate) fn run(
    planner: &crate::Planner,
    input: &Input<'_>,
    json: bool,
    png: Option<&Path>,
) -> Result<i32, CliError> {
    let (scene, setup) = setup(planner, input)?;
    let FieldRun { report, field, po } = compute(&scene, &setup);
    let r_ave = setup.people.iter().map(|p| p.held).sum::<f64>() / setup.people.len() as f64;
    if let Some(file) = png {
        let robot = [scene.robot.pose.x, scene.robot.pose.y, scene.robot.pose.yaw];
        let svg = super::figures::field_svg(
            &scene.name,
            &field,
            &po,
            &setup.people,
            robot,
            setup.footprint_radius,
            setup.w_s,
        );
        super::figures::write(file, &svg, true)?;
    }
    if json {
        crate::cli::output::emit_json(&report);
    } else {
        use std::fmt::Write as _;
        let mut o = String::new();
        let _ = writeln!(
            o,
            "scene {}: grid {} x {} cells at {} m; {} people; w_s {} ({}); r_held_ave {:.3}",
            report.scene,
            report.grid.width,
            report.grid.height,
            report.grid.resolution,
            report.people.len(),
            report.w_s,
            report.w_s_source,
            r_ave
        );
        let _ = writeln!(
            o,
            "minimum: {:.6} at ({:.3}, {:.3})",
            report.minimum.value, report.minimum.position[0], report.minimum.position[1]
        );
        if let Some(f) = &report.minimum_footprint_free {
            let _ = writeln!(
                o,
                "minimum where the footprint fits: {:.6} at ({:.3}, {:.3})",
                f.value, f.position[0], f.position[1]
            );
        }
        for p in &report.people {
            let _ = writeln!(
                o,
                "  {}: distance {:.3} m, image reliability {:.3}, voice reliability {:.3}",
                p.id, p.distance, p.image_reliability, p.voice_reliability
            );
        }
        let _ = writeln!(
            o,
            "timing: field {:.3} ms (obstacles {:.3}, potential {:.3}; tables {:.3})",
            report.timing_ms.field,
            report.timing_ms.obstacles,
            report.timing_ms.potential,
            report.timing_ms.tables
        );
        crate::cli::output::emit(&o);
    }
    Ok(0)
}
