//! Resource limits: caps on how much work an accepted input may ask for, so
//! that a scene that is wrong in size is refused with a message instead of
//! ending in an out-of-memory abort.
//!
//! Every cap has a default ([`Limits::default`]) and can be raised (or
//! lowered) by the scene's optional `limits` block
//! (`"limits": {"max_objects": 5000}`, [`LimitOverrides`]) and by overrides
//! given outside the scene, which win over the scene's
//! ([`crate::load_scene_with_limits`]). `docs/formats.md` lists the caps and
//! `docs/performance.md` what the largest default inputs cost.
//!
//! Where each cap is enforced:
//! * `max_objects`: scene load, for `objects` and for `obstacles`;
//! * `max_map_pixels`: the ROS map image, before it is decoded;
//! * `max_grid_cells`: the HRI field grid, before it is allocated;
//! * `max_world_states`, `max_graph_nodes`: read here and carried on the
//!   [`crate::Scene`] for the graph builder.

use serde::Deserialize;

/// Default cap on the cells of the HRI potential field grid: 4 000 000
/// (a 100 m x 100 m area at 0.05 m).
pub const DEFAULT_MAX_GRID_CELLS: usize = 4_000_000;
/// Default cap on the number of `objects` (and, separately, of `obstacles`).
pub const DEFAULT_MAX_OBJECTS: usize = 1_000;
/// Default cap on the pixels of a ROS map image: 16 000 000 (4000 x 4000,
/// 200 m x 200 m at 0.05 m).
pub const DEFAULT_MAX_MAP_PIXELS: usize = 16_000_000;
/// Default cap on the world states whose layer the world-state search
/// builds (the goal-directed search's budget; the breadth-first search's
/// bound on layers).
pub const DEFAULT_MAX_WORLD_STATES: usize = 20_000;
/// Default cap on the nodes of the action graph, all layers together.
pub const DEFAULT_MAX_GRAPH_NODES: usize = 1_000_000;

/// The caps in force for one scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Cells of the HRI potential field grid (`hri.grid_resolution` over the area).
    pub max_grid_cells: usize,
    /// Entries of `objects`; entries of `obstacles` are capped by the same number.
    pub max_objects: usize,
    /// Pixels (width x height) of the ROS map image.
    pub max_map_pixels: usize,
    /// World states (layers) of the WDAG.
    pub max_world_states: usize,
    /// Nodes of the action graph, all layers together.
    pub max_graph_nodes: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_grid_cells: DEFAULT_MAX_GRID_CELLS,
            max_objects: DEFAULT_MAX_OBJECTS,
            max_map_pixels: DEFAULT_MAX_MAP_PIXELS,
            max_world_states: DEFAULT_MAX_WORLD_STATES,
            max_graph_nodes: DEFAULT_MAX_GRAPH_NODES,
        }
    }
}

/// The names of the caps, as written in the `limits` block.
pub const LIMIT_NAMES: [&str; 5] =
    ["max_grid_cells", "max_objects", "max_map_pixels", "max_world_states", "max_graph_nodes"];

impl Limits {
    /// These limits with every cap `overrides` gives replaced.
    pub fn overridden(&self, overrides: &LimitOverrides) -> Self {
        Self {
            max_grid_cells: overrides.max_grid_cells.unwrap_or(self.max_grid_cells),
            max_objects: overrides.max_objects.unwrap_or(self.max_objects),
            max_map_pixels: overrides.max_map_pixels.unwrap_or(self.max_map_pixels),
            max_world_states: overrides.max_world_states.unwrap_or(self.max_world_states),
            max_graph_nodes: overrides.max_graph_nodes.unwrap_or(self.max_graph_nodes),
        }
    }

    /// The value of the cap called `name` (one of [`LIMIT_NAMES`]).
    pub fn get(&self, name: &str) -> Option<usize> {
        match name {
            "max_grid_cells" => Some(self.max_grid_cells),
            "max_objects" => Some(self.max_objects),
            "max_map_pixels" => Some(self.max_map_pixels),
            "max_world_states" => Some(self.max_world_states),
            "max_graph_nodes" => Some(self.max_graph_nodes),
            _ => None,
        }
    }

    /// Checks `count` (of `what`, e.g. "objects") against the cap `name`;
    /// the error message says which limit and how to raise it.
    pub fn check(&self, name: &str, count: usize, what: &str) -> Result<(), String> {
        let cap = self.get(name).ok_or_else(|| format!("unknown limit '{name}'"))?;
        if count <= cap { Ok(()) } else { Err(exceeded_message(name, cap, count, what)) }
    }
}

/// The message for `count` `what` above the cap `name` = `cap`: which limit,
/// and how to raise it.
pub fn exceeded_message(name: &str, cap: usize, count: usize, what: &str) -> String {
    format!(
        "{count} {what} exceed the limit {name} = {cap}; raise it with \"limits\": {{\"{name}\": N}} \
         in the scene file, or --limit {name}=N on the command line"
    )
}

/// Caps given explicitly: the scene's `limits` block as written, or
/// overrides from outside the scene. A missing cap keeps the value below it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitOverrides {
    /// See [`Limits::max_grid_cells`].
    #[serde(default)]
    pub max_grid_cells: Option<usize>,
    /// See [`Limits::max_objects`].
    #[serde(default)]
    pub max_objects: Option<usize>,
    /// See [`Limits::max_map_pixels`].
    #[serde(default)]
    pub max_map_pixels: Option<usize>,
    /// See [`Limits::max_world_states`].
    #[serde(default)]
    pub max_world_states: Option<usize>,
    /// See [`Limits::max_graph_nodes`].
    #[serde(default)]
    pub max_graph_nodes: Option<usize>,
}

impl LimitOverrides {
    /// Sets one cap from `NAME=VALUE` (`max_objects=5000`), as a command-line
    /// option would give it. The value is a whole number of at least 1.
    pub fn set_assignment(&mut self, assignment: &str) -> Result<(), String> {
        let (name, value) = assignment
            .split_once('=')
            .ok_or_else(|| format!("expected NAME=VALUE (e.g. max_objects=5000), got '{assignment}'"))?;
        let (name, value) = (name.trim(), value.trim());
        let v: usize = value
            .replace('_', "")
            .parse()
            .map_err(|_| format!("{name}: expected a whole number, got '{value}'"))?;
        self.set(name, v)
    }

    /// Sets the cap `name` (one of [`LIMIT_NAMES`]) to `value` (at least 1).
    pub fn set(&mut self, name: &str, value: usize) -> Result<(), String> {
        if value == 0 {
            return Err(format!("{name}: must be at least 1"));
        }
        let slot = match name {
            "max_grid_cells" => &mut self.max_grid_cells,
            "max_objects" => &mut self.max_objects,
            "max_map_pixels" => &mut self.max_map_pixels,
            "max_world_states" => &mut self.max_world_states,
            "max_graph_nodes" => &mut self.max_graph_nodes,
            _ => return Err(format!("unknown limit '{name}', known: {}", LIMIT_NAMES.join(", "))),
        };
        *slot = Some(value);
        Ok(())
    }

    /// The first cap given as 0, by name (a cap must be at least 1).
    pub fn first_zero(&self) -> Option<&'static str> {
        let values = [
            self.max_grid_cells,
            self.max_objects,
            self.max_map_pixels,
            self.max_world_states,
            self.max_graph_nodes,
        ];
        LIMIT_NAMES.iter().zip(values).find(|(_, v)| *v == Some(0)).map(|(n, _)| *n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_replace_only_what_they_give() {
        let o = LimitOverrides { max_objects: Some(7), ..Default::default() };
        let l = Limits::default().overridden(&o);
        assert_eq!(l.max_objects, 7);
        assert_eq!(l.max_grid_cells, DEFAULT_MAX_GRID_CELLS);
        assert_eq!(l.max_map_pixels, DEFAULT_MAX_MAP_PIXELS);
    }

    #[test]
    fn assignments_are_parsed_and_checked() {
        let mut o = LimitOverrides::default();
        o.set_assignment("max_grid_cells=9_000_000").unwrap();
        assert_eq!(o.max_grid_cells, Some(9_000_000));
        o.set_assignment(" max_world_states = 3 ").unwrap();
        assert_eq!(o.max_world_states, Some(3));
        assert!(o.set_assignment("max_objects").unwrap_err().contains("NAME=VALUE"));
        assert!(o.set_assignment("max_objects=-1").unwrap_err().contains("whole number"));
        assert!(o.set_assignment("max_objects=0").unwrap_err().contains("at least 1"));
        let e = o.set_assignment("max_object=5").unwrap_err();
        assert!(e.contains("unknown limit 'max_object'") && e.contains("max_objects"), "{e}");
        assert_eq!(o.max_objects, None);
    }

    #[test]
    fn the_message_names_the_limit_and_how_to_raise_it() {
        let e = Limits::default().check("max_objects", 1001, "objects").unwrap_err();
        assert!(e.contains("1001 objects exceed the limit max_objects = 1000"), "{e}");
        assert!(e.contains(r#""limits": {"max_objects": N}"#), "{e}");
        assert!(Limits::default().check("max_objects", 1000, "objects").is_ok());
    }

    #[test]
    fn every_name_is_known() {
        let l = Limits::default();
        for n in LIMIT_NAMES {
            assert!(l.get(n).is_some(), "{n}");
            assert!(LimitOverrides::default().set(n, 1).is_ok(), "{n}");
        }
        let zero = LimitOverrides { max_map_pixels: Some(0), ..Default::default() };
        assert_eq!(zero.first_zero(), Some("max_map_pixels"));
    }
}
