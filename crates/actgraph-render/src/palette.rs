//! Colours: a fixed palette for common object labels (others by a stable
//! hash of the label), node kinds, edge kinds, action labels and the
//! highlighted path.

use actgraph_builder::{EdgeKind, NodeKind};

/// Fixed colours of well-known object labels (lower case).
const LABELS: &[(&str, &str)] = &[
    ("person", "#f28e2b"),
    ("chair", "#4e79a7"),
    ("table", "#9c755f"),
    ("bottle", "#59a14f"),
    ("desk", "#b07aa1"),
    ("cup", "#76b7b2"),
    ("sofa", "#edc948"),
    ("couch", "#edc948"),
    ("shelf", "#8c8c5a"),
    ("door", "#bab0ac"),
    ("box", "#d4a373"),
    ("plant", "#2e8b57"),
];

/// Colours for labels that are not in [`LABELS`], picked by hash.
const EXTRA: &[&str] = &[
    "#e15759", "#17becf", "#bcbd22", "#8c564b", "#e377c2", "#7f7f7f", "#6b6ecf", "#ff9da7", "#637939",
    "#9467bd", "#ad494a", "#3182bd",
];

/// Colours of action labels (by hash), distinct from the movement blues.
const ACTIONS: &[&str] =
    &["#e15759", "#b07aa1", "#f28e2b", "#59a14f", "#edc948", "#ff9da7", "#17becf", "#9c755f"];

/// Fill of plain obstacles (polygons without semantics) and occupied cells.
pub(crate) const OBSTACLE: &str = "#8a8a8a";
/// Fill of unknown map cells.
pub(crate) const UNKNOWN: &str = "#d9d9d9";
/// The room's wall.
pub(crate) const WALL: &str = "#404040";
/// The highlighted strategy's path.
pub(crate) const PATH: &str = "#d62728";
/// The start (robot footprint).
pub(crate) const START: &str = "#2ca02c";
/// The goal marker.
pub(crate) const GOAL: &str = "#ffbf00";
/// Text.
pub(crate) const TEXT: &str = "#222222";

/// A stable 64-bit FNV-1a hash (the same on every platform and run).
pub(crate) fn stable_hash(s: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.as_bytes() {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn pick<'a>(table: &'a [&'a str], key: &str) -> &'a str {
    table[(stable_hash(key) % table.len() as u64) as usize]
}

/// The colour of an object label (case-insensitive).
pub(crate) fn label_color(label: &str) -> &'static str {
    let lower = label.to_ascii_lowercase();
    LABELS.iter().find(|(l, _)| *l == lower).map(|(_, c)| *c).unwrap_or_else(|| pick(EXTRA, &lower))
}

/// The colour of an action label.
pub(crate) fn action_color(action: &str) -> &'static str {
    pick(ACTIONS, action)
}

/// The colour of a node dot.
pub(crate) fn node_color(kind: NodeKind) -> &'static str {
    match kind {
        NodeKind::Gvd => "#1f3b73",
        NodeKind::Corner => "#2a9d8f",
        NodeKind::Start => START,
        NodeKind::Goal => "#c48f00",
        NodeKind::ActionPosition => "#8e44ad",
    }
}

/// The name of a node kind as in the graph's JSON.
pub(crate) fn node_kind_name(kind: NodeKind) -> &'static str {
    match kind {
        NodeKind::Gvd => "gvd",
        NodeKind::Corner => "corner",
        NodeKind::Start => "start",
        NodeKind::Goal => "goal",
        NodeKind::ActionPosition => "action_position",
    }
}

/// Stroke colour, width (px) and dash pattern of a movement edge kind.
pub(crate) fn edge_style(kind: EdgeKind) -> (&'static str, f64, Option<&'static str>) {
    match kind {
        EdgeKind::Gvd => ("#2f4f8f", 1.3, None),
        EdgeKind::Shortcut => ("#9fc3e7", 0.8, None),
        EdgeKind::Link => ("#6a9a5b", 0.9, Some("3 2")),
        EdgeKind::Action => ("#e15759", 1.6, Some("5 2")),
        EdgeKind::Arrival => ("#9a9a9a", 0.6, Some("1 2")),
    }
}

/// The name of an edge kind as in the graph's JSON.
pub(crate) fn edge_kind_name(kind: EdgeKind) -> &'static str {
    match kind {
        EdgeKind::Gvd => "gvd",
        EdgeKind::Shortcut => "shortcut",
        EdgeKind::Link => "link",
        EdgeKind::Action => "action",
        EdgeKind::Arrival => "arrival",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_labels_have_fixed_colours() {
        assert_eq!(label_color("person"), "#f28e2b");
        assert_eq!(label_color("Chair"), "#4e79a7");
        assert_eq!(label_color("table"), "#9c755f");
        assert_eq!(label_color("bottle"), "#59a14f");
        assert_eq!(label_color("desk"), "#b07aa1");
    }

    #[test]
    fn hashed_colours_are_stable() {
        // FNV-1a reference values: the hash must not change between runs,
        // platforms or Rust versions.
        assert_eq!(stable_hash(""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(stable_hash("a"), 0xaf63_dc4c_8601_ec8c);
        let c = label_color("refrigerator");
        for _ in 0..10 {
            assert_eq!(label_color("refrigerator"), c);
        }
        assert!(EXTRA.contains(&c));
        assert_eq!(action_color("remove_object"), action_color("remove_object"));
        assert!(ACTIONS.contains(&action_color("speak")));
    }

    #[test]
    fn different_labels_usually_differ() {
        let labels = ["lamp", "tv", "bin", "bed", "fridge", "oven", "robot", "cart"];
        let mut colours: Vec<&str> = labels.iter().map(|l| label_color(l)).collect();
        colours.sort_unstable();
        colours.dedup();
        assert!(colours.len() >= 4, "{colours:?}");
    }
}
