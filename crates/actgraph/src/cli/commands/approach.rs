//! `actgraph approach`: the approaching-people loop in simulation.

use super::field::setup;
use crate::cli::context::Input;
use crate::cli::exit::CliError;
use std::path::Path;

/// The files `approach` writes.
pub(crate) struct Outputs<'a> {
    pub(crate) svg: Option<&'a Path>,
    pub(crate) png: Option<&'a Path>,
    pub(crate) mcap: Option<&'a Path>,
}

pub(crate) fn run(
    planner: &crate::Planner,
    input: &Input<'_>,
    json: bool,
    out: &Outputs<'_>,
    seed: Option<u64>,
) -> Result<i32, CliError> {
    let (svg, png) = (out.svg, out.png);
    let (scene, setup) = setup(planner, input)?;
    let start_ns = super::export::now_ns();
    let report =
        actgraph_hri::run_approach(&scene.name, &setup, scene.robot.pose, &scene.robot.footprint, seed);
    if let Some(file) = out.mcap {
        let bytes =
            actgraph_export::recording::approach_recording(&report, &setup, &Default::default(), start_ns)
                .and_then(|r| r.finish())
                .map_err(|e| super::export::export_error(input.path, e))?;
        super::common::write_file(file, &bytes)?;
    }
    if svg.is_some() || png.is_some() {
        let po = setup.obstacle_potential();
        let fig = super::figures::approach_svg(&report, &po, &setup.people, setup.footprint_radius);
        if let Some(f) = svg {
            super::figures::write(f, &fig, false)?;
        }
        if let Some(f) = png {
            super::figures::write(f, &fig, true)?;
        }
    }
    if json {
        crate::cli::output::emit_json(&report);
    } else {
        use std::fmt::Write as _;
        let mut o = String::new();
        let f = &report.final_state;
        let _ = writeln!(
            o,
            "scene {}: {} after {:.1} s ({}), collision free: {}, {} replans, path {:.2} m",
            report.scene,
            if report.reached { "reached" } else { "not reached" },
            report.duration_s,
            report.stop_reason,
            report.collision_free,
            report.replans,
            report.path_length
        );
        if let Some(reason) = &report.reason {
            let _ = writeln!(o, "not reached: {reason}");
        }
        let _ = writeln!(
            o,
            "final position ({:.3}, {:.3}), w_s {} ({})",
            f.position[0], f.position[1], report.w_s, report.w_s_source
        );
        for p in &report.people {
            let _ = writeln!(
                o,
                "  {}: held reliability {:.3}, distance {:.3} m, angle {:.1} deg, expected image {:.3}, voice {:.3}",
                p.id,
                f.held_reliability[&p.id],
                p.distance,
                p.angle_deg,
                p.image_reliability,
                p.voice_reliability
            );
        }
        let _ = writeln!(
            o,
            "timing: {:.1} ms total (field {:.3} ms, path {:.3} ms per replan)",
            report.timing_ms.total, report.timing_ms.field_mean, report.timing_ms.plan_mean
        );
        crate::cli::output::emit(&o);
    }
    // Not reached is an outcome, like `plan` without a strategy: exit 3
    // after the report (and the figures), with the reason on stderr.
    if let Some(reason) = &report.reason {
        eprintln!("actgraph: {}: not reached: {reason}", input.path.display());
        return Ok(3);
    }
    Ok(0)
}
