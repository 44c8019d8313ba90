//! The one way a figure becomes a PNG: its SVG rendered by `resvg`, text
//! shaped with the DejaVu Sans subset shipped in `fonts/` (no system fonts,
//! so the pixels are the same on every machine).

use resvg::tiny_skia;
use resvg::usvg::{self, fontdb};
use std::sync::{Arc, OnceLock};

/// DejaVu Sans (regular), subset; licence in `fonts/LICENSE`.
const SANS: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");
/// DejaVu Sans Bold, subset; licence in `fonts/LICENSE`.
const SANS_BOLD: &[u8] = include_bytes!("../fonts/DejaVuSans-Bold.ttf");

/// The family name of the shipped font.
pub(crate) const FAMILY: &str = "DejaVu Sans";

/// Why a figure could not be rendered to PNG.
#[derive(Debug, thiserror::Error)]
pub enum PngError {
    /// The SVG text did not parse (a bug of the figure code, not user input).
    #[error("the figure's SVG does not parse: {0}")]
    Svg(String),
    /// The figure has no area or is too large for one pixmap.
    #[error("the figure is {0} x {1} px, which cannot be rendered")]
    Size(u32, u32),
    /// PNG encoding failed.
    #[error("cannot encode the PNG: {0}")]
    Encode(String),
}

/// The font database with the shipped fonts only, built once.
fn fonts() -> Arc<fontdb::Database> {
    static DB: OnceLock<Arc<fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = fontdb::Database::new();
        db.load_font_data(SANS.to_vec());
        db.load_font_data(SANS_BOLD.to_vec());
        for set in [
            fontdb::Database::set_sans_serif_family,
            fontdb::Database::set_serif_family,
            fontdb::Database::set_monospace_family,
            fontdb::Database::set_cursive_family,
            fontdb::Database::set_fantasy_family,
        ] {
            set(&mut db, FAMILY);
        }
        Arc::new(db)
    })
    .clone()
}

/// Renders an SVG document (as written by this crate) to PNG bytes at its
/// own size times `scale` (1.0: one SVG unit is one pixel).
pub fn svg_to_png(svg: &str, scale: f32) -> Result<Vec<u8>, PngError> {
    let opts = usvg::Options { fontdb: fonts(), font_family: FAMILY.to_string(), ..Default::default() };
    let tree = usvg::Tree::from_str(svg, &opts).map_err(|e| PngError::Svg(e.to_string()))?;
    let size = tree.size();
    let (w, h) = ((size.width() * scale).ceil() as u32, (size.height() * scale).ceil() as u32);
    let mut pixmap = tiny_skia::Pixmap::new(w, h).ok_or(PngError::Size(w, h))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(&tree, tiny_skia::Transform::from_scale(scale, scale), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(|e| PngError::Encode(e.to_string()))
}

/// RGBA pixels (one row after another from the top) as PNG bytes, for
/// images embedded in a figure (`data:image/png;base64,...`).
pub(crate) fn rgba_png(width: u32, height: u32, rgba: Vec<u8>) -> Option<Vec<u8>> {
    // tiny-skia stores premultiplied colour: premultiply the straight RGBA.
    let premultiplied: Vec<u8> = rgba
        .chunks_exact(4)
        .flat_map(|p| {
            let a = u16::from(p[3]);
            let m = |c: u8| ((u16::from(c) * a + 127) / 255) as u8;
            [m(p[0]), m(p[1]), m(p[2]), p[3]]
        })
        .collect();
    let pixmap = tiny_skia::Pixmap::from_vec(premultiplied, tiny_skia::IntSize::from_wh(width, height)?)?;
    pixmap.encode_png().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Decodes a PNG written by [`svg_to_png`] to premultiplied RGBA.
    pub(crate) fn decode(png: &[u8]) -> tiny_skia::Pixmap {
        tiny_skia::Pixmap::decode_png(png).expect("a PNG")
    }

    fn dark_pixels(p: &tiny_skia::Pixmap, x0: u32, y0: u32, x1: u32, y1: u32) -> usize {
        let mut n = 0;
        for y in y0..y1 {
            for x in x0..x1 {
                let c = p.pixel(x, y).expect("inside");
                if u32::from(c.red()) + u32::from(c.green()) + u32::from(c.blue()) < 300 {
                    n += 1;
                }
            }
        }
        n
    }

    #[test]
    fn text_is_drawn_with_the_shipped_font() {
        let with = r##"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="40" font-family="Helvetica, Arial, sans-serif"><text x="10" y="28" font-size="20" fill="#000000">Title 1 m</text></svg>"##;
        let without = r#"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="40"></svg>"#;
        let a = decode(&svg_to_png(with, 1.0).unwrap());
        let b = decode(&svg_to_png(without, 1.0).unwrap());
        assert_eq!((a.width(), a.height()), (200, 40));
        // The title box holds glyph pixels; the empty figure none.
        assert!(dark_pixels(&a, 10, 8, 120, 32) > 100, "no text in the PNG");
        assert_eq!(dark_pixels(&b, 0, 0, 200, 40), 0);
        // Bold text is wider than regular text (the bold face is loaded).
        let bold = with.replace("fill=", "font-weight=\"bold\" fill=");
        let c = decode(&svg_to_png(&bold, 1.0).unwrap());
        assert!(dark_pixels(&c, 0, 0, 200, 40) > dark_pixels(&a, 0, 0, 200, 40));
    }

    #[test]
    fn scale_multiplies_the_size_and_output_is_deterministic() {
        let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" width="30" height="20"><rect x="5" y="5" width="10" height="10" fill="#ff0000"/></svg>"##;
        let png = svg_to_png(svg, 2.0).unwrap();
        let p = decode(&png);
        assert_eq!((p.width(), p.height()), (60, 40));
        let c = p.pixel(20, 20).unwrap();
        assert_eq!((c.red(), c.green(), c.blue()), (255, 0, 0));
        assert_eq!(png, svg_to_png(svg, 2.0).unwrap());
    }

    #[test]
    fn broken_svg_is_an_error() {
        assert!(matches!(svg_to_png("<svg", 1.0), Err(PngError::Svg(_))));
    }

    #[test]
    fn embedded_pixels_round_trip() {
        let png = rgba_png(2, 1, vec![255, 0, 0, 255, 0, 0, 0, 0]).unwrap();
        let p = decode(&png);
        assert_eq!(p.pixel(0, 0).unwrap().red(), 255);
        assert_eq!(p.pixel(1, 0).unwrap().alpha(), 0);
        assert!(rgba_png(0, 1, vec![]).is_none());
    }
}
