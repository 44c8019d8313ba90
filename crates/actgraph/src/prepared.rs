//! Prepared maps: the movement graph of a map built **once**, then each
//! query links its own start and goal, applies its object changes as local
//! patches of the graph, and searches (issue 14, item 1).
//!
//! A fresh movement-only `plan` is a prepared map plus one query of the
//! scene's own start and goal ([`crate::Session::plan`] goes through here),
//! so a query without changes gives exactly the fresh plan of the same
//! scene with that start and goal: the same nodes in the same order, the
//! same edges, the same search.
//!
//! What is supported, and what is refused (never answered differently):
//!
//! * scenes without knowledge, and any scene under `--method geometric`
//!   (the graph is the movement graph alone); knowledge scenes under the
//!   other methods are refused, because their layers depend on the start;
//! * scenes with bounds or a map; a scene with neither has virtual bounds
//!   around its obstacles, start and goal, so a query whose start, goal or
//!   changes would move those bounds is refused;
//! * changes: objects added, removed or moved. Their graph is the prepared
//!   one patched locally (`patch_movement_graph_change`, as for posterior
//!   layers), or built anew when the change covers more than
//!   `patch_max_fraction` of the map. Such a plan is valid (every edge
//!   swept free) but its graph is not the fresh build's of the changed
//!   scene, so its cost may differ a little (`docs/performance.md`).
//!
//! What a query costs:
//!
//! * **without changes** nothing of the map is computed again: the start
//!   and goal are linked to the prepared graph (their nearest nodes from
//!   the prepared [`NearestNodes`] index, the sweep tests of those links)
//!   and the graph is searched on the prepared [`PreparedGraph`]: its CSR
//!   search rows and node buckets are built once, and each query extends
//!   them by its two nodes and their links (the same rows in the same
//!   order as a build from scratch, so the same plan). The graph the
//!   query returns ([`Built::graph`], owned by its [`Planned`]) is the
//!   prepared one with the two nodes and their links appended, so its node
//!   and edge arrays are copied: `Built::graph` is a plain, owned
//!   [`ActionGraph`] that the reports, figures and the Python package read,
//!   and sharing its arrays would change that type. The copy is a memory
//!   copy (the `movement` labels are borrowed, not allocated), with room
//!   reserved for the links; the one-shot plan ([`crate::Session::plan`])
//!   moves the graph instead of copying it, and builds no planning
//!   structures to keep. The query's obstacle set is a copy of the
//!   prepared one whose map (the grid and its exact distance transform) is
//!   shared behind an `Arc`;
//! * **with changes** the prepared graph is patched in a window around the
//!   changed objects: the sampling, Voronoi diagram, clearance and sweep
//!   tests and the Delaunay stitching all run on the window (and the nodes
//!   near it), so their work follows the size of the change, not of the map
//!   (`movement/patch.rs`); copying the graph's arrays stays linear, at
//!   memory speed.
//!
//! **The HRI obstacle potential is not prepared, because no query reads
//! it.** The issue asks to prepare "the static part of the HRI obstacle
//! potential" with the graph. That potential (`actgraph_hri::ObstaclePotential`,
//! eq. 4.5) is evaluated in two places only: by the `field` and `approach`
//! commands (`HriSetup::obstacle_potential`, on the HRI grid of a scene with
//! people), and by the builder when it places the execution positions of
//! actions that have an action model (`actgraph_hri::action_field`, on a
//! grid around the target people). A prepared map answers movement-only
//! graphs (a scene without knowledge, or `--method geometric`, which
//! places no actions), so none of its queries places an action or
//! evaluates a field, and a potential prepared here would be computed and
//! never read. The part of it that depends on the map alone, the map's
//! exact distance transform (`GridClearance`), is already built once with
//! the prepared map and shared by every query's obstacle set. Should
//! prepared maps one day answer knowledge scenes with action models, the
//! potential of the prepared obstacles over each action's field grid is
//! what to cache, keyed by that grid, with the changed objects' terms
//! applied on top.

use crate::saved::{decode_saved, map_hash};
use crate::session::{Built, Error, Planned, plan_built};
use actgraph_builder::movement::{NearestNodes, patch_movement_graph_change};
use actgraph_builder::{
    ActionGraph, MovementGraph, MovementSettings, build_movement_graph, geometric_base, link_geometric_near,
};
use actgraph_geometry::{Aabb, Footprint, Obstacle, ObstacleKind, ObstacleSet, Point, Pose2, Shape};
use actgraph_planner::{PlanSettings, PreparedGraph};
use actgraph_scene::limits::exceeded_message;
use actgraph_scene::{Scene, SceneError, WorldGeometry, WorldGeometrySettings};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// One change of the world for one query, relative to the prepared scene.
#[derive(Debug, Clone, PartialEq)]
pub enum Change {
    /// An object appears (a person steps into a corridor, a chair is put
    /// down): an obstacle for the base. Its id must be new.
    Add {
        /// A new object id.
        id: String,
        /// Free text (`person`, `chair`); not used by the movement graph.
        label: String,
        /// Where it stands.
        pose: Pose2,
        /// Its shape in its own frame.
        shape: Shape,
    },
    /// A scene object is gone.
    Remove {
        /// The id of a scene object.
        id: String,
    },
    /// A scene object stands somewhere else (same shape).
    Move {
        /// The id of a scene object.
        id: String,
        /// Its new pose.
        pose: Pose2,
    },
}

impl Change {
    /// The object the change is about.
    pub fn id(&self) -> &str {
        match self {
            Change::Add { id, .. } | Change::Remove { id } | Change::Move { id, .. } => id,
        }
    }
}

/// A map prepared for many queries: the query-independent movement graph
/// of a scene, built once ([`crate::Planner::prepare`]).
#[derive(Debug, Clone)]
pub struct PreparedMap {
    pub(crate) scene: Scene,
    pub(crate) world: WorldGeometry,
    pub(crate) movement: MovementGraph,
    base: ActionGraph,
    /// What queries without changes reuse (None for the one-shot plan,
    /// which builds its planning structures once for its one query).
    queries: Option<QueryIndex>,
    pub(crate) settings: MovementSettings,
    planning: PlanSettings,
    pub(crate) geometry: WorldGeometrySettings,
    max_graph_nodes: usize,
    prepare_time: Duration,
}

/// The structures of a prepared graph that every query without changes
/// extends by its own start and goal.
#[derive(Debug, Clone)]
struct QueryIndex {
    /// The search graph and node buckets of the prepared graph.
    planning: PreparedGraph,
    /// An index of the movement graph's nodes, for linking.
    nearest: NearestNodes,
}

impl QueryIndex {
    fn new(base: &ActionGraph, movement: &MovementGraph) -> Self {
        Self { planning: PreparedGraph::new(base), nearest: NearestNodes::new(&movement.points) }
    }
}

/// What a [`PreparedMap`] is made for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Use {
    /// Many queries: the planning structures of the graph are prepared too.
    Queries,
    /// The one query of a one-shot plan ([`PreparedMap::into_graph`]).
    OneShot,
}

/// The settings a prepared map keeps.
pub(crate) struct PrepareSettings<'a> {
    pub(crate) movement: &'a MovementSettings,
    pub(crate) planning: &'a PlanSettings,
    pub(crate) geometry: &'a WorldGeometrySettings,
    pub(crate) max_graph_nodes: usize,
}

impl PreparedMap {
    /// Builds the movement graph of `scene`'s initial world (the caller
    /// has checked that the scene is movement-only).
    pub(crate) fn build(scene: Scene, settings: &PrepareSettings<'_>, use_: Use) -> Self {
        let t0 = Instant::now();
        let world = WorldGeometry::new(&scene, settings.geometry);
        let mg = build_movement_graph(world.initial(), &scene.robot.footprint, settings.movement);
        Self::assemble(scene, world, mg, settings, use_, t0)
    }

    /// The prepared map of `scene` with the movement graph saved in `bytes`
    /// (read from `file`) instead of a build: the world geometry is made,
    /// the file checked against its hash ([`PreparedMap::with_saved`]'s
    /// checks) and the graph taken as saved.
    pub(crate) fn load(
        scene: Scene,
        settings: &PrepareSettings<'_>,
        bytes: &[u8],
        file: &std::path::Path,
    ) -> Result<Self, Error> {
        let t0 = Instant::now();
        let world = WorldGeometry::new(&scene, settings.geometry);
        let hash = map_hash(world.initial(), &scene.robot.footprint, settings.movement);
        let mg = decode_saved(bytes, file, &hash, &scene.source)?;
        Ok(Self::assemble(scene, world, mg, settings, Use::Queries, t0))
    }

    /// The prepared map of a world and its movement graph.
    fn assemble(
        scene: Scene,
        world: WorldGeometry,
        movement: MovementGraph,
        settings: &PrepareSettings<'_>,
        use_: Use,
        t0: Instant,
    ) -> Self {
        let base = geometric_base(&movement);
        let queries = (use_ == Use::Queries).then(|| QueryIndex::new(&base, &movement));
        Self {
            scene,
            world,
            movement,
            base,
            queries,
            settings: settings.movement.clone(),
            planning: settings.planning.clone(),
            geometry: *settings.geometry,
            max_graph_nodes: settings.max_graph_nodes,
            prepare_time: t0.elapsed(),
        }
    }

    /// The same map with another movement graph of `world.initial()` (a
    /// loaded one); the preparation time becomes the time of this swap.
    pub(crate) fn with_movement(self, movement: MovementGraph) -> Self {
        let t0 = Instant::now();
        let base = geometric_base(&movement);
        let queries = self.queries.is_some().then(|| QueryIndex::new(&base, &movement));
        Self { movement, base, queries, prepare_time: t0.elapsed(), ..self }
    }

    /// The scene it was prepared from (its own start and goal are one query).
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The query-independent movement graph.
    pub fn movement_graph(&self) -> &MovementGraph {
        &self.movement
    }

    /// How long preparing took (building or loading the movement graph).
    pub fn prepare_time(&self) -> Duration {
        self.prepare_time
    }

    /// Plans one query: the robot at `start`, to `goal`, in the prepared
    /// world with `changes` applied. Bad queries (a start or goal that is
    /// not free, an unknown object, a change the prepared map cannot answer
    /// as a fresh plan would) are [`Error::BadInput`] naming the field
    /// (`query.start`, `query.changes[1].id`, ...). `Planned::built.build_time`
    /// is this query's linking and patching time, not the preparation's.
    pub fn plan(&self, start: Pose2, goal: Point, changes: &[Change]) -> Result<Planned, Error> {
        self.plan_query(start, Some(goal), changes)
    }

    /// [`PreparedMap::plan`] with an optional goal position.
    pub(crate) fn plan_query(
        &self,
        start: Pose2,
        goal: Option<Point>,
        changes: &[Change],
    ) -> Result<Planned, Error> {
        let built = self.graph(start, goal, changes, true)?;
        let prepared = self.index_for(changes).map(|q| &q.planning);
        Ok(plan_built(built, &self.scene, &self.planning, prepared))
    }

    /// The linked (and patched) graph of one query, unplanned. `check`:
    /// check the start and goal as a scene load does (a session's scene
    /// was checked when it was loaded).
    pub(crate) fn graph(
        &self,
        start: Pose2,
        goal: Option<Point>,
        changes: &[Change],
        check: bool,
    ) -> Result<Built, Error> {
        self.graph_from(None, start, goal, changes, check)
    }

    /// The one-shot plan's graph ([`crate::Session::build`]): the map is
    /// consumed, so its prepared graph is moved into the query's, not copied.
    pub(crate) fn into_graph(mut self, start: Pose2, goal: Option<Point>) -> Result<Built, Error> {
        let base = std::mem::take(&mut self.base);
        self.graph_from(Some(base), start, goal, &[], false)
    }

    /// [`Self::graph`], with the prepared graph given (moved in) or copied.
    fn graph_from(
        &self,
        base: Option<ActionGraph>,
        start: Pose2,
        goal: Option<Point>,
        changes: &[Change],
        check: bool,
    ) -> Result<Built, Error> {
        let t0 = Instant::now();
        let fp = &self.scene.robot.footprint;
        let changed = if changes.is_empty() { None } else { Some(self.apply(changes)?) };
        let set = changed.as_ref().map_or(self.world.initial(), |c| &c.0);
        if check {
            self.check_query(set, &start, goal, changes)?;
        }
        let patched;
        let (mg, mut graph) = match &changed {
            None => (&self.movement, base.unwrap_or_else(|| self.base_with_room())),
            Some((set, freed, occupied)) => {
                patched =
                    patch_movement_graph_change(&self.movement, set, freed, occupied, fp, &self.settings)
                        .unwrap_or_else(|| build_movement_graph(set, fp, &self.settings));
                (&patched, geometric_base(&patched))
            }
        };
        let nearest = self.index_for(changes).map(|q| &q.nearest);
        link_geometric_near(&mut graph, mg, nearest, set, fp, start.position(), goal, &self.settings);
        let cap = self.max_graph_nodes;
        if graph.nodes.len() > cap {
            let m = exceeded_message("max_graph_nodes", cap, graph.nodes.len(), "graph nodes");
            return Err(SceneError::new(&self.scene.source, "limits.max_graph_nodes", m).into());
        }
        let obstacles = vec![changed.map_or_else(|| self.world.initial().clone(), |c| c.0)];
        Ok(Built {
            world: self.world.clone(),
            graph,
            obstacles,
            world_states: Vec::new(),
            states: None,
            kind: None,
            build_time: t0.elapsed(),
        })
    }

    /// What a query with `changes` reuses: the prepared graph's structures
    /// when it has no changes (a patched graph is not the prepared one).
    fn index_for(&self, changes: &[Change]) -> Option<&QueryIndex> {
        self.queries.as_ref().filter(|_| changes.is_empty())
    }

    /// A copy of the prepared graph with room for one query's start, goal
    /// and their links, so that linking appends to it without moving the
    /// copied edges again (each end links to at most `link_k` nodes at
    /// first; should it link to more, the vector grows as usual).
    fn base_with_room(&self) -> ActionGraph {
        let b = &self.base;
        let mut nodes = Vec::with_capacity(b.nodes.len() + 2);
        nodes.extend_from_slice(&b.nodes);
        let mut edges = Vec::with_capacity(b.edges.len() + 2 * self.settings.link_k + 1);
        edges.extend_from_slice(&b.edges);
        ActionGraph { layers: b.layers.clone(), nodes, edges, start: b.start }
    }

    /// The obstacle set with `changes` applied, the boxes they freed and
    /// the boxes they occupy.
    fn apply(&self, changes: &[Change]) -> Result<(ObstacleSet, Vec<Aabb>, Vec<Aabb>), Error> {
        let file = &self.scene.source;
        let bad = |i: usize, field: &str, m: String| -> Error {
            SceneError::new(file, format!("query.changes[{i}].{field}"), m).into()
        };
        let base = self.world.initial();
        let mut removed: Vec<&str> = Vec::new();
        let (mut freed, mut occupied, mut extra) = (Vec::new(), Vec::new(), Vec::new());
        for (i, c) in changes.iter().enumerate() {
            let id = c.id();
            if changes[..i].iter().any(|p| p.id() == id) {
                return Err(bad(i, "id", format!("object '{id}' is changed twice in one query")));
            }
            let object = self.scene.objects.iter().find(|o| o.id == id);
            let obstacle = base.obstacles().find(|o| o.kind == ObstacleKind::Object && o.name == id);
            match c {
                Change::Add { pose, shape, .. } => {
                    if object.is_some() {
                        return Err(bad(
                            i,
                            "id",
                            format!("object '{id}' is already in the scene (use move)"),
                        ));
                    }
                    check_pose(pose).map_err(|m| bad(i, "pose", m))?;
                    shape.validate().map_err(|e| bad(i, "shape", e.to_string()))?;
                    let o = Obstacle::new(id, ObstacleKind::Object, shape.placed(pose));
                    occupied.push(o.aabb);
                    extra.push(o);
                }
                Change::Remove { .. } | Change::Move { .. } => {
                    let Some(object) = object else {
                        return Err(bad(i, "id", format!("no object '{id}' in the scene")));
                    };
                    if let Change::Move { pose, .. } = c {
                        check_pose(pose).map_err(|m| bad(i, "pose", m))?;
                    }
                    // carried or supported objects are no obstacles, before and after
                    let Some(obstacle) = obstacle else { continue };
                    removed.push(id);
                    freed.push(obstacle.aabb);
                    if let Change::Move { pose, .. } = c {
                        let o = Obstacle::new(id, ObstacleKind::Object, object.shape.placed(pose));
                        occupied.push(o.aabb);
                        extra.push(o);
                    }
                }
            }
        }
        let set = if removed.is_empty() { base.clone() } else { base.without(&removed) };
        Ok((set.with_extra(extra), freed, occupied))
    }

    /// The checks a fresh load makes of the start and goal (inside the
    /// bounds and the map, free for the footprint), in the changed world,
    /// and, with virtual bounds, that the query leaves them where they are.
    fn check_query(
        &self,
        set: &ObstacleSet,
        start: &Pose2,
        goal: Option<Point>,
        changes: &[Change],
    ) -> Result<(), Error> {
        let file = &self.scene.source;
        check_pose(start).map_err(|m| SceneError::new(file, "query.start", m))?;
        if let Some(g) = goal
            && !(g.x.is_finite() && g.y.is_finite())
        {
            return Err(SceneError::new(file, "query.goal", "must be finite numbers").into());
        }
        if self.world.has_virtual_bounds() {
            let r = self.scene.robot.footprint.radius();
            let margin = self.geometry.min_margin.max(self.geometry.footprint_factor * r);
            let mut b = set
                .obstacles()
                .map(|o| o.aabb)
                .reduce(|a, b| a.union(&b))
                .unwrap_or_else(|| Aabb::new(start.position(), start.position()));
            b.include(&start.position());
            if let Some(g) = goal {
                b.include(&g);
            }
            if Some(b.inflated(margin)) != set.bounds() {
                let field = if changes.is_empty() { "query" } else { "query.changes" };
                return Err(SceneError::new(
                    file,
                    field,
                    "the scene has neither bounds nor a map, and its virtual bounds (around the obstacles, \
                     start and goal) would be different for this query, so a prepared map cannot answer \
                     it as a fresh plan would; give the scene `bounds`",
                )
                .into());
            }
        }
        let fp = &self.scene.robot.footprint;
        check_free(&self.scene, set, fp, "query.start", "start", start.position())?;
        if let Some(g) = goal {
            check_free(&self.scene, set, fp, "query.goal", "goal", g)?;
        }
        Ok(())
    }
}

fn check_pose(p: &Pose2) -> Result<(), String> {
    if p.x.is_finite() && p.y.is_finite() && p.yaw.is_finite() {
        Ok(())
    } else {
        Err(format!("must be finite numbers, got [{}, {}, {}]", p.x, p.y, p.yaw))
    }
}

/// The scene loader's position check (`check_positions`), for a query.
fn check_free(
    scene: &Scene,
    set: &ObstacleSet,
    fp: &Footprint,
    field: &str,
    what: &str,
    p: Point,
) -> Result<(), Error> {
    let file: &PathBuf = &scene.source;
    let at = format!("the {what} ({:.3}, {:.3})", p.x, p.y);
    let area = |b: &Aabb| format!("x {:.3} to {:.3}, y {:.3} to {:.3}", b.min.x, b.max.x, b.min.y, b.max.y);
    if let Some(b) = &scene.bounds
        && !b.contains(&p)
    {
        return Err(SceneError::new(file, field, format!("{at} is outside the bounds ({})", area(b))).into());
    }
    if let Some((_, grid)) = &scene.occupancy
        && !grid.extent().contains(&p)
    {
        let e = grid.extent();
        return Err(SceneError::new(file, field, format!("{at} is outside the map ({})", area(&e))).into());
    }
    if let Some(c) = set.footprint_collision(&p, fp) {
        return Err(SceneError::new(
            file,
            field,
            format!("{at} is not free for the footprint: it touches {c}"),
        )
        .into());
    }
    Ok(())
}
