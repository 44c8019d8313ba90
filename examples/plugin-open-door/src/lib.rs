//! `open_door`: an action plugin written outside actgraph's built-ins, with
//! nothing but the `actgraph` crate.
//!
//! A door is an object whose shape is its closed leaf, a box `[width,
//! thickness]` centred on the doorway and turned by the door's yaw. Opening
//! it swings the leaf 90° about its hinge (the leaf's end at local `-x`)
//! towards local `+y`: the door's state becomes `open` with the open
//! leaf's shape. The builder switches the closed leaf off, adds the open
//! one and patches the movement graph locally; one search then decides
//! whether opening the door is worth its cost.
//!
//! All the plugin writes is its veto (only closed doors with a box leaf
//! open) and its effect; where the robot stands (eq. 2.3, at the record's
//! distance from the leaf) and the cost come from the knowledge record.

use actgraph::{ActionPlugin, MatchContext, ObjectState, Shape, StateChange};

/// The name of the state an opened door is in.
pub const OPEN: &str = "open";

/// Opens a closed door.
#[derive(Debug, Default, Clone, Copy)]
pub struct OpenDoor;

/// The open leaf of a closed leaf `[width, thickness]`, in the door's own
/// frame: the leaf turned 90° about its hinge at `(-width / 2, 0)`, lying
/// from the hinge along `+y`.
pub fn open_leaf(width: f64, thickness: f64) -> Shape {
    let (x0, t) = (-width / 2.0, thickness / 2.0);
    Shape::Polygon(vec![[x0 - t, 0.0], [x0 + t, 0.0], [x0 + t, width], [x0 - t, width]])
}

impl ActionPlugin for OpenDoor {
    /// Only a door that is still closed, with a box leaf.
    fn allows(&self, ctx: &MatchContext<'_>) -> bool {
        let target = ctx.target();
        ctx.state.object_state(target).is_none() && matches!(ctx.state.shape(target), Some(Shape::Box(_)))
    }

    /// The effect is the plugin's own (a new shape), not the record's.
    fn follows_record(&self) -> bool {
        false
    }

    /// The door is `open`, with the open leaf as its shape.
    fn effect(&self, ctx: &MatchContext<'_>, mut declared: StateChange) -> StateChange {
        if let Some(Shape::Box([w, t])) = ctx.state.shape(ctx.target()) {
            let state = ObjectState::with_shape(OPEN, open_leaf(*w, *t));
            declared.states.push((ctx.target(), state));
        }
        declared
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_open_leaf_starts_at_the_hinge_and_is_as_long_as_the_door_is_wide() {
        let Shape::Polygon(v) = open_leaf(1.0, 0.05) else { panic!("a polygon") };
        assert_eq!(v.len(), 4);
        let xs: Vec<f64> = v.iter().map(|p| p[0]).collect();
        let ys: Vec<f64> = v.iter().map(|p| p[1]).collect();
        assert!(xs.iter().all(|x| (x + 0.5).abs() <= 0.025 + 1e-12));
        assert_eq!(ys.iter().cloned().fold(f64::MIN, f64::max), 1.0);
        assert!(open_leaf(1.0, 0.05).validate().is_ok());
    }
}
