//! Thresholds and rules of the scene graph, with the documented defaults
//! (`docs/wdag.md`).

/// How the distance between two objects is measured for `around` and
/// `beside`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DistanceRule {
    /// The gap between the two shapes (0 when they touch or overlap). The
    /// default: a person standing 0.3 m from the long side of a 1.2 m table
    /// is `beside` it although the table's centre is 0.9 m away.
    #[default]
    Boundary,
    /// The distance between the two poses (the shapes' reference points).
    Centre,
}

/// A half-open distance interval `[min, max)` in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DistanceBand {
    /// Smallest distance in the band (inclusive).
    pub min: f64,
    /// Largest distance in the band (exclusive).
    pub max: f64,
}

impl DistanceBand {
    /// A band `[min, max)`.
    pub const fn new(min: f64, max: f64) -> Self {
        Self { min, max }
    }

    /// Whether `d` lies in the band.
    pub fn contains(&self, d: f64) -> bool {
        d >= self.min && d < self.max
    }
}

/// Settings of the scene graph. The defaults are the dissertation's
/// (Fig. 3.2) where it gives a value and the project's choice otherwise;
/// `docs/wdag.md` lists them.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneGraphSettings {
    /// How `around` / `beside` distances are measured (default: boundary).
    pub distance: DistanceRule,
    /// The `beside` band (default [0.0, 1.0) m).
    pub beside: DistanceBand,
    /// The `around` band (default [1.0, 2.0) m).
    pub around: DistanceBand,
    /// Labels of objects that other objects stand `on` when their centre
    /// is inside the supporter's shape (default table, desk, shelf,
    /// counter).
    pub support_labels: Vec<String>,
    /// Labels of objects that other objects are `in` when their centre is
    /// inside the container's shape (default box, basket, bin, drawer,
    /// cabinet).
    pub container_labels: Vec<String>,
    /// Only objects whose circumscribed radius is at most this stand on or
    /// in something by geometry (default 0.2 m: bottles and cups, not
    /// chairs pushed under a table).
    pub max_item_radius: f64,
    /// Names of the robot subsystems that hold objects (default
    /// `manipulator`). The first one the robot has holds `robot.holding`;
    /// each gets `free` when it holds nothing.
    pub grippers: Vec<String>,
    /// Grid of the position tolerance of world-state equality, metres
    /// (default 0.05 m): two positions are equal when they round to the
    /// same cell.
    pub pose_grid: f64,
    /// Grid of the heading tolerance of world-state equality, radians
    /// (default 5°); the heading of a circle is ignored.
    pub yaw_grid: f64,
}

impl Default for SceneGraphSettings {
    fn default() -> Self {
        Self {
            distance: DistanceRule::Boundary,
            beside: DistanceBand::new(0.0, 1.0),
            around: DistanceBand::new(1.0, 2.0),
            support_labels: ["table", "desk", "shelf", "counter"].map(String::from).to_vec(),
            container_labels: ["box", "basket", "bin", "drawer", "cabinet"].map(String::from).to_vec(),
            max_item_radius: 0.2,
            grippers: vec!["manipulator".to_string()],
            pose_grid: 0.05,
            yaw_grid: 5f64.to_radians(),
        }
    }
}

impl SceneGraphSettings {
    /// Checks the values; the error names the option and what is wrong.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        for (name, b) in [("beside", self.beside), ("around", self.around)] {
            if !(b.min.is_finite() && b.max.is_finite() && b.min >= 0.0 && b.min <= b.max) {
                return Err((name, format!("needs finite 0 <= min <= max, got [{}, {})", b.min, b.max)));
            }
        }
        for (name, v) in [
            ("pose_grid", self.pose_grid),
            ("yaw_grid", self.yaw_grid),
            ("max_item_radius", self.max_item_radius),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err((name, format!("must be a finite number > 0, got {v}")));
            }
        }
        Ok(())
    }

    /// The largest distance that gives any relation (for broad-phase skips).
    pub(crate) fn reach(&self) -> f64 {
        self.beside.max.max(self.around.max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_documented_ones() {
        let o = SceneGraphSettings::default();
        assert_eq!(o.distance, DistanceRule::Boundary);
        assert!(o.beside.contains(0.0) && !o.beside.contains(1.0));
        assert!(o.around.contains(1.0) && !o.around.contains(2.0));
        assert!(o.validate().is_ok());
        assert_eq!(o.reach(), 2.0);
        let bad = SceneGraphSettings { pose_grid: 0.0, ..SceneGraphSettings::default() };
        assert_eq!(bad.validate().unwrap_err().0, "pose_grid");
        let bad = SceneGraphSettings { around: DistanceBand::new(2.0, 1.0), ..SceneGraphSettings::default() };
        assert_eq!(bad.validate().unwrap_err().0, "around");
    }
}
