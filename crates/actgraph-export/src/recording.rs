//! Foxglove MCAP recordings: a [`Recording`] collects messages on topics
//! with the Foxglove SDK's schemas (protobuf, with their descriptors in the
//! file, so Foxglove and any MCAP reader decode them without extra files)
//! and [`Recording::finish`] gives the MCAP bytes.
//!
//! [`plan_recording`] records a planned scene, [`approach_recording`] an
//! approach run; `docs/ecosystem.md` lists their topics. Frames (REP 105):
//! everything is in `map`; the robot is `base_link` under `odom` under
//! `map` (`map -> odom` is the identity: the simulation has no drift);
//! layer `k` of the action graph is drawn in the frame `layer_k`, a child
//! of `map` lifted by `k * layer_spacing` metres, so the world states stack
//! like the dissertation's figures and each can be hidden in Foxglove's
//! transform tree. Timestamps are nanoseconds since the Unix epoch: the
//! caller's start time plus the simulated time.

use crate::ExportError;
use actgraph_builder::{ActionGraph, EdgeKind};
use actgraph_geometry::{ObstacleSet, PlacedShape, Point};
use actgraph_hri::field::evaluate_into;
use actgraph_hri::{ApproachReport, Field, FieldPerson, HriSetup};
use actgraph_planner::{StepKind, Strategy};
use foxglove::Encode;
use foxglove::messages::{
    ArrowPrimitive, Color, CubePrimitive, CylinderPrimitive, FrameTransform, Grid, KeyValuePair,
    LinePrimitive, PackedElementField, Point3, Pose, PoseInFrame, PosesInFrame, Quaternion, SceneEntity,
    SceneUpdate, SpherePrimitive, TextPrimitive, Timestamp, Vector2, Vector3,
};
use std::collections::BTreeMap;
use std::io::Cursor;

/// The global frame (REP 105).
pub const MAP: &str = "map";
/// The odometry frame (REP 105).
pub const ODOM: &str = "odom";
/// The robot's base frame (REP 105).
pub const BASE_LINK: &str = "base_link";

/// Topics of the recordings.
pub mod topics {
    /// `foxglove.FrameTransform`: `map -> odom -> base_link`, `map -> layer_k`.
    pub const TF: &str = "/tf";
    /// `foxglove.SceneUpdate`: the objects of each layer's world state.
    pub const OBJECTS: &str = "/actgraph/objects";
    /// `foxglove.SceneUpdate`: each layer's movement graph and the action edges.
    pub const GRAPH: &str = "/actgraph/graph";
    /// `foxglove.SceneUpdate`: the best strategy, with its actions named.
    pub const PLAN: &str = "/actgraph/plan";
    /// `foxglove.PosesInFrame`: the best strategy's path.
    pub const PLAN_PATH: &str = "/actgraph/plan/path";
    /// `foxglove.Grid`: the multimodal potential field (eq. 4.11).
    pub const FIELD: &str = "/actgraph/field";
    /// `foxglove.PoseInFrame`: the robot's pose during an approach (10 Hz).
    pub const ROBOT_POSE: &str = "/actgraph/robot/pose";
    /// `foxglove.PosesInFrame`: the trajectory travelled so far (10 Hz).
    pub const TRAJECTORY: &str = "/actgraph/robot/trajectory";
    /// `foxglove.SceneUpdate`: the people with their held reliability (5 Hz).
    pub const PEOPLE: &str = "/actgraph/people";
    /// JSON (`actgraph.HeldReliability`): each person's held reliability (5 Hz).
    pub const HELD: &str = "/actgraph/held_reliability";
}

/// The name of the frame of layer `k`.
pub fn layer_frame(k: u32) -> String {
    format!("layer_{k}")
}

/// How a recording draws things.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordingSettings {
    /// Height between the frames of consecutive layers (m).
    pub layer_spacing: f64,
    /// Height of the objects' boxes and cylinders (m).
    pub object_height: f64,
}

impl Default for RecordingSettings {
    fn default() -> Self {
        Self { layer_spacing: 1.0, object_height: 0.4 }
    }
}

/// An MCAP file being written in memory.
pub struct Recording {
    writer: mcap::Writer<Cursor<Vec<u8>>>,
    channels: BTreeMap<String, (u16, u32)>,
}

impl std::fmt::Debug for Recording {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recording").field("channels", &self.channels.keys().collect::<Vec<_>>()).finish()
    }
}

fn mcap_err(e: mcap::McapError) -> ExportError {
    ExportError::Mcap(e.to_string())
}

/// A timestamp from nanoseconds since the epoch.
pub fn timestamp(ns: u64) -> Timestamp {
    Timestamp::new((ns / 1_000_000_000).min(u32::MAX as u64) as u32, (ns % 1_000_000_000) as u32)
}

impl Recording {
    /// An empty recording (profile empty: Foxglove's own schemas).
    pub fn new() -> Result<Self, ExportError> {
        let opts =
            mcap::WriteOptions::new().library(format!("actgraph-export {}", env!("CARGO_PKG_VERSION")));
        let writer = opts.create(Cursor::new(Vec::new())).map_err(mcap_err)?;
        Ok(Self { writer, channels: BTreeMap::new() })
    }

    fn channel(
        &mut self,
        topic: &str,
        schema: (String, String, Vec<u8>),
        encoding: &str,
    ) -> Result<u16, ExportError> {
        if let Some(&(id, _)) = self.channels.get(topic) {
            return Ok(id);
        }
        let (name, schema_encoding, data) = schema;
        let schema_id = self.writer.add_schema(&name, &schema_encoding, &data).map_err(mcap_err)?;
        let id = self.writer.add_channel(schema_id, topic, encoding, &BTreeMap::new()).map_err(mcap_err)?;
        self.channels.insert(topic.to_string(), (id, 0));
        Ok(id)
    }

    fn write(&mut self, id: u16, topic: &str, ns: u64, data: &[u8]) -> Result<(), ExportError> {
        let seq = self.channels.get_mut(topic).map(|c| {
            c.1 += 1;
            c.1
        });
        let header = mcap::records::MessageHeader {
            channel_id: id,
            sequence: seq.unwrap_or(0),
            log_time: ns,
            publish_time: ns,
        };
        self.writer.write_to_known_channel(&header, data).map_err(mcap_err)
    }

    /// Logs a Foxglove message on `topic` at `ns` (nanoseconds since the epoch).
    pub fn log<T: Encode>(&mut self, topic: &str, ns: u64, message: &T) -> Result<(), ExportError> {
        let schema = T::get_schema().ok_or_else(|| ExportError::Mcap(format!("{topic}: no schema")))?;
        let id = self.channel(
            topic,
            (schema.name, schema.encoding, schema.data.into_owned()),
            &T::get_message_encoding(),
        )?;
        let mut buf = Vec::with_capacity(message.encoded_len().unwrap_or(256));
        message.encode(&mut buf).map_err(|e| ExportError::Mcap(format!("{topic}: {e}")))?;
        self.write(id, topic, ns, &buf)
    }

    /// Logs a JSON message with a JSON Schema named `schema_name`.
    pub fn log_json(
        &mut self,
        topic: &str,
        ns: u64,
        schema_name: &str,
        schema: &serde_json::Value,
        message: &serde_json::Value,
    ) -> Result<(), ExportError> {
        let s = (schema_name.to_string(), "jsonschema".to_string(), schema.to_string().into_bytes());
        let id = self.channel(topic, s, "json")?;
        self.write(id, topic, ns, message.to_string().as_bytes())
    }

    /// Messages logged per topic so far.
    pub fn counts(&self) -> BTreeMap<String, u32> {
        self.channels.iter().map(|(t, &(_, n))| (t.clone(), n)).collect()
    }

    /// Finishes the file (summary, indexes) and returns its bytes.
    pub fn finish(mut self) -> Result<Vec<u8>, ExportError> {
        self.writer.finish().map_err(mcap_err)?;
        Ok(self.writer.into_inner().into_inner())
    }
}

fn v3(x: f64, y: f64, z: f64) -> Vector3 {
    Vector3 { x, y, z }
}

fn yaw_q(yaw: f64) -> Quaternion {
    Quaternion { x: 0.0, y: 0.0, z: (0.5 * yaw).sin(), w: (0.5 * yaw).cos() }
}

fn pose(x: f64, y: f64, z: f64, yaw: f64) -> Pose {
    Pose { position: Some(v3(x, y, z)), orientation: Some(yaw_q(yaw)) }
}

fn rgba(r: f64, g: f64, b: f64, a: f64) -> Color {
    Color { r, g, b, a }
}

fn kv(key: &str, value: impl ToString) -> KeyValuePair {
    KeyValuePair { key: key.into(), value: value.to_string() }
}

fn transform(ns: u64, parent: &str, child: &str, x: f64, y: f64, z: f64, yaw: f64) -> FrameTransform {
    FrameTransform {
        timestamp: Some(timestamp(ns)),
        parent_frame_id: parent.into(),
        child_frame_id: child.into(),
        translation: Some(v3(x, y, z)),
        rotation: Some(yaw_q(yaw)),
    }
}

fn entity(ns: u64, frame: &str, id: String, metadata: Vec<KeyValuePair>) -> SceneEntity {
    SceneEntity { timestamp: Some(timestamp(ns)), frame_id: frame.into(), id, metadata, ..Default::default() }
}

fn line(
    kind: foxglove::messages::line_primitive::Type,
    points: Vec<Point3>,
    thickness: f64,
    color: Color,
) -> LinePrimitive {
    LinePrimitive {
        r#type: kind as i32,
        pose: Some(pose(0.0, 0.0, 0.0, 0.0)),
        thickness,
        scale_invariant: false,
        points,
        color: Some(color),
        ..Default::default()
    }
}

fn p3(p: &Point, z: f64) -> Point3 {
    Point3 { x: p.x, y: p.y, z }
}

fn text(at: Pose, s: String) -> TextPrimitive {
    TextPrimitive {
        pose: Some(at),
        billboard: true,
        font_size: 14.0,
        scale_invariant: true,
        color: Some(rgba(1.0, 1.0, 1.0, 1.0)),
        text: s,
    }
}

fn object_color(label: &str) -> Color {
    match label {
        "person" => rgba(0.95, 0.55, 0.2, 0.9),
        "chair" => rgba(0.3, 0.6, 0.9, 0.9),
        "table" | "desk" => rgba(0.6, 0.45, 0.3, 0.9),
        "bottle" => rgba(0.2, 0.8, 0.4, 0.9),
        _ => rgba(0.55, 0.55, 0.55, 0.9),
    }
}

/// One entity for an obstacle or object outline: a cylinder for a disc, a
/// box when the polygon is a rectangle, else its outline as a line loop.
fn shape_entity(e: &mut SceneEntity, shape: &PlacedShape, height: f64, color: Color) {
    match shape {
        PlacedShape::Circle { center, radius } => e.cylinders.push(CylinderPrimitive {
            pose: Some(pose(center.x, center.y, 0.5 * height, 0.0)),
            size: Some(v3(2.0 * radius, 2.0 * radius, height)),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: Some(color),
        }),
        PlacedShape::Polygon { vertices } => {
            if let Some((c, yaw, sx, sy)) = rectangle(vertices) {
                e.cubes.push(CubePrimitive {
                    pose: Some(pose(c.x, c.y, 0.5 * height, yaw)),
                    size: Some(v3(sx, sy, height)),
                    color: Some(color),
                });
            } else {
                use foxglove::messages::line_primitive::Type;
                for z in [0.0, height] {
                    let pts = vertices.iter().map(|v| p3(v, z)).collect();
                    e.lines.push(line(Type::LineLoop, pts, 0.02, color));
                }
            }
        }
    }
}

/// Centre, heading and sizes of a four-vertex polygon with right angles.
fn rectangle(v: &[Point]) -> Option<(Point, f64, f64, f64)> {
    if v.len() != 4 {
        return None;
    }
    let (a, b, d) = (v[1] - v[0], v[2] - v[1], v[3] - v[2]);
    let right = |u: actgraph_geometry::Vector, w: actgraph_geometry::Vector| {
        u.dot(&w).abs() <= 1e-9 * (u.norm() * w.norm()).max(1e-12)
    };
    if !right(a, b) || !right(b, d) || (a + d).norm() > 1e-9 {
        return None;
    }
    let c = Point::from((v[0].coords + v[2].coords) / 2.0);
    Some((c, a.y.atan2(a.x), a.norm(), b.norm()))
}

/// A planned (or only built) scene and what to record of it.
#[derive(Debug, Clone, Copy)]
pub struct PlanScene<'a> {
    /// The scene's name.
    pub name: &'a str,
    /// The action graph.
    pub graph: &'a ActionGraph,
    /// `obstacles[k]`: the obstacles of layer `k`.
    pub obstacles: &'a [ObstacleSet],
    /// The scene's objects' labels by id (for colours and metadata).
    pub labels: &'a BTreeMap<String, String>,
    /// The robot's start `[x, y, yaw]`.
    pub start: [f64; 3],
    /// The best strategy, when the scene was planned and one is feasible.
    pub best: Option<&'a Strategy>,
    /// The potential field, when the scene has people and HRI knowledge.
    pub field: Option<&'a Field>,
}

/// The Foxglove `Grid` of a field: one `value` column of float32 per cell,
/// rows along y from the grid's lower-left corner.
pub fn field_grid(ns: u64, field: &Field) -> Grid {
    let g = &field.grid;
    let mut data = Vec::with_capacity(field.values.len() * 4);
    for v in &field.values {
        data.extend_from_slice(&v.to_le_bytes());
    }
    Grid {
        timestamp: Some(timestamp(ns)),
        frame_id: MAP.into(),
        pose: Some(pose(g.min[0], g.min[1], 0.0, 0.0)),
        column_count: g.width as u32,
        cell_size: Some(Vector2 { x: g.resolution, y: g.resolution }),
        row_stride: (g.width * 4) as u32,
        cell_stride: 4,
        fields: vec![PackedElementField {
            name: "value".into(),
            offset: 0,
            r#type: foxglove::messages::packed_element_field::NumericType::Float32 as i32,
        }],
        data: foxglove::bytes::Bytes::from(data),
    }
}

/// Records a planned scene at `ns`: the frames, each layer's objects and
/// movement graph, the action edges, the best strategy and its path, and
/// the field when there is one.
pub fn plan_recording(
    s: &PlanScene<'_>,
    settings: &RecordingSettings,
    ns: u64,
) -> Result<Recording, ExportError> {
    use foxglove::messages::line_primitive::Type;
    let mut rec = Recording::new()?;
    let g = s.graph;
    let z_of = |layer: u32| layer as f64 * settings.layer_spacing;
    let [x, y, yaw] = s.start;
    rec.log(topics::TF, ns, &transform(ns, MAP, ODOM, 0.0, 0.0, 0.0, 0.0))?;
    rec.log(topics::TF, ns, &transform(ns, ODOM, BASE_LINK, x, y, 0.0, yaw))?;
    let layer_count = g.layers.len().max(1) as u32;
    for k in 0..layer_count {
        rec.log(topics::TF, ns, &transform(ns, MAP, &layer_frame(k), 0.0, 0.0, z_of(k), 0.0))?;
    }
    // objects per layer
    for k in 0..layer_count {
        let frame = layer_frame(k);
        let mut update = SceneUpdate::default();
        if let Some(set) = s.obstacles.get(k as usize) {
            if let Some(b) = set.bounds() {
                let mut e = entity(ns, &frame, format!("layer_{k}/bounds"), vec![kv("layer", k)]);
                let corners = [b.min, Point::new(b.max.x, b.min.y), b.max, Point::new(b.min.x, b.max.y)];
                e.lines.push(line(
                    Type::LineLoop,
                    corners.iter().map(|c| p3(c, 0.0)).collect(),
                    0.03,
                    rgba(0.8, 0.8, 0.8, 1.0),
                ));
                update.entities.push(e);
            }
            for o in set.obstacles() {
                let label = s.labels.get(&o.name).map_or("obstacle", String::as_str);
                let mut e = entity(
                    ns,
                    &frame,
                    format!("layer_{k}/{}", o.name),
                    vec![kv("layer", k), kv("label", label), kv("id", &o.name)],
                );
                shape_entity(&mut e, &o.shape, settings.object_height, object_color(label));
                update.entities.push(e);
            }
        }
        rec.log(topics::OBJECTS, ns, &update)?;
    }
    // the graph: movement edges and nodes per layer, then the action edges
    let mut update = SceneUpdate::default();
    for k in 0..layer_count {
        let mut e = entity(ns, &layer_frame(k), format!("layer_{k}/graph"), vec![kv("layer", k)]);
        let mut pts = Vec::new();
        for edge in g.edges.iter().filter(|e| e.kind.is_movement() && g.nodes[e.from as usize].layer == k) {
            pts.push(p3(&g.nodes[edge.from as usize].position, 0.0));
            pts.push(p3(&g.nodes[edge.to as usize].position, 0.0));
        }
        e.lines.push(line(Type::LineList, pts, 0.015, rgba(0.4, 0.7, 1.0, 0.8)));
        for n in g.nodes.iter().filter(|n| n.layer == k) {
            e.spheres.push(SpherePrimitive {
                pose: Some(pose(n.position.x, n.position.y, 0.0, 0.0)),
                size: Some(v3(0.05, 0.05, 0.05)),
                color: Some(rgba(0.4, 0.7, 1.0, 1.0)),
            });
        }
        update.entities.push(e);
    }
    for (i, edge) in g.edges.iter().enumerate().filter(|(_, e)| e.kind == EdgeKind::Action) {
        let (a, b) = (&g.nodes[edge.from as usize], &g.nodes[edge.to as usize]);
        let target = edge.target.clone().unwrap_or_default();
        let meta = vec![
            kv("action", &edge.action),
            kv("target", &target),
            kv("layer_from", a.layer),
            kv("layer_to", b.layer),
            kv("cost", edge.cost),
        ];
        let mut e = entity(ns, MAP, format!("action/{i}"), meta);
        let (za, zb) = (z_of(a.layer), z_of(b.layer));
        if a.layer == b.layer {
            e.spheres.push(SpherePrimitive {
                pose: Some(pose(a.position.x, a.position.y, za, 0.0)),
                size: Some(v3(0.12, 0.12, 0.12)),
                color: Some(rgba(1.0, 0.3, 0.3, 0.9)),
            });
        } else {
            let up = zb > za;
            e.arrows.push(ArrowPrimitive {
                // an arrow points along its pose's x axis: pitch it to vertical
                pose: Some(Pose {
                    position: Some(v3(a.position.x, a.position.y, za)),
                    orientation: Some(if up {
                        Quaternion {
                            x: 0.0,
                            y: -std::f64::consts::FRAC_1_SQRT_2,
                            z: 0.0,
                            w: std::f64::consts::FRAC_1_SQRT_2,
                        }
                    } else {
                        Quaternion {
                            x: 0.0,
                            y: std::f64::consts::FRAC_1_SQRT_2,
                            z: 0.0,
                            w: std::f64::consts::FRAC_1_SQRT_2,
                        }
                    }),
                }),
                shaft_length: (zb - za).abs() * 0.85,
                shaft_diameter: 0.03,
                head_length: (zb - za).abs() * 0.15,
                head_diameter: 0.08,
                color: Some(rgba(1.0, 0.3, 0.3, 0.9)),
            });
        }
        e.texts
            .push(text(pose(a.position.x, a.position.y, za + 0.1, 0.0), format!("{} {target}", edge.action)));
        update.entities.push(e);
    }
    rec.log(topics::GRAPH, ns, &update)?;
    // the plan
    if let Some(best) = s.best {
        let mut e = entity(
            ns,
            MAP,
            "plan".into(),
            vec![kv("strategy", best.id), kv("cost", best.cost.unwrap_or(f64::NAN))],
        );
        let mut pts = vec![Point3 { x, y, z: 0.0 }];
        let mut poses = Vec::new();
        let mut last = Point::new(x, y);
        let mut heading = yaw;
        for (i, st) in best.steps.iter().enumerate() {
            let z = z_of(st.layer);
            match st.kind {
                StepKind::Movement => {
                    let to = st.to.map_or(last, |t| Point::new(t[0], t[1]));
                    if (to - last).norm() > 1e-9 {
                        heading = (to - last).y.atan2((to - last).x);
                    }
                    if poses.is_empty() {
                        poses.push(pose(last.x, last.y, 0.0, heading));
                    }
                    pts.push(p3(&to, z));
                    poses.push(pose(to.x, to.y, 0.0, heading));
                    last = to;
                }
                StepKind::Action => {
                    let at = st.at.map_or(last, |t| Point::new(t[0], t[1]));
                    let next = best.steps.get(i + 1).map_or(best.layer, |n| n.layer);
                    pts.push(p3(&at, z));
                    pts.push(p3(&at, z_of(next)));
                    let label = format!("{}. {} {}", i + 1, st.action, st.target.as_deref().unwrap_or(""));
                    e.texts.push(text(pose(at.x, at.y, z + 0.25, 0.0), label));
                    last = at;
                }
            }
        }
        e.lines.push(line(Type::LineStrip, pts, 0.05, rgba(1.0, 0.85, 0.1, 1.0)));
        rec.log(topics::PLAN, ns, &SceneUpdate { deletions: vec![], entities: vec![e] })?;
        let path = PosesInFrame { timestamp: Some(timestamp(ns)), frame_id: MAP.into(), poses };
        rec.log(topics::PLAN_PATH, ns, &path)?;
    }
    if let Some(f) = s.field {
        rec.log(topics::FIELD, ns, &field_grid(ns, f))?;
    }
    Ok(rec)
}

/// The JSON Schema of the held-reliability messages.
fn held_schema(ids: &[String]) -> serde_json::Value {
    let props: serde_json::Map<String, serde_json::Value> = ids
        .iter()
        .map(|id| (id.clone(), serde_json::json!({"type": "number", "minimum": 0, "maximum": 1})))
        .collect();
    serde_json::json!({
        "title": "actgraph.HeldReliability",
        "description": "The held reliability of each person (eq. 4.2), 0..1",
        "type": "object",
        "properties": {
            "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
            "t": {"type": "number", "description": "simulated time since the start (s)"},
            "held": {"type": "object", "properties": props}
        }
    })
}

/// Records an approach run from `ns` on: the frames and the robot's pose
/// per control step (10 Hz), the trajectory so far, and per perception
/// step (5 Hz) the people with their held reliability, the field they
/// give and the held reliabilities as JSON.
pub fn approach_recording(
    report: &ApproachReport,
    setup: &HriSetup,
    settings: &RecordingSettings,
    ns: u64,
) -> Result<Recording, ExportError> {
    let mut rec = Recording::new()?;
    let at = |t: f64| ns + (t * 1e9).round().max(0.0) as u64;
    rec.log(topics::TF, ns, &transform(ns, MAP, ODOM, 0.0, 0.0, 0.0, 0.0))?;
    let mut so_far = Vec::with_capacity(report.trajectory.len());
    for row in &report.trajectory {
        let [t, x, y, yaw] = *row;
        let tn = at(t);
        rec.log(topics::TF, tn, &transform(tn, ODOM, BASE_LINK, x, y, 0.0, yaw))?;
        let p = pose(x, y, 0.0, yaw);
        rec.log(
            topics::ROBOT_POSE,
            tn,
            &PoseInFrame { timestamp: Some(timestamp(tn)), frame_id: MAP.into(), pose: Some(p) },
        )?;
        so_far.push(p);
        rec.log(
            topics::TRAJECTORY,
            tn,
            &PosesInFrame { timestamp: Some(timestamp(tn)), frame_id: MAP.into(), poses: so_far.clone() },
        )?;
    }
    let po = setup.obstacle_potential();
    let kernel = setup.kernel();
    let ids: Vec<String> = setup.people.iter().map(|p| p.id.clone()).collect();
    let schema = held_schema(&ids);
    let mut buf = Vec::new();
    for (j, &t) in report.reliability.t.iter().enumerate() {
        let tn = at(t);
        let held: Vec<f64> = ids
            .iter()
            .map(|id| report.reliability.held.get(id).and_then(|v| v.get(j)).copied().unwrap_or(0.0))
            .collect();
        let mut update = SceneUpdate::default();
        for (p, h) in setup.people.iter().zip(&held) {
            let mut e =
                entity(tn, MAP, format!("person/{}", p.id), vec![kv("id", &p.id), kv("held_reliability", h)]);
            e.cylinders.push(CylinderPrimitive {
                pose: Some(pose(p.position.x, p.position.y, 0.5 * settings.object_height, p.facing)),
                size: Some(v3(0.5, 0.5, settings.object_height)),
                bottom_scale: 1.0,
                top_scale: 1.0,
                color: Some(rgba(1.0 - h, 0.3 + 0.6 * h, 0.2, 0.9)),
            });
            e.arrows.push(ArrowPrimitive {
                pose: Some(pose(p.position.x, p.position.y, settings.object_height, p.facing)),
                shaft_length: 0.4,
                shaft_diameter: 0.04,
                head_length: 0.12,
                head_diameter: 0.1,
                color: Some(rgba(1.0, 1.0, 1.0, 0.9)),
            });
            e.texts.push(text(
                pose(p.position.x, p.position.y, settings.object_height + 0.3, 0.0),
                format!("{} {h:.2}", p.id),
            ));
            update.entities.push(e);
        }
        rec.log(topics::PEOPLE, tn, &update)?;
        let people: Vec<FieldPerson> =
            setup.people.iter().zip(&held).map(|(p, &h)| FieldPerson { held: h, ..p.clone() }).collect();
        let field = evaluate_into(&po, &kernel, &people, setup.w_s, std::mem::take(&mut buf));
        rec.log(topics::FIELD, tn, &field_grid(tn, &field))?;
        buf = field.values;
        let s = timestamp(tn);
        let message = serde_json::json!({
            "timestamp": {"sec": s.sec(), "nsec": s.nsec()},
            "t": t,
            "held": ids.iter().cloned().zip(held.iter().map(|&h| serde_json::json!(h))).collect::<serde_json::Map<String, serde_json::Value>>(),
        });
        rec.log_json(topics::HELD, tn, "actgraph.HeldReliability", &schema, &message)?;
    }
    Ok(rec)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timestamps_split_nanoseconds() {
        let t = timestamp(1_700_000_000_250_000_000);
        assert_eq!((t.sec(), t.nsec()), (1_700_000_000, 250_000_000));
    }

    #[test]
    fn a_box_is_recognised_and_a_triangle_is_not() {
        let sq = [Point::new(1.0, 1.0), Point::new(3.0, 1.0), Point::new(3.0, 2.0), Point::new(1.0, 2.0)];
        let (c, yaw, sx, sy) = rectangle(&sq).expect("a rectangle");
        assert!((c - Point::new(2.0, 1.5)).norm() < 1e-12 && yaw.abs() < 1e-12);
        assert!((sx - 2.0).abs() < 1e-12 && (sy - 1.0).abs() < 1e-12);
        assert!(rectangle(&sq[..3]).is_none());
        let skew = [Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(3.0, 1.0), Point::new(1.0, 1.0)];
        assert!(rectangle(&skew).is_none());
    }

    #[test]
    fn a_recording_counts_and_finishes() {
        let mut r = Recording::new().expect("a writer");
        r.log(topics::TF, 5, &transform(5, MAP, ODOM, 0.0, 0.0, 0.0, 0.0)).expect("logged");
        r.log(topics::TF, 6, &transform(6, ODOM, BASE_LINK, 1.0, 2.0, 0.0, 0.5)).expect("logged");
        assert_eq!(r.counts()[topics::TF], 2);
        let bytes = r.finish().expect("finished");
        let summary = mcap::Summary::read(&bytes).expect("readable").expect("a summary");
        let stats = summary.stats.expect("statistics");
        assert_eq!(stats.message_count, 2);
        assert_eq!((stats.message_start_time, stats.message_end_time), (5, 6));
    }
}
