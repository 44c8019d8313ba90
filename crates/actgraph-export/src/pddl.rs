//! Chapter 3 (WDAG) knowledge and a scene as a PDDL domain and problem
//! (STRIPS with typing, so the lightest classical planners read it).
//!
//! The symbolic side is a direct translation of the knowledge:
//!
//! * one type per label (`bottle`, `table`, `manipulator`, ...), one
//!   object per scene object, the robot and each subsystem;
//! * one predicate per relation (`on`, `held`, `free`, given ones), over
//!   two objects (`free` is the self-relation `(free m m)`, as in the
//!   knowledge), and `present` / `gone` (deleted), `at-robot` / `in-env`
//!   (the roles' `at`), `unprotected` (no prohibition protects the object
//!   in `W_0`);
//! * one action per record, parameters the roles with the **target role
//!   first** (so a plan line names the label and then the target); the
//!   precondition is the pattern (every role present, at its `at`,
//!   unprotected), the effect is the knowledge's replacement semantics:
//!   precondition relations the effect does not repeat are deleted, effect
//!   relations the precondition did not have are added, `delete` roles
//!   become `gone`, `effect.at` moves roles between robot and environment.
//!
//! Geometry enters only where the symbolic problem cannot do without it:
//! **regions**. The free space of `W_0` for the robot's footprint (a grid
//! flood fill over the initial obstacle set, keep-out zones included) falls
//! into connected regions; an object some action deletes (a chair pushed, a
//! person asked to step aside) that joins two regions when it is gone is a
//! `(passage ?a ?b ?object)`, crossed by the action `movement` once the
//! object is `gone`. An action needs the robot in a region from which its
//! target is within reach (`(reaches ?target ?region)`: a free cell of the
//! region within the largest appropriate distance of the actions on the
//! target's label from the target's outline), and a goal position is
//! `(robot-in <its region>)`.
//!
//! Named states (`docs/wdag.md`, "Object states") are one predicate per
//! state name, `(state-open ?x)`; a record's `requires_states` and
//! `forbids_states` become one action per allowed state (`open_door`,
//! `open_door-2`, ...: STRIPS has no disjunction), its `effect.states` sets
//! the new state and clears the object's others. An object some state lets
//! the base pass (an open door) is a passage like a deleted one, crossed
//! while it is `(passable ...)`; a goal state is `(state-closed fridge)`.
//!
//! What the translation leaves out, on purpose and documented in
//! `docs/ecosystem.md`: action costs (the lightest planners are unit-cost;
//! actgraph's metres are what the classical planner cannot see), relations
//! `around` / `beside` are static facts of `W_0`, reach is computed in
//! `W_0` (an object placed elsewhere keeps its reach), distinct roles of
//! the same label may bind one object, plugin vetoes and the cascade of a
//! deletion to what the deleted object holds are not encoded, nor is an
//! item's being out of reach inside a closed container (the records'
//! `requires_states` on the container carry that) or a state's own shape
//! other than whether it blocks the base.

use crate::ExportError;
use actgraph_geometry::{Footprint, ObstacleSet, PlacedShape, Point};
use actgraph_knowledge::{ActionKind, Knowledge, KnowledgeKind, Trigger};
use actgraph_scene::Scene;
use actgraph_scene::scene_graph::{Location, ObjectId, Predicate, WorldState};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;

/// The name of the region-to-region movement action (the knowledge's
/// movement record is lowered away, so no action has this label).
pub const MOVEMENT: &str = "movement";

const HELPERS: [&str; 8] =
    ["present", "gone", "at-robot", "in-env", "unprotected", "robot-in", "reaches", "passage"];

/// Settings of the region grid.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionSettings {
    /// Cell size of the flood fill (m).
    pub resolution: f64,
    /// At most this many cells: a larger extent gets coarser cells.
    pub max_cells: usize,
}

impl Default for RegionSettings {
    fn default() -> Self {
        Self { resolution: 0.05, max_cells: 2_000_000 }
    }
}

/// What the PDDL export needs: the scene, its lowered Chapter 3 knowledge,
/// the initial world state and the initial layer's obstacles (keep-out
/// zones included).
#[derive(Debug, Clone, Copy)]
pub struct PddlInput<'a> {
    /// The scene (goal, robot start, footprint).
    pub scene: &'a Scene,
    /// The knowledge (must be Chapter 3).
    pub knowledge: &'a Knowledge,
    /// `W_0`.
    pub initial: &'a WorldState,
    /// The obstacles of layer 0 (what the robot's footprint must avoid).
    pub obstacles: &'a ObstacleSet,
    /// Region grid settings.
    pub regions: &'a RegionSettings,
}

/// The two files and how to read a plan back.
#[derive(Debug, Clone, PartialEq)]
pub struct Pddl {
    /// `domain.pddl`.
    pub domain: String,
    /// `problem.pddl`.
    pub problem: String,
    /// PDDL object name -> scene id (the robot's name, subsystems, objects).
    pub names: BTreeMap<String, String>,
    /// How many regions the free space of `W_0` has (the relevant ones).
    pub regions: usize,
}

/// A PDDL name: lower case, letters, digits, `-` and `_`, starting with a letter.
pub fn pddl_name(s: &str) -> String {
    let mut out: String = s
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c.to_ascii_lowercase() } else { '_' })
        .collect();
    if !out.starts_with(|c: char| c.is_ascii_alphabetic()) {
        out.insert_str(0, "o-");
    }
    out
}

/// Unique names for `items` (a clash after lower-casing gets `-2`, `-3`...).
fn unique_names<'s>(items: impl Iterator<Item = &'s str>, reserved: &[&str]) -> Vec<String> {
    let mut used: BTreeSet<String> = reserved.iter().map(|s| s.to_string()).collect();
    items
        .map(|s| {
            let base = pddl_name(s);
            let mut n = base.clone();
            let mut k = 2;
            while used.contains(&n) {
                n = format!("{base}-{k}");
                k += 1;
            }
            used.insert(n.clone());
            n
        })
        .collect()
}

fn predicate_name(p: &Predicate) -> String {
    let n = pddl_name(p.as_str());
    if HELPERS.contains(&n.as_str()) { format!("rel-{n}") } else { n }
}

/// The free-space regions of `W_0` for the footprint.
struct Regions {
    /// Component of each relevant cell's region, by cell index (`u32::MAX`: blocked).
    comp: Vec<u32>,
    nx: usize,
    ny: usize,
    min: Point,
    res: f64,
}

impl Regions {
    fn compute(obstacles: &ObstacleSet, footprint: &Footprint, s: &RegionSettings) -> Self {
        let ext = obstacles.extent();
        let mut res = s.resolution.max(1e-3);
        while ((ext.width() / res).ceil() * (ext.height() / res).ceil()) as usize > s.max_cells {
            res *= 2.0;
        }
        let (nx, ny) =
            ((ext.width() / res).ceil().max(1.0) as usize, (ext.height() / res).ceil().max(1.0) as usize);
        let min = ext.min;
        let free = free_cells(obstacles, footprint, min, res, nx, ny, None);
        let comp = components(&free, nx, ny);
        Self { comp, nx, ny, min, res }
    }

    fn center(&self, k: usize) -> Point {
        Point::new(
            self.min.x + (k % self.nx) as f64 * self.res + 0.5 * self.res,
            self.min.y + (k / self.nx) as f64 * self.res + 0.5 * self.res,
        )
    }

    fn cell_of(&self, p: &Point) -> Option<usize> {
        let ix = ((p.x - self.min.x) / self.res).floor();
        let iy = ((p.y - self.min.y) / self.res).floor();
        (ix >= 0.0 && iy >= 0.0 && (ix as usize) < self.nx && (iy as usize) < self.ny)
            .then(|| iy as usize * self.nx + ix as usize)
    }

    /// The region of a point: its cell's, or the nearest free cell's within
    /// two cells (a start or goal exactly on a cell border).
    fn region_of(&self, p: &Point) -> Option<u32> {
        let k = self.cell_of(p)?;
        if self.comp[k] != u32::MAX {
            return Some(self.comp[k]);
        }
        let (cx, cy) = ((k % self.nx) as i64, (k / self.nx) as i64);
        let mut best: Option<(f64, u32)> = None;
        for dy in -2..=2 {
            for dx in -2..=2 {
                let (x, y) = (cx + dx, cy + dy);
                if x < 0 || y < 0 || x as usize >= self.nx || y as usize >= self.ny {
                    continue;
                }
                let j = y as usize * self.nx + x as usize;
                if self.comp[j] != u32::MAX {
                    let d = (self.center(j) - p).norm();
                    if best.is_none_or(|(b, _)| d < b) {
                        best = Some((d, self.comp[j]));
                    }
                }
            }
        }
        best.map(|(_, c)| c)
    }
}

/// Cells whose centre the footprint fits at; `window` limits the test to
/// cells in a box (others are false).
fn free_cells(
    obstacles: &ObstacleSet,
    footprint: &Footprint,
    min: Point,
    res: f64,
    nx: usize,
    ny: usize,
    window: Option<(usize, usize, usize, usize)>,
) -> Vec<bool> {
    let mut free = vec![false; nx * ny];
    let (x0, x1, y0, y1) = window.unwrap_or((0, nx, 0, ny));
    for iy in y0..y1 {
        for ix in x0..x1 {
            let p = Point::new(min.x + (ix as f64 + 0.5) * res, min.y + (iy as f64 + 0.5) * res);
            free[iy * nx + ix] = obstacles.footprint_collision(&p, footprint).is_none();
        }
    }
    free
}

/// 4-connected components of the free cells (`u32::MAX` for blocked ones).
fn components(free: &[bool], nx: usize, ny: usize) -> Vec<u32> {
    let mut comp = vec![u32::MAX; free.len()];
    let mut next = 0u32;
    let mut stack = Vec::new();
    for s in 0..free.len() {
        if !free[s] || comp[s] != u32::MAX {
            continue;
        }
        comp[s] = next;
        stack.push(s);
        while let Some(k) = stack.pop() {
            for j in neighbours(k, nx, ny) {
                if free[j] && comp[j] == u32::MAX {
                    comp[j] = next;
                    stack.push(j);
                }
            }
        }
        next += 1;
    }
    comp
}

fn neighbours(k: usize, nx: usize, ny: usize) -> impl Iterator<Item = usize> {
    let (x, y) = (k % nx, k / nx);
    [
        (x > 0).then(|| k - 1),
        (x + 1 < nx).then(|| k + 1),
        (y > 0).then(|| k - nx),
        (y + 1 < ny).then(|| k + nx),
    ]
    .into_iter()
    .flatten()
}

/// The regions an object's removal joins: cells freed by removing it,
/// grouped into connected clusters, each joining the regions it touches.
fn passages_of(
    r: &Regions,
    obstacles: &ObstacleSet,
    footprint: &Footprint,
    id: &str,
    shape: &PlacedShape,
) -> BTreeSet<(u32, u32)> {
    let without = obstacles.without(&[id]);
    let bb = shape.aabb().inflated(footprint.radius() + 2.0 * r.res);
    let clamp = |v: f64, n: usize| (v.max(0.0) as usize).min(n);
    let window = (
        clamp(((bb.min.x - r.min.x) / r.res).floor(), r.nx),
        clamp(((bb.max.x - r.min.x) / r.res).ceil(), r.nx),
        clamp(((bb.min.y - r.min.y) / r.res).floor(), r.ny),
        clamp(((bb.max.y - r.min.y) / r.res).ceil(), r.ny),
    );
    let freed: Vec<bool> = free_cells(&without, footprint, r.min, r.res, r.nx, r.ny, Some(window))
        .into_iter()
        .zip(&r.comp)
        .map(|(f, &c)| f && c == u32::MAX)
        .collect();
    let clusters = components(&freed, r.nx, r.ny);
    let mut touched: BTreeMap<u32, BTreeSet<u32>> = BTreeMap::new();
    for (k, &c) in clusters.iter().enumerate() {
        if c == u32::MAX {
            continue;
        }
        for j in neighbours(k, r.nx, r.ny) {
            if r.comp[j] != u32::MAX {
                touched.entry(c).or_default().insert(r.comp[j]);
            }
        }
    }
    let mut out = BTreeSet::new();
    for set in touched.values() {
        for &a in set {
            for &b in set {
                if a != b {
                    out.insert((a, b));
                }
            }
        }
    }
    out
}

/// The regions with a free cell within `reach` of the shape's outline.
fn reached_regions(r: &Regions, shape: &PlacedShape, reach: f64) -> BTreeSet<u32> {
    let bb = shape.aabb().inflated(reach + r.res);
    let mut out = BTreeSet::new();
    let (x0, x1) = (
        ((bb.min.x - r.min.x) / r.res).floor().max(0.0) as usize,
        (((bb.max.x - r.min.x) / r.res).ceil().max(0.0) as usize).min(r.nx),
    );
    let (y0, y1) = (
        ((bb.min.y - r.min.y) / r.res).floor().max(0.0) as usize,
        (((bb.max.y - r.min.y) / r.res).ceil().max(0.0) as usize).min(r.ny),
    );
    for iy in y0..y1 {
        for ix in x0..x1 {
            let k = iy * r.nx + ix;
            if r.comp[k] != u32::MAX && shape.distance_to_point(&r.center(k)) <= reach + 0.5 * r.res {
                out.insert(r.comp[k]);
            }
        }
    }
    out
}

/// Writes the domain and the problem.
pub fn pddl(input: &PddlInput<'_>) -> Result<Pddl, ExportError> {
    let PddlInput { scene, knowledge, initial: w0, obstacles, regions: settings } = *input;
    if knowledge.kind != KnowledgeKind::Relational {
        return Err(ExportError::bad(
            "knowledge",
            "the PDDL export needs Chapter 3 (WDAG) knowledge: Chapter 2 knowledge has no relations to plan over",
        ));
    }
    let goal = &scene.task.goal;
    if goal.is_empty() {
        return Err(ExportError::bad(
            "task.goal",
            "the PDDL problem needs a goal position, goal relations or goal states",
        ));
    }
    let model = w0.model();
    let records: Vec<(&actgraph_knowledge::Action, &actgraph_knowledge::wdag::WdagAction)> = knowledge
        .actions
        .iter()
        .filter_map(|a| match &a.trigger {
            Trigger::Pattern(w) => Some((a, w.as_ref())),
            Trigger::Affordance { .. } => None,
        })
        .collect();

    // names: types (labels), objects, action labels
    let mut labels: BTreeSet<&str> = model.ids().map(|id| model.label(id)).collect();
    for (_, w) in &records {
        labels.extend(w.roles.iter().map(|r| r.label.as_str()));
    }
    let labels: Vec<&str> = labels.into_iter().collect();
    let type_names = unique_names(labels.iter().copied(), &["object", "region", "thing"]);
    let type_of: BTreeMap<&str, &str> =
        labels.iter().copied().zip(type_names.iter().map(String::as_str)).collect();
    let ids: Vec<ObjectId> = model.ids().collect();
    let object_names = unique_names(ids.iter().map(|&id| model.name(id)), &[]);
    let name_of = |id: ObjectId| object_names[ids.iter().position(|&i| i == id).expect("model id")].as_str();
    let action_names = unique_names(records.iter().map(|(a, _)| a.label.as_str()), &[MOVEMENT]);

    // predicates: every relation of the knowledge, W_0 and the goal
    let mut predicates: BTreeSet<String> =
        w0.relations().iter().map(|t| predicate_name(&t.predicate)).collect();
    for (_, w) in &records {
        predicates.extend(w.precondition.relations().iter().map(|r| predicate_name(&r.predicate)));
        if let Some(e) = &w.effect {
            predicates.extend(e.pattern.relations.iter().map(|r| predicate_name(&r.predicate)));
        }
    }
    predicates.extend(goal.relations.iter().map(|r| predicate_name(&Predicate::parse(&r.predicate))));

    // named states: one predicate per state name any object declares
    let mut declared_of_label: BTreeMap<&str, BTreeSet<&str>> = BTreeMap::new();
    for &id in &model.ids().collect::<Vec<_>>() {
        let o = model.object(id);
        declared_of_label
            .entry(o.label.as_str())
            .or_default()
            .extend(o.states.iter().map(|d| d.name.as_str()));
    }
    let state_names: BTreeSet<&str> = declared_of_label.values().flatten().copied().collect();
    // labels some state lets the base pass: their objects are passages when passable
    let passable_labels: BTreeSet<&str> = model
        .ids()
        .map(|id| model.object(id))
        .filter(|o| o.states.iter().any(|d| !d.obstacle))
        .map(|o| o.label.as_str())
        .collect();

    // the regions, passages and reach
    let footprint = &scene.robot.footprint;
    let regions = Regions::compute(obstacles, footprint, settings);
    let start = scene.robot.pose.position();
    let start_region = regions.region_of(&start).ok_or_else(|| {
        ExportError::bad("robot.pose", "the footprint fits nowhere near the start on the region grid")
    })?;
    let goal_region = match goal.position {
        None => None,
        Some(p) => Some(regions.region_of(&p).ok_or_else(|| {
            ExportError::bad(
                "task.goal.position",
                "the footprint fits nowhere near the goal on the region grid",
            )
        })?),
    };
    let deleted_labels: BTreeSet<&str> = records
        .iter()
        .filter_map(|(_, w)| w.effect.as_ref().map(|e| (w, e)))
        .flat_map(|(w, e)| e.pattern.delete.iter().map(|&i| w.roles[i].label.as_str()))
        .collect();
    let obstacle_names: BTreeSet<&str> = obstacles.obstacles().map(|o| o.name.as_str()).collect();
    let mut passages: BTreeSet<(u32, u32, ObjectId)> = BTreeSet::new();
    for &id in &ids {
        let name = model.name(id);
        let opens = deleted_labels.contains(model.label(id)) || passable_labels.contains(model.label(id));
        if !w0.is_present(id) || !opens || !obstacle_names.contains(name) {
            continue;
        }
        if let Some(shape) = w0.placed_shape(id) {
            for (a, b) in passages_of(&regions, obstacles, footprint, name, &shape) {
                passages.insert((a, b, id));
            }
        }
    }
    let mut reach_of_label: BTreeMap<&str, f64> = BTreeMap::new();
    for (a, w) in records.iter().filter(|(a, _)| a.kind == ActionKind::Action) {
        if let Some(t) = w.target {
            let d = reach_of_label.entry(w.roles[t].label.as_str()).or_insert(0.0);
            *d = d.max(a.appropriate_distance);
        }
    }
    let mut reaches: BTreeSet<(ObjectId, u32)> = BTreeSet::new();
    for &id in &ids {
        let Some(&d) = reach_of_label.get(model.label(id)) else { continue };
        if let Some(shape) = w0.placed_shape(id) {
            reaches.extend(reached_regions(&regions, &shape, d).into_iter().map(|r| (id, r)));
        }
    }
    // number the relevant regions: the start's first, then in order of appearance
    let mut region_ids: BTreeMap<u32, usize> = BTreeMap::new();
    let mut number = |c: u32| {
        let n = region_ids.len();
        *region_ids.entry(c).or_insert(n)
    };
    number(start_region);
    if let Some(g) = goal_region {
        number(g);
    }
    for &(a, b, _) in &passages {
        number(a);
        number(b);
    }
    for &(_, r) in &reaches {
        number(r);
    }
    let region = |c: u32| format!("region{}", region_ids[&c]);

    // protected objects: the targets of every prohibition's matches in W_0
    let mut protected: BTreeSet<ObjectId> = BTreeSet::new();
    for (_, w) in records.iter().filter(|(a, _)| a.kind == ActionKind::Prohibition) {
        if let Some(t) = w.target {
            protected.extend(w.matches(w0).iter().map(|b| b.get(t)));
        }
    }

    // ---- domain
    let mut d = String::new();
    let _ =
        writeln!(d, "; actgraph: the symbolic side of {} (Chapter 3 knowledge)", knowledge.file.display());
    let _ = writeln!(
        d,
        "; for the scene {}; regions and reach come from the scene's geometry in W_0",
        scene.name
    );
    let _ = writeln!(d, "(define (domain {})", pddl_name(&format!("actgraph-{}", scene.name)));
    let _ = writeln!(d, "  (:requirements :strips :typing)");
    let _ = writeln!(d, "  (:types region thing - object\n    {} - thing)", type_names.join(" "));
    let _ = writeln!(d, "  (:predicates");
    for p in &predicates {
        let _ = writeln!(d, "    ({p} ?a - thing ?b - thing)");
    }
    let _ =
        writeln!(d, "    (present ?x - thing) (gone ?x - thing) (at-robot ?x - thing) (in-env ?x - thing)");
    let _ =
        writeln!(d, "    (unprotected ?x - thing) (robot-in ?r - region) (reaches ?x - thing ?r - region)");
    for st in &state_names {
        let _ = writeln!(d, "    ({} ?x - thing)", state_predicate(st));
    }
    let _ = writeln!(d, "    (passable ?x - thing) (passage ?from - region ?to - region ?via - thing))");
    let _ = writeln!(d, "  (:action {MOVEMENT}");
    let _ = writeln!(d, "    :parameters (?from - region ?to - region ?via - thing)");
    let _ = writeln!(d, "    :precondition (and (robot-in ?from) (passage ?from ?to ?via) (passable ?via))");
    let _ = writeln!(d, "    :effect (and (robot-in ?to) (not (robot-in ?from))))");
    for ((a, w), name) in records.iter().zip(&action_names) {
        if a.kind != ActionKind::Action {
            continue;
        }
        let Some(target) = w.target else { continue };
        for (variant, states) in state_variants(w, &declared_of_label).into_iter().enumerate() {
            let name = if variant == 0 { name.clone() } else { format!("{name}-{}", variant + 1) };
            let vocabulary = Vocabulary { type_of: &type_of, declared: &declared_of_label, model };
            write_action(&mut d, (a, w), &name, target, &states, &vocabulary);
        }
    }
    let _ = writeln!(d, ")");

    // ---- problem
    let mut p = String::new();
    let _ = writeln!(p, "; actgraph: {} (scene {})", scene.source.display(), scene.name);
    let _ = writeln!(p, "; objects (PDDL name = scene id):");
    let mut names = BTreeMap::new();
    for &id in &ids {
        let _ = writeln!(p, ";   {} = {}", name_of(id), model.name(id));
        names.insert(name_of(id).to_string(), model.name(id).to_string());
    }
    let _ = writeln!(p, "(define (problem {})", pddl_name(&scene.name));
    let _ = writeln!(p, "  (:domain {})", pddl_name(&format!("actgraph-{}", scene.name)));
    let _ = writeln!(p, "  (:objects");
    let mut region_list: Vec<(usize, u32)> = region_ids.iter().map(|(&c, &n)| (n, c)).collect();
    region_list.sort_unstable();
    let rnames: Vec<String> = region_list.iter().map(|&(_, c)| region(c)).collect();
    let _ = writeln!(p, "    {} - region", rnames.join(" "));
    for &id in &ids {
        let _ = writeln!(p, "    {} - {}", name_of(id), type_of[model.label(id)]);
    }
    let _ = writeln!(p, "  )");
    let _ = writeln!(p, "  (:init");
    let _ = writeln!(p, "    (robot-in {})", region(start_region));
    for &id in &ids {
        let n = name_of(id);
        if w0.is_present(id) {
            let _ = write!(p, "    (present {n})");
        } else {
            let _ = write!(p, "    (gone {n})");
        }
        match w0.location(id) {
            Location::Robot => {
                let _ = write!(p, " (at-robot {n})");
            }
            Location::Environment => {
                let _ = write!(p, " (in-env {n})");
            }
        }
        if !protected.contains(&id) {
            let _ = write!(p, " (unprotected {n})");
        }
        if let Some(st) = w0.state_name(id) {
            let _ = write!(p, " ({} {n})", state_predicate(st));
        }
        if !w0.is_present(id) || (w0.state_name(id).is_some() && !w0.blocks_in_state(id)) {
            let _ = write!(p, " (passable {n})");
        }
        let _ = writeln!(p);
    }
    for t in w0.relations() {
        let _ = writeln!(
            p,
            "    ({} {} {})",
            predicate_name(&t.predicate),
            name_of(t.subject),
            name_of(t.object)
        );
    }
    for &(id, r) in &reaches {
        let _ = writeln!(p, "    (reaches {} {})", name_of(id), region(r));
    }
    for &(a, b, id) in &passages {
        let _ = writeln!(p, "    (passage {} {} {})", region(a), region(b), name_of(id));
    }
    let _ = writeln!(p, "  )");
    let mut goals = Vec::new();
    for (i, r) in goal.relations.iter().enumerate() {
        let obj = |s: &str, k: &str| {
            model.find(s).map(name_of).ok_or_else(|| {
                ExportError::bad(format!("task.goal.relations[{i}][{k}]"), format!("unknown object '{s}'"))
            })
        };
        goals.push(format!(
            "({} {} {})",
            predicate_name(&Predicate::parse(&r.predicate)),
            obj(&r.subject, "0")?,
            obj(&r.object, "2")?
        ));
    }
    for g in &goal.states {
        let id = model.find(&g.object).ok_or_else(|| {
            ExportError::bad(
                format!("task.goal.states.{}", g.object),
                format!("unknown object '{}'", g.object),
            )
        })?;
        goals.push(format!("({} {})", state_predicate(&g.state), name_of(id)));
    }
    if let Some(g) = goal_region {
        goals.push(format!("(robot-in {})", region(g)));
    }
    let _ = writeln!(p, "  (:goal (and {}))", goals.join(" "));
    let _ = writeln!(p, ")");
    Ok(Pddl { domain: d, problem: p, names, regions: region_ids.len() })
}

/// The state each role must be in, one choice per variant: a role whose
/// record allows several states (or forbids some) gets one action per
/// allowed state, as STRIPS has no disjunction. An empty map: no state
/// condition.
fn state_variants(
    w: &actgraph_knowledge::wdag::WdagAction,
    declared: &BTreeMap<&str, BTreeSet<&str>>,
) -> Vec<BTreeMap<usize, String>> {
    let mut out: Vec<BTreeMap<usize, String>> = vec![BTreeMap::new()];
    for (i, spec) in w.precondition.roles().iter().enumerate() {
        let rule = &spec.states;
        if rule.any_of.is_empty() && rule.none_of.is_empty() {
            continue;
        }
        // the states named (or, when the rule names none, those declared) that the rule admits
        let candidates: Vec<&str> = if rule.any_of.is_empty() {
            declared.get(spec.label.as_str()).into_iter().flatten().copied().collect()
        } else {
            rule.any_of.iter().map(String::as_str).collect()
        };
        let allowed: Vec<String> =
            candidates.into_iter().filter(|s| rule.admits_state_name(Some(s))).map(str::to_string).collect();
        out = out
            .into_iter()
            .flat_map(|m| {
                allowed.iter().map(move |st| {
                    let mut m = m.clone();
                    m.insert(i, st.clone());
                    m
                })
            })
            .collect();
    }
    out
}

/// The predicate of a named state, `(state-open ?x)`.
fn state_predicate(name: &str) -> String {
    format!("state-{}", pddl_name(name))
}

/// What the domain's actions are written in beside their records: the
/// type of each label, the states each label's objects declare, and the
/// objects themselves.
struct Vocabulary<'v> {
    type_of: &'v BTreeMap<&'v str, &'v str>,
    declared: &'v BTreeMap<&'v str, BTreeSet<&'v str>>,
    model: &'v actgraph_scene::scene_graph::WorldModel,
}

impl Vocabulary<'_> {
    /// Whether the state lets the base pass an object of the label.
    fn passable(&self, label: &str, state: &str) -> bool {
        self.model
            .with_label(label)
            .iter()
            .any(|&id| self.model.object(id).declared_state(state).is_some_and(|d| !d.obstacle))
    }
}

/// One action of the domain: a record with one choice of the states its roles must be in.
fn write_action(
    d: &mut String,
    (a, w): (&actgraph_knowledge::Action, &actgraph_knowledge::wdag::WdagAction),
    name: &str,
    target: usize,
    states: &BTreeMap<usize, String>,
    vocabulary: &Vocabulary<'_>,
) {
    let Vocabulary { type_of, declared, .. } = vocabulary;
    let order: Vec<usize> =
        std::iter::once(target).chain((0..w.roles.len()).filter(|&i| i != target)).collect();
    let var = |i: usize| format!("?{}", pddl_name(&w.roles[i].name));
    let params: Vec<String> =
        order.iter().map(|&i| format!("{} - {}", var(i), type_of[w.roles[i].label.as_str()])).collect();
    let mut pre = Vec::new();
    for &i in &order {
        pre.push(format!("(present {})", var(i)));
        pre.push(format!("(unprotected {})", var(i)));
        match w.roles[i].at {
            Some(Location::Robot) => pre.push(format!("(at-robot {})", var(i))),
            Some(Location::Environment) => pre.push(format!("(in-env {})", var(i))),
            None => {}
        }
    }
    let rel = |r: &actgraph_scene::scene_graph::PatternRelation| {
        format!("({} {} {})", predicate_name(&r.predicate), var(r.subject), var(r.object))
    };
    let before: Vec<String> = w.precondition.relations().iter().map(rel).collect();
    pre.extend(before.iter().cloned());
    for (&i, st) in states {
        pre.push(format!("({} {})", state_predicate(st), var(i)));
    }
    pre.push("(robot-in ?r)".into());
    pre.push(format!("(reaches {} ?r)", var(target)));
    let mut eff = Vec::new();
    if let Some(e) = &w.effect {
        // a gripper's `free` follows `held`, as in the world state: it goes
        // when the effect makes the gripper hold something, it comes back
        // when the effect takes a held object from it
        let free = |r: &&actgraph_scene::scene_graph::PatternRelation| {
            r.predicate == Predicate::Free && r.subject == r.object
        };
        let after_rel: Vec<_> = e.pattern.relations.iter().filter(|r| !free(r)).collect();
        let before_rel: Vec<_> =
            w.precondition.relations().iter().filter(|r| !r.predicate.is_geometric() && !free(r)).collect();
        let after: Vec<String> = after_rel.iter().map(|r| rel(r)).collect();
        let symbolic: Vec<String> = before_rel.iter().map(|r| rel(r)).collect();
        eff.extend(after.iter().filter(|t| !symbolic.contains(t)).cloned());
        eff.extend(symbolic.iter().filter(|t| !after.contains(t)).map(|t| format!("(not {t})")));
        for r in &after_rel {
            if r.predicate == Predicate::Held && !before_rel.contains(r) {
                eff.push(format!("(not (free {0} {0}))", var(r.object)));
            }
        }
        for r in &before_rel {
            if r.predicate == Predicate::Held && !after_rel.contains(r) {
                eff.push(format!("(free {0} {0})", var(r.object)));
            }
        }
        for (i, st) in &e.pattern.states {
            eff.push(format!("({} {})", state_predicate(st), var(*i)));
            for other in declared.get(w.roles[*i].label.as_str()).into_iter().flatten().filter(|o| *o != st) {
                eff.push(format!("(not ({} {}))", state_predicate(other), var(*i)));
            }
            if vocabulary.passable(w.roles[*i].label.as_str(), st) {
                eff.push(format!("(passable {})", var(*i)));
            } else {
                eff.push(format!("(not (passable {}))", var(*i)));
            }
        }
        for &i in &e.pattern.delete {
            eff.push(format!("(passable {})", var(i)));
            eff.push(format!("(gone {})", var(i)));
            eff.push(format!("(not (present {}))", var(i)));
        }
        for &(i, at) in &e.at {
            let (yes, no) = match at {
                Location::Robot => ("at-robot", "in-env"),
                Location::Environment => ("in-env", "at-robot"),
            };
            eff.push(format!("({yes} {})", var(i)));
            eff.push(format!("(not ({no} {}))", var(i)));
        }
    }
    let _ = writeln!(d, "  ; {}: {}", a.label, a.description);
    let _ = writeln!(d, "  (:action {name}");
    let _ = writeln!(d, "    :parameters ({} ?r - region)", params.join(" "));
    let _ = writeln!(d, "    :precondition (and {})", pre.join(" "));
    if eff.is_empty() {
        let _ = writeln!(d, "    :effect (and))");
    } else {
        let _ = writeln!(d, "    :effect (and {}))", eff.join(" "));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_pddl_identifiers_and_unique() {
        assert_eq!(pddl_name("tableA"), "tablea");
        assert_eq!(pddl_name("1st box"), "o-1st_box");
        let n = unique_names(["tableA", "tablea", "movement"].into_iter(), &["movement"]);
        assert_eq!(n, ["tablea", "tablea-2", "movement-2"]);
        assert_eq!(predicate_name(&Predicate::parse("present")), "rel-present");
        assert_eq!(predicate_name(&Predicate::On), "on");
    }

    #[test]
    fn a_wall_with_a_gap_splits_the_free_space_and_the_plug_joins_it() {
        use actgraph_geometry::{Aabb, Obstacle, ObstacleKind};
        // a 6 x 2.6 room, a wall at x = 2 up to y = 1.9, a disc plugging the gap
        let wall = PlacedShape::Polygon {
            vertices: vec![
                Point::new(2.0, 0.0),
                Point::new(2.1, 0.0),
                Point::new(2.1, 1.9),
                Point::new(2.0, 1.9),
            ],
        };
        let plug = PlacedShape::Circle { center: Point::new(2.05, 2.25), radius: 0.25 };
        let set = ObstacleSet::new(
            vec![
                Obstacle::new("obstacles[0]", ObstacleKind::Polygon, wall),
                Obstacle::new("chair1", ObstacleKind::Object, plug.clone()),
            ],
            Some(Aabb::new(Point::new(0.0, 0.0), Point::new(6.0, 2.6))),
            None,
            0.0,
        );
        let fp = Footprint::circle(0.22).expect("a footprint");
        let r = Regions::compute(&set, &fp, &RegionSettings::default());
        let (left, right) =
            (r.region_of(&Point::new(0.8, 1.0)).unwrap(), r.region_of(&Point::new(5.0, 1.0)).unwrap());
        assert_ne!(left, right, "the plug closes the gap");
        let p = passages_of(&r, &set, &fp, "chair1", &plug);
        assert!(p.contains(&(left, right)) && p.contains(&(right, left)), "{p:?}");
        let reached = reached_regions(&r, &plug, 0.7);
        assert!(reached.contains(&left) && reached.contains(&right), "the plug is reached from both sides");
    }
}
