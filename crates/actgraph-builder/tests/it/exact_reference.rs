//! The planner's movement-only cost against the exact shortest path of the
//! disc robot (`reference.rs`, a lower bound): within 1 % on the fixture
//! scenes and on 24 seeded random rooms, never below the reference, and
//! infeasible exactly when the reference has no path. The reference itself
//! is checked against a closed-form case and the Python peer's values.

use crate::common::{Fp, Obj, RoomSpec, fixture};
use crate::invariants::check_plan;
use crate::reference::Reference;
use actgraph_geometry::distance::{distance_point_ring, point_in_polygon, segments_intersect};
use actgraph_geometry::{PlacedShape, Point, Pose2, Shape};
use actgraph_scene::Scene;

/// Allowed excess of the planner over the reference (issue 11: 1 %; it
/// was 5 % before the planner pulled paths taut, measured 2026-12-20: at
/// most +0.01 % on the fixtures and +0.03 % on the random rooms).
const MAX_EXCESS: f64 = 0.01;

/// The reference of a scene with bounds: every object except carried or
/// supported ones, and every plain polygon, grown by the footprint radius.
fn reference_of(scene: &Scene) -> Reference {
    reference_without(scene, &[], scene.robot.footprint.radius())
}

/// [`reference_of`] without the objects `without` (a predicted world),
/// grown by `r`.
pub(crate) fn reference_without(scene: &Scene, without: &[&str], r: f64) -> Reference {
    let skip = scene.carried_or_supported();
    let mut shapes: Vec<PlacedShape> = scene
        .objects
        .iter()
        .filter(|o| !skip.contains(&o.id.as_str()) && !without.contains(&o.id.as_str()))
        .map(|o| o.shape.placed(&o.pose))
        .collect();
    shapes.extend(scene.obstacles.iter().map(|p| PlacedShape::Polygon { vertices: p.clone() }));
    let bounds = scene.bounds.expect("the reference needs bounds");
    Reference::new(&shapes, &bounds, r)
}

pub(crate) fn reference_cost(scene: &Scene) -> Option<f64> {
    let goal = scene.task.goal.position.expect("a goal position");
    reference_of(scene).shortest(&scene.robot.pose.position(), &goal)
}

/// Plans the scene and compares with the reference; returns (planner, reference).
pub(crate) fn compare(scene: &Scene) -> Result<(Option<f64>, Option<f64>), String> {
    let reference = reference_cost(scene);
    let planned = check_plan(scene).map_err(|e| format!("{}: {e}", scene.name))?;
    let name = &scene.name;
    match (planned, reference) {
        (Some(c), Some(r)) if c < r - 1e-5 => {
            Err(format!("{name}: the planner's {c} is below the exact lower bound {r}"))
        }
        (Some(c), Some(r)) if c > (1.0 + MAX_EXCESS) * r => {
            Err(format!("{name}: the planner's {c} is {:.2} % above the exact {r}", 100.0 * (c / r - 1.0)))
        }
        (Some(c), None) => Err(format!("{name}: the planner finds {c} where the reference has no path")),
        (None, Some(r)) => Err(format!("{name}: the planner finds no path, the reference {r}")),
        _ => Ok((planned, reference)),
    }
}

/// The reference around one disc is the closed form (tangents plus arc),
/// a little below it (inscribed polygon).
#[test]
fn reference_matches_closed_form_around_a_disc() {
    let disc = PlacedShape::Circle { center: Point::new(0.0, 0.0), radius: 0.5 };
    let b = actgraph_geometry::Aabb::new(Point::new(-5.0, -5.0), Point::new(5.0, 5.0));
    let r = Reference::new([&disc], &b, 0.25);
    let got = r.shortest(&Point::new(-2.0, 0.0), &Point::new(2.0, 0.0)).unwrap();
    let rr: f64 = 0.75;
    let exact = 2.0 * (4.0 - rr * rr).sqrt() + rr * (std::f64::consts::PI - 2.0 * (rr / 2.0).acos());
    assert!(got <= exact + 1e-9 && got > exact - 1e-3, "{got} vs {exact}");
    // a box across a corridor leaves no way through
    let wall = Shape::Box([0.2, 10.0]).placed(&Pose2::identity());
    let r = Reference::new([&wall], &b, 0.25);
    assert_eq!(r.shortest(&Point::new(-2.0, 0.0), &Point::new(2.0, 0.0)), None);
    // the straight line when nothing is in the way
    let r = Reference::new([&disc], &b, 0.25);
    let d = r.shortest(&Point::new(-2.0, 1.0), &Point::new(2.0, 1.0)).unwrap();
    assert!((d - 4.0).abs() < 1e-12, "{d}");
}

/// The reference agrees with the Python peer's exact values (32-gons there,
/// 64-gons here) within 0.5 %.
#[test]
fn reference_agrees_with_the_peer() {
    for (name, peer) in [("room-L5-n5.json", 4.911), ("room-L10-n20.json", 10.477)] {
        let ours = reference_cost(&fixture(name)).expect("the peer's scenes are solvable");
        println!("exact reference {name}: {ours:.4} m (peer {peer})");
        assert!((ours / peer - 1.0).abs() < 0.005, "{name}: reference {ours} vs the peer's {peer}");
    }
}

/// The planner is within 1 % of the reference on the fixture scenes.
#[test]
fn planner_within_one_percent_on_fixtures() {
    for name in ["room-L5-n5.json", "room-L10-n20.json", "default.json"] {
        let scene = fixture(name);
        let (c, r) = compare(&scene).unwrap_or_else(|e| panic!("{e}"));
        let (c, r) = (c.unwrap(), r.unwrap());
        println!("{name}: planner {c:.4} m, exact {r:.4} m, excess {:+.2} %", 100.0 * (c / r - 1.0));
    }
}

/// splitmix64: a small seeded generator for the room loop.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn random_obj(rng: &mut Rng, size: f64) -> Obj {
    let (x, y) = (rng.uniform(0.3, size - 0.3), rng.uniform(0.3, size - 0.3));
    match rng.next() % 7 {
        0..=2 => Obj::Disc(x, y, rng.uniform(0.1, 0.5)),
        3..=5 => Obj::Box(x, y, rng.uniform(0.2, 1.6), rng.uniform(0.2, 1.0), rng.uniform(-3.2, 3.2)),
        _ => {
            let n = 3 + (rng.next() % 5) as usize;
            let r = rng.uniform(0.2, 0.6);
            let pts = (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * (k as f64 + rng.uniform(0.0, 0.8)) / n as f64;
                    [r * a.cos(), r * a.sin()]
                })
                .collect();
            Obj::Polygon(x, y, rng.uniform(-3.2, 3.2), pts)
        }
    }
}

/// Distance between two placed shapes (0 when they meet).
fn shape_gap(a: &PlacedShape, b: &PlacedShape) -> f64 {
    use PlacedShape::{Circle, Polygon};
    let disc_poly = |c: &Point, r: f64, v: &[Point]| {
        if point_in_polygon(c, v) { 0.0 } else { (distance_point_ring(c, v) - r).max(0.0) }
    };
    match (a, b) {
        (Circle { center: c1, radius: r1 }, Circle { center: c2, radius: r2 }) => {
            ((c1 - c2).norm() - r1 - r2).max(0.0)
        }
        (Circle { center, radius }, Polygon { vertices })
        | (Polygon { vertices }, Circle { center, radius }) => disc_poly(center, *radius, vertices),
        (Polygon { vertices: v }, Polygon { vertices: w }) => {
            let (n, m) = (v.len(), w.len());
            let meet = v.iter().any(|p| point_in_polygon(p, w))
                || w.iter().any(|p| point_in_polygon(p, v))
                || (0..n).any(|i| {
                    (0..m).any(|k| segments_intersect(&v[i], &v[(i + 1) % n], &w[k], &w[(k + 1) % m]))
                });
            if meet {
                0.0
            } else {
                let d1 = v.iter().map(|p| distance_point_ring(p, w)).fold(f64::INFINITY, f64::min);
                let d2 = w.iter().map(|p| distance_point_ring(p, v)).fold(f64::INFINITY, f64::min);
                d1.min(d2)
            }
        }
    }
}

/// Gaps to the four walls of `[0, size]^2` (negative when crossing one).
fn wall_gaps(s: &PlacedShape, size: f64) -> [f64; 4] {
    let b = s.aabb();
    [b.min.x, b.min.y, size - b.max.x, size - b.max.y]
}

/// A random room whose passages are all clearly open or clearly closed for
/// the robot (no gap within [-1, +6] cm of its diameter), so the reference
/// (a lower bound with polygonised arcs) and a resolution-limited planner
/// agree on the topology; start and goal keep 5 cm of margin.
fn random_room(rng: &mut Rng) -> Option<RoomSpec> {
    let size = rng.uniform(4.0, 10.0);
    let n = (rng.next() % 11) as usize;
    let objects: Vec<Obj> = (0..n).map(|_| random_obj(rng, size)).collect();
    let r = rng.uniform(0.15, 0.3);
    let start = [rng.uniform(r, size - r), rng.uniform(r, size - r)];
    let goal = [rng.uniform(r, size - r), rng.uniform(r, size - r)];
    let room =
        RoomSpec { size, objects, walls: Vec::new(), bounded: true, footprint: Fp::Disc(r), start, goal };
    let scene = room.scene();
    let shapes: Vec<PlacedShape> = scene.objects.iter().map(|o| o.shape.placed(&o.pose)).collect();
    let critical = |gap: f64| gap > 2.0 * r - 0.01 && gap < 2.0 * r + 0.06;
    for (i, a) in shapes.iter().enumerate() {
        if wall_gaps(a, size).iter().any(|&g| critical(g)) {
            return None;
        }
        for b in &shapes[i + 1..] {
            if critical(shape_gap(a, b)) {
                return None;
            }
        }
    }
    let world = actgraph_scene::WorldGeometry::new(&scene, &Default::default());
    let set = world.initial();
    for p in [start, goal] {
        if set.clearance(&Point::new(p[0], p[1]), r + 1.0) < r + 0.05 {
            return None;
        }
    }
    Some(room)
}

/// The planner is within 1 % of the reference on 24 seeded random rooms
/// with up to 10 obstacles; prints the worst excess.
#[test]
fn planner_within_one_percent_on_random_rooms() {
    let mut rng = Rng(20_240_601);
    let (mut rooms, mut attempts, mut infeasible) = (0, 0, 0);
    let mut worst = (f64::NEG_INFINITY, String::new());
    let mut total = 0.0;
    while rooms < 24 {
        attempts += 1;
        assert!(attempts < 2000, "too few acceptable random rooms");
        let Some(room) = random_room(&mut rng) else { continue };
        rooms += 1;
        let mut scene = room.scene();
        scene.name = format!("random room {rooms} (seed attempt {attempts})");
        match compare(&scene).unwrap_or_else(|e| panic!("{e}\n{}", room.json())) {
            (Some(c), Some(r)) => {
                let excess = c / r - 1.0;
                total += excess;
                if excess > worst.0 {
                    worst = (excess, format!("{}: planner {c:.4} m, exact {r:.4} m", scene.name));
                }
            }
            _ => infeasible += 1,
        }
    }
    let feasible = rooms - infeasible;
    println!(
        "exact reference, {rooms} random rooms ({infeasible} infeasible for both): worst excess {:+.3} % ({}), mean {:+.3} %",
        100.0 * worst.0,
        worst.1,
        100.0 * total / feasible.max(1) as f64
    );
    assert!(feasible >= 12, "only {feasible} of the random rooms are solvable: the generator is too crowded");
}
