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
    /// How the plan figure arranges its panels (the graph figure has one).
    pub layout: Layout,
}

/// How the plan figure arranges its per-layer panels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Layout {
    /// Rows of one to three panels, the scale lowered so that the whole
    /// figure is at most [`GRID_WIDTH`] pixels wide (readable at that width).
    #[default]
    Grid,
    /// All panels in one row at the asked scale (wide for many layers).
    Row,
}

impl Layout {
    /// The layout of a name (`grid`, `row`).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "grid" => Some(Self::Grid),
            "row" => Some(Self::Row),
            _ => None,
        }
    }

    /// The layout's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Grid => "grid",
            Self::Row => "row",
        }
    }
}

/// The largest width of a plan figure in the grid layout, pixels.
pub const GRID_WIDTH: f64 = 1200.0;

/// The default scale, pixels per metre.
pub const DEFAULT_PIXELS_PER_METRE: f64 = 80.0;

/// The largest width (and height) of one panel's map area, pixels.
pub const MAX_PANEL_PIXELS: f64 = 2400.0;

impl Default for FigureOptions {
    fn default() -> Self {
        Self { pixels_per_metre: DEFAULT_PIXELS_PER_METRE, title: None, layout: Layout::Grid }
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
        let bad = FigureOptions { pixels_per_metre: -1.0, ..Default::default() };
        assert_eq!(bad.effective_ppm(1.0, 1.0), 80.0);
    }

    #[test]
    fn layouts_have_names() {
        for l in [Layout::Grid, Layout::Row] {
            assert_eq!(Layout::from_name(l.name()), Some(l));
        }
        assert_eq!(Layout::from_name("column"), None);
    }
}
