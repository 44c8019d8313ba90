//! The ranges of the numbers in knowledge files, shared by the Chapter 2
//! and WDAG loaders so that both refuse the same values with the same
//! words (`docs/formats.md`, "ranges").
//!
//! A distance beyond [`MAX_ACTION_DISTANCE`] or a cost beyond
//! [`MAX_ACTION_COST`] is almost always a unit slip (millimetres, or a
//! "never" written as a huge number); both would only make the planner do
//! useless work, so they are bad input.

/// Largest distance an action record may give (`appropriate_distance`,
/// `keep_out`, `near.range`), in metres.
pub const MAX_ACTION_DISTANCE: f64 = 100.0;

/// Largest cost an action record may give, in metre-equivalents.
pub const MAX_ACTION_COST: f64 = 1.0e6;

/// `v` when it is a distance in [0, [`MAX_ACTION_DISTANCE`]] metres, else
/// the message for the field.
pub(crate) fn distance(v: f64) -> Result<f64, String> {
    within(v, MAX_ACTION_DISTANCE, " m")
}

/// `v` when it is a cost in [0, [`MAX_ACTION_COST`]], else the message for
/// the field.
pub(crate) fn cost(v: f64) -> Result<f64, String> {
    within(v, MAX_ACTION_COST, "")
}

fn within(v: f64, max: f64, unit: &str) -> Result<f64, String> {
    if v.is_finite() && (0.0..=max).contains(&v) {
        Ok(v)
    } else {
        Err(format!("must be a finite number in [0, {max}]{unit}, got {v}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ends_are_accepted_and_beyond_them_refused() {
        assert_eq!(distance(0.0), Ok(0.0));
        assert_eq!(distance(MAX_ACTION_DISTANCE), Ok(MAX_ACTION_DISTANCE));
        assert_eq!(cost(MAX_ACTION_COST), Ok(MAX_ACTION_COST));
        for bad in [-1e-9, 100.001, f64::NAN, f64::INFINITY, 1e300] {
            assert!(distance(bad).is_err(), "{bad}");
        }
        assert!(cost(1.0e6 + 1.0).is_err());
        assert!(cost(-0.5).unwrap_err().contains("[0, 1000000]"));
    }
}
