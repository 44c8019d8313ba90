//! The object table shared by every world state of one scene, and the
//! scene graph of the initial world state `W_0`.

use super::geometry::shape_contains;
use super::options::SceneGraphSettings;
use super::relation::{ObjectId, Predicate, Triple};
use super::state::{WorldState, geometric_relations};
use crate::{DeclaredState, Scene, SceneError};
use actgraph_geometry::{PlacedShape, Pose2, Shape};
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What an object of the world state is (eqs. 3.1–3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ObjectKind {
    /// An object of the scene (`objects[]`): a member of the environment
    /// state `O` unless it is carried by the robot.
    Environment,
    /// The robot itself (id `robot.name`, label `robot`; the alias `robot`
    /// finds it too).
    Robot,
    /// A subsystem of the robot (id and label: the subsystem's name, e.g.
    /// `manipulator`), located at the robot (eq. 3.2).
    Subsystem,
}

/// One object of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectInfo {
    /// The object's id (scene id, robot name or subsystem name).
    pub name: String,
    /// The label the knowledge matches (`bottle`, `table`, `manipulator`, `robot`).
    pub label: String,
    /// Environment object, robot or subsystem.
    pub kind: ObjectKind,
    /// Pose in the initial world state (None for the robot and its
    /// subsystems: they are wherever the robot is).
    pub pose: Option<Pose2>,
    /// Shape in the object's frame (None for the robot and its subsystems).
    pub shape: Option<Shape>,
    /// The shape placed at the initial pose.
    pub(crate) placed: Option<PlacedShape>,
    /// Circumscribed radius of the shape (0 without one).
    pub(crate) radius: f64,
    /// The named states it can be in (empty: none).
    pub states: Vec<DeclaredState>,
    /// The named state it is in in `W_0` (index into `states`).
    pub initial_state: Option<usize>,
    /// Where the robot stands to act on it, when the scene says so.
    pub execution_poses: Vec<Pose2>,
}

impl ObjectInfo {
    /// Whether the object belongs to the robot (the robot or a subsystem):
    /// it is always at the robot, never deleted and has no geometric
    /// relations.
    pub fn is_robot_part(&self) -> bool {
        self.kind != ObjectKind::Environment
    }

    /// The declaration of one of its named states.
    pub fn declared_state(&self, name: &str) -> Option<&DeclaredState> {
        self.states.iter().find(|s| s.name == name)
    }

    /// The name of the state it starts in.
    pub fn initial_state_name(&self) -> Option<&str> {
        self.initial_state.map(|i| self.states[i].name.as_str())
    }
}

/// The objects of one scene (environment objects, the robot and its
/// subsystems), interned and sorted by id, with the scene-graph settings
/// and the initial world state. Shared (`Arc`) by every [`WorldState`]
/// derived from it; build it once per scene with
/// [`WorldModel::from_scene`].
#[derive(Debug)]
pub struct WorldModel {
    source: PathBuf,
    options: SceneGraphSettings,
    objects: Vec<ObjectInfo>,
    robot: ObjectId,
    grippers: Vec<ObjectId>,
    labels: BTreeMap<String, Vec<ObjectId>>,
    initial_relations: Vec<Triple>,
    /// The environment object each object stands on / in / is held by in
    /// `W_0` (a placed-back object gets its initial pose again).
    initial_support: Vec<Option<ObjectId>>,
    /// The scene's objects in the order of the scene file.
    scene_order: Vec<ObjectId>,
}

impl WorldModel {
    /// The model of a validated scene and the scene graph of its initial
    /// world state (see `docs/wdag.md`):
    ///
    /// * objects: every scene object, the robot (`robot.name`, label
    ///   `robot`) and each subsystem (its name as id and label);
    /// * given relations (`scene.relations`; `robot` or the robot's name
    ///   stand for the robot; `x held <robot>` means held by the first
    ///   gripper) and `robot.holding` as `x held <gripper>`;
    /// * `on` / `in` from geometry for small objects (circumradius ≤
    ///   `max_item_radius`) whose centre lies inside an object labelled as
    ///   a supporter / container, unless a given relation already supports
    ///   them;
    /// * `free` for each gripper that holds nothing;
    /// * `around` / `beside` between environment objects not at the robot.
    ///
    /// Errors name the scene file: an option out of range
    /// (`scene_graph.<option>`), a robot or subsystem name that is also an
    /// object id, a relation naming an unknown id.
    pub fn from_scene(scene: &Scene, options: &SceneGraphSettings) -> Result<Arc<WorldModel>, SceneError> {
        let file = &scene.source;
        options.validate().map_err(|(name, m)| SceneError::new(file, format!("scene_graph.{name}"), m))?;
        let mut infos: Vec<ObjectInfo> =
            Vec::with_capacity(scene.objects.len() + 1 + scene.robot.subsystems.len());
        for o in &scene.objects {
            infos.push(ObjectInfo {
                name: o.id.clone(),
                label: o.label.clone(),
                kind: ObjectKind::Environment,
                pose: Some(o.pose),
                shape: Some(o.shape.clone()),
                placed: Some(o.shape.placed(&o.pose)),
                radius: o.shape.circumradius(),
                states: o.states.clone(),
                initial_state: o.state.as_ref().and_then(|s| o.states.iter().position(|d| &d.name == s)),
                execution_poses: o.execution_poses.clone(),
            });
        }
        let part = |name: &str, label: &str, kind: ObjectKind| ObjectInfo {
            name: name.to_string(),
            label: label.to_string(),
            kind,
            pose: None,
            shape: None,
            placed: None,
            radius: 0.0,
            states: Vec::new(),
            initial_state: None,
            execution_poses: Vec::new(),
        };
        if scene.objects.iter().any(|o| o.id == scene.robot.name) {
            return Err(SceneError::new(
                file,
                "robot.name",
                format!("'{}' is also an object id; the scene graph needs distinct ids", scene.robot.name),
            ));
        }
        infos.push(part(&scene.robot.name, "robot", ObjectKind::Robot));
        for (i, s) in scene.robot.subsystems.iter().enumerate() {
            if infos.iter().any(|o| &o.name == s) {
                return Err(SceneError::new(
                    file,
                    format!("robot.subsystems[{i}]"),
                    format!("'{s}' is also an object id; the scene graph needs distinct ids"),
                ));
            }
            infos.push(part(s, s, ObjectKind::Subsystem));
        }
        infos.sort_by(|a, b| a.name.cmp(&b.name));
        let mut labels: BTreeMap<String, Vec<ObjectId>> = BTreeMap::new();
        for (i, o) in infos.iter().enumerate() {
            labels.entry(o.label.clone()).or_default().push(ObjectId(i as u32));
        }
        let mut model = WorldModel {
            source: file.clone(),
            options: options.clone(),
            objects: infos,
            robot: ObjectId(0),
            grippers: Vec::new(),
            labels,
            initial_relations: Vec::new(),
            initial_support: Vec::new(),
            scene_order: Vec::new(),
        };
        model.scene_order =
            scene.objects.iter().map(|o| model.lookup(&o.id).expect("every object was added")).collect();
        model.robot = model.lookup(&scene.robot.name).expect("the robot was added");
        model.grippers = options
            .grippers
            .iter()
            .filter_map(|g| model.lookup(g).filter(|&id| model.object(id).kind == ObjectKind::Subsystem))
            .collect();
        let holder = model.grippers.first().copied().unwrap_or(model.robot);

        let mut rel: Vec<Triple> = Vec::new();
        for (i, r) in scene.relations.iter().enumerate() {
            let id = |k: usize, name: &str| {
                model.find(name).ok_or_else(|| {
                    SceneError::new(
                        file,
                        format!("relations[{i}][{k}]"),
                        format!("unknown object id '{name}'"),
                    )
                })
            };
            let (s, p, mut o) = (id(0, &r.subject)?, Predicate::parse(&r.predicate), id(2, &r.object)?);
            if p == Predicate::Held && o == model.robot {
                o = holder;
            }
            rel.push(Triple::new(s, p, o));
        }
        if let Some(h) = &scene.robot.holding {
            let h = model
                .find(h)
                .ok_or_else(|| SceneError::new(file, "robot.holding", format!("unknown object id '{h}'")))?;
            rel.push(Triple::new(h, Predicate::Held, holder));
        }
        // on / in from geometry, for small objects that nothing supports yet
        let supported: Vec<ObjectId> =
            rel.iter().filter(|t| t.predicate.is_support()).map(|t| t.subject).collect();
        let env: Vec<ObjectId> = model.ids().filter(|&id| !model.object(id).is_robot_part()).collect();
        for &a in &env {
            let oa = model.object(a);
            if supported.contains(&a) || oa.radius > options.max_item_radius {
                continue;
            }
            let centre = oa.pose.expect("environment objects have poses").position();
            let support = env
                .iter()
                .filter(|&&b| b != a)
                .filter_map(|&b| {
                    let ob = model.object(b);
                    let p = if options.support_labels.contains(&ob.label) {
                        Predicate::On
                    } else if options.container_labels.contains(&ob.label) {
                        Predicate::In
                    } else {
                        return None;
                    };
                    let inside = ob.radius > oa.radius
                        && shape_contains(
                            ob.placed.as_ref().expect("environment objects have shapes"),
                            &centre,
                        );
                    inside.then_some((ob.radius, b, p))
                })
                .min_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
            if let Some((_, b, p)) = support {
                rel.push(Triple::new(a, p, b));
            }
        }
        rel.sort();
        rel.dedup();
        for &g in &model.grippers {
            if !rel.iter().any(|t| t.predicate == Predicate::Held && t.object == g) {
                rel.push(Triple::new(g, Predicate::Free, g));
            }
        }
        rel.sort();
        rel.dedup();
        // around / beside between environment objects not at the robot
        let at_env: Vec<ObjectId> =
            env.iter().copied().filter(|&id| !super::state::at_robot(&model, &rel, id)).collect();
        let shape_of = |id: ObjectId| {
            let o = model.object(id);
            (
                Cow::Borrowed(o.placed.as_ref().expect("environment objects have shapes")),
                o.pose.expect("pose"),
            )
        };
        let geo = geometric_relations(&model.options, &at_env, &at_env, &shape_of);
        rel.extend(geo);
        rel.sort();
        rel.dedup();
        model.initial_support = model
            .ids()
            .map(|id| {
                rel.iter()
                    .filter(|t| t.subject == id && t.predicate.is_support())
                    .map(|t| t.object)
                    .find(|&o| !model.object(o).is_robot_part())
            })
            .collect();
        model.initial_relations = rel;
        Ok(Arc::new(model))
    }

    /// The scene graph of the initial world state `W_0`.
    pub fn initial_state(self: &Arc<Self>) -> WorldState {
        WorldState::from_parts(
            self.clone(),
            self.initial_relations.clone(),
            Vec::new(),
            Vec::new(),
            Vec::new(),
        )
    }

    /// The file of the scene (for messages).
    pub fn source(&self) -> &Path {
        &self.source
    }

    /// The settings the model was built with.
    pub fn options(&self) -> &SceneGraphSettings {
        &self.options
    }

    /// The scene's objects in the order of the scene file (ids are sorted
    /// by name; association in Chapter 2 goes by scene order).
    pub fn scene_order(&self) -> &[ObjectId] {
        &self.scene_order
    }

    /// All objects, sorted by id; `ObjectId(i)` is `objects()[i]`.
    pub fn objects(&self) -> &[ObjectInfo] {
        &self.objects
    }

    /// Every id, in order.
    pub fn ids(&self) -> impl Iterator<Item = ObjectId> + '_ {
        (0..self.objects.len() as u32).map(ObjectId)
    }

    /// Number of objects (environment, robot, subsystems).
    pub fn len(&self) -> usize {
        self.objects.len()
    }

    /// Whether there are no objects (never true: the robot is one).
    pub fn is_empty(&self) -> bool {
        self.objects.is_empty()
    }

    /// The object of an id. Panics for an id of another model.
    pub fn object(&self, id: ObjectId) -> &ObjectInfo {
        &self.objects[id.index()]
    }

    /// The id string of an object.
    pub fn name(&self, id: ObjectId) -> &str {
        &self.objects[id.index()].name
    }

    /// The label of an object.
    pub fn label(&self, id: ObjectId) -> &str {
        &self.objects[id.index()].label
    }

    fn lookup(&self, name: &str) -> Option<ObjectId> {
        self.objects.binary_search_by(|o| o.name.as_str().cmp(name)).ok().map(|i| ObjectId(i as u32))
    }

    /// The object with this id string; `robot` also finds the robot.
    pub fn find(&self, name: &str) -> Option<ObjectId> {
        self.lookup(name).or_else(|| (name == "robot").then_some(self.robot))
    }

    /// Objects with this label, in id order (deleted ones included; a
    /// state filters them).
    pub fn with_label(&self, label: &str) -> &[ObjectId] {
        self.labels.get(label).map_or(&[], Vec::as_slice)
    }

    /// The robot.
    pub fn robot(&self) -> ObjectId {
        self.robot
    }

    /// The gripper subsystems the robot has, in the order of
    /// [`SceneGraphSettings::grippers`].
    pub fn grippers(&self) -> &[ObjectId] {
        &self.grippers
    }

    /// The environment object `id` stood on / in / was held by in `W_0`.
    pub(crate) fn initial_support(&self, id: ObjectId) -> Option<ObjectId> {
        self.initial_support[id.index()]
    }
}
