//! Options shared by all figures.

/// Options shared by all figures.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureOptions {
    /// Scale of the map in pixels per metre (default 80). It is lowered so
    /// that one panel is at most [`MAX_PANEL_PIXELS`] wide (and tall); a
    /// non-finite or non-positive value means the default.
    pub pixels_per_metre: f64,
    /// The figure's title; `None` gives a default naming the scene.
    pub title: Option<String>,
}

/// The default scale, pixels per metre.
pub const DEFAULT_PIXELS_PER_METRE: f64 = 80.0;

/// The largest width (and height) of one panel's map area, pixels.
pub const MAX_PANEL_PIXELS: f64 = 2400.0;

impl Default for FigureOptions {
    fn default() -> Self {
        Self { pixels_per_metre: DEFAULT_PIXELS_PER_METRE, title: None }
    }
}

impl FigureOptions {
    /// The scale to draw a `width x height` metre view at: the asked one,
    /// lowered to fit [`MAX_PANEL_PIXELS`].
    pub(crate) fn effective_ppm(&self, width: f64, height: f64) -> f64 {
        let asked = if self.pixels_per_metre.is_finite() && self.pixels_per_metre > 0.0 {
            self.pixels_per_metre
        } else {
            DEFAULT_PIXELS_PER_METRE
        };
        let side = width.max(height);
        if side.is_finite() && side > 0.0 { asked.min(MAX_PANEL_PIXELS / side) } else { asked }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_is_clamped_to_the_panel_limit() {
        let o = FigureOptions::default();
        assert_eq!(o.effective_ppm(10.0, 10.0), 80.0);
        assert_eq!(o.effective_ppm(60.0, 10.0), 40.0);
        assert_eq!(o.effective_ppm(10.0, 120.0), 20.0);
        let bad = FigureOptions { pixels_per_metre: -1.0, title: None };
        assert_eq!(bad.effective_ppm(1.0, 1.0), 80.0);
    }
}
