//! Times the parts of one field run on scenes, on one core:
//! `cargo run --release -p actgraph-hri --example field_parts -- SCENE...`.
//! Each part runs in a batch; the time per run is the thread's CPU time
//! (`/proc/thread-self/schedstat`, so a busy machine inflates it less than
//! wall time) where available, else wall time. A development aid: `cargo
//! xtask peer` is the side-by-side measurement.

use actgraph_hri::field::{FieldKernel, ObstaclePotential, evaluate, evaluate_parallel};
use actgraph_hri::{HriSetup, ModelRegistry};
use actgraph_plugin_expression_reliability as _;
use actgraph_plugin_image_reliability as _;
use actgraph_plugin_voice_reliability as _;
use actgraph_scene::{LoadOptions, SubsystemRegistry, load_scene};
use std::hint::black_box;
use std::time::Instant;

/// CPU time of this thread (ns), if the kernel tells.
fn cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat").ok()?.split_whitespace().next()?.parse().ok()
}

/// Milliseconds per call of `f`, over batches of about 0.2 s; the best of 5 batches.
fn time(f: &mut dyn FnMut()) -> f64 {
    let t = Instant::now();
    f();
    let once = t.elapsed().as_secs_f64().max(1e-6);
    let n = ((0.2 / once) as usize).clamp(1, 100_000);
    let mut best = f64::INFINITY;
    let batches = std::env::var("FIELD_PARTS_BATCHES").ok().and_then(|v| v.parse().ok()).unwrap_or(5);
    for _ in 0..batches {
        let (c0, t0) = (cpu_ns(), Instant::now());
        for _ in 0..n {
            f();
        }
        let wall = t0.elapsed().as_secs_f64();
        let secs = match (c0, cpu_ns()) {
            (Some(a), Some(b)) => (b - a) as f64 * 1e-9,
            _ => wall,
        };
        best = best.min(secs / n as f64 * 1e3);
    }
    best
}

fn main() {
    let _ = actgraph_plugin_mobile_base::CAPABILITIES;
    let _ = actgraph_plugin_speaker::CAPABILITIES;
    let _ = actgraph_plugin_manipulator::CAPABILITIES;
    let subs = SubsystemRegistry::from_inventory().expect("subsystems");
    let models = ModelRegistry::from_inventory().expect("models");
    for arg in std::env::args().skip(1) {
        let scene = match load_scene(arg.as_ref(), &LoadOptions { subsystems: &subs, check_positions: false })
        {
            Ok(s) => s,
            Err(e) => {
                eprintln!("{arg}: {e}");
                continue;
            }
        };
        let setup = HriSetup::new(&scene, &models).expect("setup");
        let kernel = setup.kernel();
        let po = setup.obstacle_potential();
        let only = std::env::var("FIELD_PARTS_ONLY").unwrap_or_default();
        let time =
            |f: &mut dyn FnMut(), part: &str| if only.is_empty() || only == part { time(f) } else { 0.0 };
        let t_setup = time(
            &mut || {
                black_box(HriSetup::new(&scene, &models).expect("setup"));
            },
            "setup",
        );
        let t_tables = time(
            &mut || {
                black_box(setup.kernel());
            },
            "tables",
        );
        let t_obst = time(
            &mut || {
                black_box(ObstaclePotential::compute(
                    &setup.obstacles,
                    setup.walls,
                    &setup.grid,
                    &setup.knowledge.obstacle,
                ));
            },
            "obstacles",
        );
        let t_pot = time(
            &mut || {
                let f = evaluate(&po, &kernel, &setup.people, setup.w_s);
                black_box(f.min_where_clear(&po, setup.footprint_radius));
            },
            "potential",
        );
        let t_par = {
            let t = Instant::now();
            let n = 20;
            for _ in 0..n {
                black_box(evaluate_parallel(&po, &kernel, &setup.people, setup.w_s).min_index);
            }
            t.elapsed().as_secs_f64() * 1e3 / f64::from(n)
        };
        let _: &FieldKernel = &kernel;
        let name = std::path::Path::new(&arg).file_stem().unwrap_or_default().to_string_lossy().into_owned();
        println!(
            "{name:22} {}x{} setup {t_setup:.3} tables {t_tables:.3} obstacles {t_obst:.3} potential {t_pot:.3} = {:.3} ms (cpu, 1 core) | evaluate_parallel {t_par:.3} ms wall | map {:?}",
            setup.grid.width,
            setup.grid.height,
            t_setup + t_tables + t_obst + t_pot,
            po.map_term()
        );
    }
}
