//! Settings of the movement-graph construction, with the defaults used
//! throughout (documented in `docs/gvd.md`).

use serde::{Deserialize, Serialize};

/// Where the GVD of a map comes from ([`MovementSettings::map_gvd`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MapGvd {
    /// The ridge of the map's distance transform (feature transform),
    /// for a set whose only obstacles are the map's cells; other sets use
    /// the samples.
    #[default]
    Ridge,
    /// The Voronoi diagram of the boundary samples, always.
    Samples,
}

/// How the movement action possibility graph is built.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MovementSettings {
    /// Spacing of the boundary samples (Voronoi sites), metres.
    pub sample_spacing: f64,
    /// A Voronoi edge belongs to the GVD when the two sites it separates are
    /// farther apart than this many sample spacings (edges between
    /// neighbouring samples of one boundary are the "hairs" of a sampled
    /// Voronoi diagram, not the skeleton). Clamped below `sqrt 2` footprint radii.
    pub gvd_site_separation: f64,
    /// Douglas-Peucker tolerance when simplifying GVD chains, metres.
    pub chain_tolerance: f64,
    /// Longest straight piece kept when simplifying a chain, metres.
    pub max_chain_segment: f64,
    /// Dead-end GVD branches shorter than this are pruned, metres.
    pub prune_length: f64,
    /// On maps, dead ends shorter than this many cells are pruned too.
    pub map_prune_cells: f64,
    /// How the GVD of a map without other obstacles is found: from the
    /// ridge of the map's distance transform (the default, linear in the
    /// map's cells) or, as for every other obstacle set, from the Voronoi
    /// diagram of boundary samples (see `docs/gvd.md`).
    pub map_gvd: MapGvd,
    /// Extra distance (metres) of the nodes around obstacle corners and
    /// discs beyond the footprint radius (and the numerical
    /// [`crate::movement::CORNER_EPSILON`]); 0 (the default) puts them where
    /// the exact shortest path passes. A negative value disables them.
    /// (Until 2026-12 the default was 0.02; a value given in a settings
    /// file keeps its meaning.)
    pub corner_margin: f64,
    /// Spacing of the nodes around discs, metres.
    pub corner_spacing: f64,
    /// Largest angle (radians) one piece of a grown polygon corner covers.
    pub corner_arc_step: f64,
    /// Start and goal are linked to every visible node among this many nearest.
    pub link_k: usize,
    /// Add Delaunay shortcut edges between nodes.
    pub delaunay_shortcuts: bool,
    /// Execution positions of one action closer than this (metres) to an
    /// earlier one are merged into it (eq. 2.3 gives one per reachable
    /// node, and nodes around an obstacle are dense).
    pub action_position_spacing: f64,
    /// When the footprint does not fit at an eq. 2.3 execution pose, the
    /// pose is turned about its target (keeping its distance and facing the
    /// target) by up to this arc length (metres) each way, in steps of
    /// `action_position_spacing`, and the nearest free pose is used. 0 keeps
    /// the dissertation's rule (reject the pose).
    pub position_slide: f64,
    /// A posterior layer's movement graph is the prior one completed by a
    /// local graph around the removed objects, in their boxes grown by the
    /// footprint radius and this margin (metres).
    pub patch_margin: f64,
    /// When that window covers more than this fraction of the extent, the
    /// posterior graph is built from scratch instead.
    pub patch_max_fraction: f64,
    /// Place the actions of posterior layers too. ASTRON expands one level
    /// of state change, so they are never used by a plan; they only show in
    /// figures (`graph --svg`).
    pub posterior_actions: bool,
    /// Actions with an action model: how they are placed (from the field
    /// of their target person or group) and costed (`docs/hri.md`).
    pub action_models: crate::action_model::ActionModelSettings,
}

impl Default for MovementSettings {
    fn default() -> Self {
        Self {
            sample_spacing: 0.10,
            gvd_site_separation: 2.0,
            chain_tolerance: 0.05,
            max_chain_segment: 1.0,
            prune_length: 0.25,
            map_prune_cells: 10.0,
            map_gvd: MapGvd::Ridge,
            corner_margin: 0.0,
            corner_spacing: 0.35,
            corner_arc_step: std::f64::consts::PI / 8.0,
            link_k: 10,
            delaunay_shortcuts: true,
            action_position_spacing: 0.1,
            position_slide: 0.5,
            patch_margin: 0.6,
            patch_max_fraction: 0.5,
            posterior_actions: false,
            action_models: crate::action_model::ActionModelSettings::default(),
        }
    }
}
