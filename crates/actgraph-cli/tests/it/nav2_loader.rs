//! What the Nav2 Route Server's GeoJSON loader (`nav2_route`'s
//! `GeoJsonGraphFileLoader`, ROS 2 Jazzy and Kilted) reads from a route
//! graph, as a check: the problems it would refuse the file for, none when
//! it loads.
//!
//! * `features` is a list; a feature with a `Point` geometry is a node, one
//!   with a `LineString` or `MultiLineString` an edge, others are ignored;
//!   a graph without nodes or without edges is refused;
//! * a node has an unsigned integer `properties.id`, unique, and `[x, y]`
//!   coordinates; `frame` is a string when given;
//! * an edge has unsigned integer `id` (unique), `startid` and `endid`,
//!   both node ids; `cost` a number and `overridable` a boolean when given;
//!   its coordinates, when given, are lines of `[x, y]` points;
//! * `metadata` is an object of numbers, booleans, strings, arrays of
//!   those and nested objects (no null); `operations` an object or a list
//!   of objects with a string `type`, a `trigger` of `NODE`, `ON_ENTER` or
//!   `ON_EXIT`, and optional metadata.

use serde_json::Value;
use std::collections::BTreeSet;

/// The problems the loader would refuse `doc` for (empty: it loads).
pub(crate) fn problems(doc: &Value) -> Vec<String> {
    let mut out = Vec::new();
    let Some(features) = doc.get("features").and_then(Value::as_array) else {
        return vec!["top level: 'features' must be a list".to_string()];
    };
    let kind = |f: &Value| f.pointer("/geometry/type").and_then(Value::as_str).map(str::to_string);
    let nodes: Vec<(usize, &Value)> =
        features.iter().enumerate().filter(|(_, f)| kind(f).as_deref() == Some("Point")).collect();
    let edges: Vec<(usize, &Value)> = features
        .iter()
        .enumerate()
        .filter(|(_, f)| matches!(kind(f).as_deref(), Some("LineString" | "MultiLineString")))
        .collect();
    if nodes.is_empty() || edges.is_empty() {
        out.push(format!(
            "{} nodes and {} edges: the loader refuses an empty side",
            nodes.len(),
            edges.len()
        ));
    }
    let mut node_ids = BTreeSet::new();
    for (i, f) in &nodes {
        let at = format!("features[{i}] (node)");
        let props = f.get("properties");
        let Some(id) =
            props.and_then(|p| p.get("id")).and_then(Value::as_u64).filter(|&v| v <= u32::MAX.into())
        else {
            out.push(format!("{at}: properties.id must be an unsigned integer"));
            continue;
        };
        if !node_ids.insert(id) {
            out.push(format!("{at}: duplicate node id {id}"));
        }
        let c = f.pointer("/geometry/coordinates").and_then(Value::as_array);
        if !c.is_some_and(|c| c.len() >= 2 && c[0].is_number() && c[1].is_number()) {
            out.push(format!("{at}: geometry.coordinates must be [x, y]"));
        }
        let props = props.expect("checked");
        if props.get("frame").is_some_and(|v| !v.is_string()) {
            out.push(format!("{at}: frame must be a string"));
        }
        extras(props, &at, &mut out);
    }
    let mut edge_ids = BTreeSet::new();
    for (i, f) in &edges {
        let at = format!("features[{i}] (edge)");
        let Some(props) = f.get("properties").filter(|p| p.is_object()) else {
            out.push(format!("{at}: missing properties"));
            continue;
        };
        let uint = |k: &str| props.get(k).and_then(Value::as_u64).filter(|&v| v <= u32::MAX.into());
        for k in ["id", "startid", "endid"] {
            if uint(k).is_none() {
                out.push(format!("{at}: properties.{k} must be an unsigned integer"));
            }
        }
        if let Some(id) = uint("id")
            && !edge_ids.insert(id)
        {
            out.push(format!("{at}: duplicate edge id {id}"));
        }
        for k in ["startid", "endid"] {
            if let Some(n) = uint(k)
                && !node_ids.contains(&n)
            {
                out.push(format!("{at}: {k} {n} is not a node id"));
            }
        }
        if props.get("cost").is_some_and(|v| !v.is_number()) {
            out.push(format!("{at}: cost must be a number"));
        }
        if props.get("overridable").is_some_and(|v| !v.is_boolean()) {
            out.push(format!("{at}: overridable must be a boolean"));
        }
        extras(props, &at, &mut out);
        if let Some(c) = f.pointer("/geometry/coordinates") {
            let multi = kind(f).as_deref() == Some("MultiLineString");
            let line_ok = |l: &Value| {
                l.as_array().is_some_and(|pts| {
                    pts.iter().all(|q| {
                        q.as_array().is_some_and(|q| q.len() >= 2 && q[0].is_number() && q[1].is_number())
                    })
                })
            };
            let ok = if multi { c.as_array().is_some_and(|ls| ls.iter().all(line_ok)) } else { line_ok(c) };
            if !ok {
                out.push(format!("{at}: geometry.coordinates malformed"));
            }
        }
    }
    out
}

/// `metadata` and `operations` of a node or an edge.
fn extras(props: &Value, at: &str, out: &mut Vec<String>) {
    if let Some(m) = props.get("metadata") {
        metadata(m, at, out);
    }
    let Some(ops) = props.get("operations") else { return };
    let list: Vec<(String, &Value)> = match ops {
        Value::Object(m) => m.iter().map(|(k, v)| (k.clone(), v)).collect(),
        Value::Array(a) => a.iter().enumerate().map(|(k, v)| (k.to_string(), v)).collect(),
        _ => {
            out.push(format!("{at}: operations must be an object or a list"));
            return;
        }
    };
    for (k, op) in list {
        let w = format!("{at}.operations.{k}");
        if !op.is_object() {
            out.push(format!("{w}: an operation must be an object"));
            continue;
        }
        if !op.get("type").is_some_and(Value::is_string) {
            out.push(format!("{w}: missing string 'type'"));
        }
        if !matches!(op.get("trigger").and_then(Value::as_str), Some("NODE" | "ON_ENTER" | "ON_EXIT")) {
            out.push(format!("{w}: 'trigger' must be NODE, ON_ENTER or ON_EXIT"));
        }
        if let Some(m) = op.get("metadata") {
            metadata(m, &w, out);
        }
    }
}

fn metadata(m: &Value, at: &str, out: &mut Vec<String>) {
    let Some(map) = m.as_object() else {
        out.push(format!("{at}: metadata must be an object"));
        return;
    };
    for (k, v) in map {
        let w = format!("{at}.metadata.{k}");
        match v {
            Value::Object(_) => metadata(v, &w, out),
            Value::Array(a) => {
                for (i, e) in a.iter().enumerate() {
                    if !(e.is_number() || e.is_boolean() || e.is_string()) {
                        out.push(format!("{w}[{i}]: array elements must be numbers, booleans or strings"));
                    }
                }
            }
            Value::Null => out.push(format!("{w}: null is not a metadata value")),
            _ => {}
        }
    }
}

#[test]
fn a_small_graph_loads() {
    let doc = serde_json::json!({"features": [
        {"type": "Feature", "geometry": {"type": "Point", "coordinates": [0.0, 0.0]},
         "properties": {"id": 0, "frame": "map", "metadata": {"layer": 0, "tags": ["a", 1]}}},
        {"type": "Feature", "geometry": {"type": "Point", "coordinates": [1.0, 0.0]}, "properties": {"id": 1}},
        {"type": "Feature", "geometry": {"type": "MultiLineString", "coordinates": [[[0.0, 0.0], [1.0, 0.0]]]},
         "properties": {"id": 2, "startid": 0, "endid": 1, "cost": 1.0, "overridable": false,
                        "operations": {"open": {"type": "open_door", "trigger": "ON_ENTER"}}}}
    ]});
    assert_eq!(problems(&doc), Vec::<String>::new());
}

#[test]
fn what_the_loader_refuses_is_named() {
    let doc = serde_json::json!({"features": [
        {"geometry": {"type": "Point", "coordinates": [0.0, 0.0]}, "properties": {"id": 0}},
        {"geometry": {"type": "Point", "coordinates": [1.0]}, "properties": {"id": 0, "metadata": {"x": null}}},
        {"geometry": {"type": "LineString"}, "properties": {"id": 5, "startid": 0, "endid": 7, "cost": "1",
                      "operations": [{"type": "x", "trigger": "LATER"}]}},
        {"geometry": {"type": "LineString"}, "properties": {"id": -1, "startid": 0, "endid": 0}}
    ]});
    let p = problems(&doc).join("\n");
    for want in [
        "duplicate node id 0",
        "geometry.coordinates must be [x, y]",
        "metadata.x: null",
        "endid 7 is not a node id",
        "cost must be a number",
        "'trigger' must be NODE, ON_ENTER or ON_EXIT",
        "properties.id must be an unsigned integer",
    ] {
        assert!(p.contains(want), "{want:?} not in\n{p}");
    }
    assert_eq!(problems(&serde_json::json!({"features": []})).len(), 1, "no nodes, no edges");
    assert_eq!(problems(&serde_json::json!({})), ["top level: 'features' must be a list"]);
}
