//! The execution positions of one match in one obstacle configuration:
//! the plugin's poses, or for an action with an action model the
//! candidates of its target people's field ([`crate::action_model`]); the
//! footprint check (a blocked eq. 2.3 pose slides round its target), the
//! spacing rule, and the links into the movement graph; the expected
//! reliability of each kept position when the action has a model.

use super::BuildInput;
use super::configuration::Configuration;
use super::positions::{Feasibility, delaunay_neighbours, links_of, nearest_free_on_arc};
use crate::action_model::{field_poses, target_people};
use actgraph_geometry::{PlacedShape, Pose2};
use actgraph_knowledge::{ActionPlugin, ExecutionPose, Match, Placement, PoseRequest};
use actgraph_scene::scene_graph::WorldState;

/// One kept execution position.
#[derive(Debug, Clone)]
pub(crate) struct Position {
    /// The pose (after sliding).
    pub(crate) pose: Pose2,
    /// Indices into the configuration's movement graph it links to.
    pub(crate) links: Vec<u32>,
    /// Whether the footprint fits there (false only when unchecked).
    pub(crate) free: bool,
    /// For an action with an action model: the expected reliability there.
    pub(crate) reliability: Option<f64>,
    /// The reliability's term of the action's cost, `lambda (1 - r)` (0
    /// without a model, or when the method ignores it).
    pub(crate) penalty: f64,
}

/// The kept positions of a match and the number of candidates dropped.
#[derive(Debug, Clone, Default)]
pub(crate) struct Placed {
    pub(crate) kept: Vec<Position>,
    pub(crate) rejected: usize,
}

impl Placed {
    /// Kept positions where the footprint collides (method `association`).
    pub(crate) fn colliding(&self) -> usize {
        self.kept.iter().filter(|p| !p.free).count()
    }
}

/// Places the execution positions of `m` in `config` (see the module
/// documentation). Candidates closer than
/// [`MovementSettings::action_position_spacing`](crate::MovementSettings::action_position_spacing)
/// to a kept one are skipped; a candidate that the footprint does not fit
/// (when checked) or from which no movement node is reachable is rejected.
/// The movement nodes next to a target at `target` in `config`: its
/// Delaunay neighbours among the nodes (computed once per configuration and
/// target position, shared by every action on that target).
pub(crate) fn neighbours_of(config: &Configuration, target: &actgraph_geometry::Point) -> Vec<u32> {
    delaunay_neighbours(&config.movement.points, &[*target]).swap_remove(0)
}

/// Where the target is and what it looks like, with its neighbours when
/// the action aims at reachable nodes.
pub(crate) struct TargetView<'a> {
    /// The target's pose.
    pub(crate) pose: Pose2,
    /// Its placed shape.
    pub(crate) shape: &'a PlacedShape,
    /// Its Delaunay neighbours in the configuration (see [`neighbours_of`]).
    pub(crate) neighbours: &'a [u32],
}

#[allow(clippy::too_many_arguments)]
pub(crate) fn place(
    input: &BuildInput<'_>,
    config: &Configuration,
    plugin: &dyn ActionPlugin,
    state: &WorldState,
    m: &Match,
    view: &TargetView<'_>,
    feasibility: Feasibility,
    (ci, fields): (usize, &mut FieldCache),
) -> Placed {
    let action = input.knowledge.action_of(m);
    let (set, mg, settings) = (&config.set, &config.movement, input.settings);
    let footprint = &input.scene.robot.footprint;
    let (pose, shape) = (view.pose, view.shape);
    let target = pose.position();
    let neighbours: &[u32] = match action.placement {
        Placement::TowardReachable => view.neighbours,
        Placement::Around(_) => &[],
    };
    let toward: Vec<_> = neighbours.iter().map(|&r| mg.points[r as usize]).collect();
    let req = PoseRequest { action, state, target: m.target, pose, shape, toward: &toward };
    let spacing = settings.action_position_spacing.max(0.01);
    let mut out = Placed::default();
    let model = action.action_model.as_ref();
    let people = model.map(|mo| target_people(state, m, mo)).unwrap_or_default();
    let ams = &settings.action_models;
    let candidates: Vec<ExecutionPose> = match model {
        Some(mo) if ams.places_by_field() => {
            let walls = !input.world.has_virtual_bounds();
            fields
                .get((ci, m.action, &people), || {
                    field_poses(mo, &people, (set, walls), footprint.radius(), ams)
                })
                .into_iter()
                .map(|(pose, _)| ExecutionPose { pose, via: None })
                .collect()
        }
        _ => plugin.execution_poses(&req),
    };
    for candidate in candidates {
        let via = candidate.via.and_then(|i| neighbours.get(i).copied());
        let (pose, free) = match (feasibility, via) {
            (Feasibility::Checked, Some(_)) => {
                match nearest_free_on_arc(
                    set,
                    footprint,
                    &target,
                    &candidate.pose,
                    spacing,
                    settings.position_slide,
                ) {
                    Some(q) => (q, true),
                    None => (candidate.pose, false),
                }
            }
            _ => (candidate.pose, set.pose_free(&candidate.pose, footprint)),
        };
        let p = pose.position();
        if out.kept.iter().any(|k| (k.pose.position() - p).norm() < spacing) {
            continue;
        }
        let links = match (feasibility, via) {
            (Feasibility::Checked, _) if !free => Vec::new(),
            (Feasibility::Unchecked, Some(r)) => vec![r],
            _ => links_of(set, footprint, &mg.points, &pose, via, settings),
        };
        if links.is_empty() {
            out.rejected += 1;
            continue;
        }
        let reliability = model.and_then(|mo| mo.group_reliability(&p, &people));
        let penalty = reliability.map_or(0.0, |r| ams.penalty(r));
        out.kept.push(Position { pose, links, free, reliability, penalty });
    }
    out
}

/// The execution positions of every match placed so far, by obstacle
/// configuration, action, target and the target's exact pose, with the
/// targets' Delaunay neighbours per configuration: both searches over
/// world states place a match once per configuration.
#[derive(Debug, Default)]
pub(crate) struct PlacementCache {
    placed: std::collections::BTreeMap<(usize, usize, u32, [u64; 3]), Placed>,
    neighbours: std::collections::BTreeMap<(usize, [u64; 2]), Vec<u32>>,
    fields: FieldCache,
}

/// The candidates of an action model's field by (configuration, action,
/// the people's poses): every member of a group is a target with the
/// same group, so the group's field is evaluated once per configuration.
#[derive(Debug, Default)]
pub(crate) struct FieldCache(std::collections::BTreeMap<FieldKey, Vec<(Pose2, f64)>>);

/// Configuration, action and the people's poses (bits, sorted).
type FieldKey = (usize, usize, Vec<[u64; 3]>);

impl FieldCache {
    fn get(
        &mut self,
        key: (usize, usize, &[Pose2]),
        make: impl FnOnce() -> Vec<(Pose2, f64)>,
    ) -> Vec<(Pose2, f64)> {
        let (ci, action, people) = key;
        let mut poses: Vec<[u64; 3]> =
            people.iter().map(|p| [p.x.to_bits(), p.y.to_bits(), p.yaw.to_bits()]).collect();
        // the field is a mean over the group: its order does not matter
        poses.sort_unstable();
        self.0.entry((ci, action, poses)).or_insert_with(make).clone()
    }
}

impl PlacementCache {
    /// The placement of `m` (target at `pose` with `shape`) in
    /// configuration `ci`, made on first use.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn get(
        &mut self,
        input: &BuildInput<'_>,
        (ci, config): (usize, &Configuration),
        plugin: &dyn ActionPlugin,
        state: &WorldState,
        m: &Match,
        (pose, shape): (Pose2, &PlacedShape),
        feasibility: Feasibility,
    ) -> &Placed {
        let key = (ci, m.action, m.target.0, [pose.x.to_bits(), pose.y.to_bits(), pose.yaw.to_bits()]);
        let neighbours = &mut self.neighbours;
        let field_cache = &mut self.fields;
        self.placed.entry(key).or_insert_with(|| {
            let aims = input.knowledge.action_of(m).placement == Placement::TowardReachable;
            let neighbours: &[u32] = if aims {
                let p = pose.position();
                neighbours
                    .entry((ci, [p.x.to_bits(), p.y.to_bits()]))
                    .or_insert_with(|| neighbours_of(config, &p))
            } else {
                &[]
            };
            let fields = (ci, field_cache);
            place(
                input,
                config,
                plugin,
                state,
                m,
                &TargetView { pose, shape, neighbours },
                feasibility,
                fields,
            )
        })
    }
}
