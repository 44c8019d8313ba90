//! ROS map_server / Nav2 `map_io` occupancy maps: a YAML metadata file and
//! the PGM or PNG image it names, decoded into an [`OccupancyGrid`].
//!
//! # YAML
//! The fields are those of map_server:
//! * `image`: the image file, relative to the YAML file's folder, or absolute.
//! * `resolution`: metres per pixel, in `[0.001, 10]`
//!   ([`MIN_MAP_RESOLUTION`], [`MAX_MAP_RESOLUTION`]).
//! * `origin`: `[x, y, yaw]`, the pose of the lower-left corner of the
//!   lower-left pixel; `x`, `y` within the scene's coordinate range
//!   (±[`crate::load::MAX_COORDINATE`] m, and so must be the whole map),
//!   `yaw` within ±2π. The yaw is honoured (the grid is turned by it), as
//!   Nav2 does; ROS 1 consumers often ignore it.
//! * `negate`: `0`/`1` or `false`/`true`.
//! * `occupied_thresh`, `free_thresh`: in `[0, 1]`, with
//!   `free_thresh <= occupied_thresh`.
//! * `mode` (optional): `trinary` (the default), `scale` or `raw`.
//!
//! All fields but `mode` are required, as in map_server. Other keys (and
//! comments) are ignored, since real maps carry them.
//!
//! # Image
//! PGM (binary `P5` and ascii `P2`, and the other Netpbm kinds the `image`
//! crate reads) and PNG: grey, grey + alpha, RGB and RGBA. A pixel's value `v`
//! is the average of its colour channels (as map_server and Nav2 do, not a
//! luminance); alpha is ignored. 8-bit samples are used as they are; 16-bit
//! images are first reduced to 8 bits, and a PGM with a `maxval` other than
//! 255 is stretched to `0..=255` by the decoder. The image may have at most
//! `max_map_pixels` pixels ([`crate::Limits`], 16 000 000 by default), read
//! from its header before anything is decoded, and the decoder may allocate
//! at most 8 bytes per allowed pixel; a larger image is an error naming the
//! limit, not an out-of-memory abort.
//!
//! # Cells
//! Image row 0 is the top of the map, so it becomes the grid's last row
//! (`iy = height - 1`); column `ix` is the image column.
//! * `trinary`: the occupancy is `p = (255 - v) / 255` (`p = v / 255` when
//!   `negate` is set). `p > occupied_thresh` is occupied, `p < free_thresh` is
//!   free, anything else is unknown.
//! * `scale`: the same thresholds. map_server would give the cells between
//!   the thresholds a graded cost; this project's grid has only three states,
//!   so they are unknown (which, like occupied, blocks the robot). Nav2 also
//!   makes non-opaque pixels unknown in this mode; alpha is ignored here.
//! * `raw`: `v` is the ROS cell value itself (0 free ... 100 occupied, 255 =
//!   -1 unknown), as in Nav2, so `negate` is ignored (ROS 1 map_server
//!   applied it). Values above 100 are not occupancy values and are unknown;
//!   otherwise `v >= 100 * occupied_thresh` is occupied,
//!   `v <= 100 * free_thresh` is free, and the values in between are unknown.
//!
//! Errors name the YAML file and its field (or the line of a YAML syntax
//! error), or the image file with field `image` when the image cannot be
//! read or decoded. Nothing here panics on bad input.

use std::io::Read;
use std::path::{Path, PathBuf};

use actgraph_geometry::{CellState, OccupancyGrid, Pose2};
use image::DynamicImage;
use serde::Deserialize;
use serde::de::{self, Deserializer, Visitor};

use crate::error::SceneError;

/// The most a map YAML file may hold; a larger file is not map metadata.
const MAX_YAML_BYTES: u64 = 1 << 20;

/// The finest map resolution, metres per pixel (1 mm).
pub const MIN_MAP_RESOLUTION: f64 = 1.0e-3;

/// The coarsest map resolution, metres per pixel.
pub const MAX_MAP_RESOLUTION: f64 = 10.0;

/// Bytes the decoder may allocate per allowed pixel: RGBA with 16-bit
/// samples, the largest pixel the decoder produces.
const BYTES_PER_PIXEL: u64 = 8;

/// How pixel values become cells (the YAML's `mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
enum MapMode {
    /// Occupied / free / unknown by the thresholds.
    #[default]
    Trinary,
    /// Graded in ROS; here like trinary (in-between is unknown).
    Scale,
    /// The pixel value is the cell value.
    Raw,
}

/// `negate`: an integer 0/1 or a boolean, as Nav2 accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Negate(bool);

impl<'de> Deserialize<'de> for Negate {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct NegateVisitor;

        impl Visitor<'_> for NegateVisitor {
            type Value = Negate;

            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("0 or 1 (or false/true)")
            }

            fn visit_bool<E: de::Error>(self, v: bool) -> Result<Negate, E> {
                Ok(Negate(v))
            }

            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Negate, E> {
                match v {
                    0 => Ok(Negate(false)),
                    1 => Ok(Negate(true)),
                    _ => Err(E::invalid_value(de::Unexpected::Unsigned(v), &self)),
                }
            }

            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Negate, E> {
                match v {
                    0 => Ok(Negate(false)),
                    1 => Ok(Negate(true)),
                    _ => Err(E::invalid_value(de::Unexpected::Signed(v), &self)),
                }
            }
        }

        deserializer.deserialize_any(NegateVisitor)
    }
}

/// The YAML as written; every field optional so that a missing one can be
/// named.
#[derive(Debug, Deserialize)]
#[serde(expecting = "a mapping of map_server keys (image, resolution, origin, ...)")]
struct MapYaml {
    image: Option<String>,
    resolution: Option<f64>,
    origin: Option<Vec<f64>>,
    negate: Option<Negate>,
    occupied_thresh: Option<f64>,
    free_thresh: Option<f64>,
    mode: Option<MapMode>,
}

/// Validated metadata.
#[derive(Debug, Clone, PartialEq)]
struct MapMeta {
    image: PathBuf,
    resolution: f64,
    origin: Pose2,
    rule: CellRule,
}

/// The pixel-to-cell rule.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CellRule {
    mode: MapMode,
    negate: bool,
    occupied_thresh: f64,
    free_thresh: f64,
}

impl CellRule {
    /// The state of a pixel whose colour channels average `v` (in `0..=255`).
    fn classify(&self, v: f64) -> CellState {
        match self.mode {
            MapMode::Trinary | MapMode::Scale => {
                let p = if self.negate { v / 255.0 } else { (255.0 - v) / 255.0 };
                if p > self.occupied_thresh {
                    CellState::Occupied
                } else if p < self.free_thresh {
                    CellState::Free
                } else {
                    CellState::Unknown
                }
            }
            MapMode::Raw => {
                let v = v.round();
                if v > 100.0 {
                    CellState::Unknown
                } else if v >= 100.0 * self.occupied_thresh {
                    CellState::Occupied
                } else if v <= 100.0 * self.free_thresh {
                    CellState::Free
                } else {
                    CellState::Unknown
                }
            }
        }
    }
}

/// Loads a map_server YAML and its image under the default
/// `max_map_pixels` ([`crate::limits::DEFAULT_MAX_MAP_PIXELS`]).
///
/// The grid has the image's size, the YAML's resolution and origin pose, and
/// one cell per pixel (see the module documentation for the rules). Errors
/// name the YAML file and field, or the image file (field `image`).
pub fn load_ros_map(yaml_path: &Path) -> Result<OccupancyGrid, SceneError> {
    load_ros_map_limited(yaml_path, crate::limits::DEFAULT_MAX_MAP_PIXELS)
}

/// [`load_ros_map`] for an image of at most `max_pixels` pixels (the
/// `max_map_pixels` limit): a larger image is refused from its header,
/// before it is decoded, with a message naming the limit.
pub fn load_ros_map_limited(yaml_path: &Path, max_pixels: usize) -> Result<OccupancyGrid, SceneError> {
    let text = read_yaml_text(yaml_path)?;
    let meta = parse_map_yaml(yaml_path, &text)?;
    let img = decode_image(&meta.image, max_pixels)?;
    let (width, height) = (img.width() as usize, img.height() as usize);
    if width == 0 || height == 0 {
        return Err(SceneError::new(
            &meta.image,
            "image",
            format!("the image has no pixels ({width} x {height})"),
        ));
    }
    check_extent(yaml_path, &meta, width, height)?;
    let cells = classify_image(&img, &meta.rule).ok_or_else(|| {
        SceneError::new(&meta.image, "image", "the decoded pixel data is shorter than the image")
    })?;
    OccupancyGrid::new(width, height, meta.resolution, meta.origin, cells)
        .map_err(|e| SceneError::new(&meta.image, "image", format!("cannot build the grid: {e}")))
}

/// The map's corners must lie within the scene's coordinate range.
fn check_extent(yaml_path: &Path, meta: &MapMeta, width: usize, height: usize) -> Result<(), SceneError> {
    let (w, h) = (width as f64 * meta.resolution, height as f64 * meta.resolution);
    let o = &meta.origin;
    let max = crate::load::MAX_COORDINATE;
    let far = [(w, 0.0), (0.0, h), (w, h)]
        .iter()
        .map(|&(x, y)| o.transform_point(&actgraph_geometry::Point::new(x, y)))
        .map(|p| p.x.abs().max(p.y.abs()))
        .fold(0.0, f64::max);
    if far > max {
        return Err(SceneError::new(
            yaml_path,
            "resolution",
            format!(
                "the map ({width} x {height} pixels at {} m) reaches {far:.1} m from the origin of the map \
                 frame; coordinates are limited to +-{max} m",
                meta.resolution
            ),
        ));
    }
    Ok(())
}

/// Reads the YAML file as UTF-8 text, refusing huge files.
fn read_yaml_text(path: &Path) -> Result<String, SceneError> {
    let err = |msg: String| SceneError::new(path, "", msg);
    let file = std::fs::File::open(path).map_err(|e| err(format!("cannot read the map yaml: {e}")))?;
    let mut bytes = Vec::new();
    file.take(MAX_YAML_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| err(format!("cannot read the map yaml: {e}")))?;
    if bytes.len() as u64 > MAX_YAML_BYTES {
        return Err(err(format!("the map yaml is larger than {MAX_YAML_BYTES} bytes")));
    }
    String::from_utf8(bytes).map_err(|e| err(format!("the map yaml is not UTF-8 text: {e}")))
}

/// Parses and validates the YAML text of `yaml_path`.
fn parse_map_yaml(yaml_path: &Path, text: &str) -> Result<MapMeta, SceneError> {
    // Syntax first: serde_yaml_ng reads lazily, so a type error before a
    // syntax error would hide it (`resolution: 0.05` followed by a badly
    // indented line reads as the string "0.05 origin").
    crate::load::check_yaml_nesting(text, yaml_path)?;
    if let Err(e) = serde_yaml_ng::from_str::<de::IgnoredAny>(text) {
        return Err(located_error(yaml_path, &e));
    }
    let raw: MapYaml = serde_path_to_error::deserialize(serde_yaml_ng::Deserializer::from_str(text))
        .map_err(|e| yaml_error(yaml_path, e))?;
    let err = |field: &str, msg: String| SceneError::new(yaml_path, field, msg);
    let missing = |field: &str| err(field, "missing required field".into());

    let image = raw.image.ok_or_else(|| missing("image"))?;
    if image.trim().is_empty() {
        return Err(err("image", "the image file name is empty".into()));
    }
    let folder = yaml_path.parent().unwrap_or_else(|| Path::new(""));
    let image = folder.join(image);

    let resolution = raw.resolution.ok_or_else(|| missing("resolution"))?;
    if !(resolution.is_finite() && (MIN_MAP_RESOLUTION..=MAX_MAP_RESOLUTION).contains(&resolution)) {
        return Err(err(
            "resolution",
            format!(
                "must be a number of metres per pixel in [{MIN_MAP_RESOLUTION}, {MAX_MAP_RESOLUTION}], \
                 not {}",
                crate::load::show_number(resolution)
            ),
        ));
    }

    let origin = raw.origin.ok_or_else(|| missing("origin"))?;
    let origin = match origin[..] {
        [x, y, yaw] => Pose2::new(x, y, yaw),
        _ => {
            return Err(err(
                "origin",
                format!("must be [x, y, yaw] (3 numbers), not {} numbers", origin.len()),
            ));
        }
    };
    if !origin.is_finite() {
        return Err(err(
            "origin",
            format!("must hold finite numbers, not [{}, {}, {}]", origin.x, origin.y, origin.yaw),
        ));
    }
    let max = crate::load::MAX_COORDINATE;
    if origin.x.abs() > max || origin.y.abs() > max {
        return Err(err(
            "origin",
            format!(
                "[{}, {}] is out of range: coordinates are limited to +-{max} m",
                crate::load::show_number(origin.x),
                crate::load::show_number(origin.y)
            ),
        ));
    }
    crate::load::yaw(yaml_path, "origin", origin.yaw)?;

    let negate = raw.negate.ok_or_else(|| missing("negate"))?.0;
    let occupied_thresh = raw.occupied_thresh.ok_or_else(|| missing("occupied_thresh"))?;
    let free_thresh = raw.free_thresh.ok_or_else(|| missing("free_thresh"))?;
    for (field, t) in [("occupied_thresh", occupied_thresh), ("free_thresh", free_thresh)] {
        if !(0.0..=1.0).contains(&t) {
            return Err(err(field, format!("must be between 0 and 1, not {t}")));
        }
    }
    if free_thresh > occupied_thresh {
        return Err(err("free_thresh", format!("{free_thresh} is above occupied_thresh {occupied_thresh}")));
    }
    let mode = raw.mode.unwrap_or_default();

    Ok(MapMeta { image, resolution, origin, rule: CellRule { mode, negate, occupied_thresh, free_thresh } })
}

/// A YAML syntax or type error: the field path when there is one, else the
/// line and column.
fn yaml_error(yaml_path: &Path, e: serde_path_to_error::Error<serde_yaml_ng::Error>) -> SceneError {
    // A path with an unknown segment (`?`) comes from a syntax error.
    let known = !e.path().iter().any(|s| matches!(s, serde_path_to_error::Segment::Unknown));
    let path = e.path().to_string();
    let inner = e.into_inner();
    let message = inner.to_string();
    if known && path != "." && !path.is_empty() {
        // serde_yaml_ng's message may start with the path too: say it once.
        let message = message.strip_prefix(&format!("{path}: ")).unwrap_or(&message).to_string();
        return SceneError::new(yaml_path, path, message);
    }
    // serde reports a repeated key at the mapping, without a path: name it.
    if let Some(key) =
        message.strip_prefix("duplicate field `").and_then(|rest| rest.split_once('`')).map(|(key, _)| key)
    {
        return SceneError::new(yaml_path, key, message.clone());
    }
    located_error(yaml_path, &inner)
}

/// A YAML error reported at its line and column (when it has one).
fn located_error(yaml_path: &Path, e: &serde_yaml_ng::Error) -> SceneError {
    let message = e.to_string();
    match e.location() {
        Some(loc) => {
            let at = format!("line {} column {}", loc.line(), loc.column());
            // The message usually repeats the place: say it once, in the field.
            let message = message.replacen(&format!(" at {at}"), "", 1);
            SceneError::new(yaml_path, at, message)
        }
        None => SceneError::new(yaml_path, "", message),
    }
}

/// Opens an image reader that knows the format, by the content (falling
/// back to the file extension).
fn open_image(path: &Path) -> Result<image::ImageReader<std::io::BufReader<std::fs::File>>, SceneError> {
    let err = |msg: String| SceneError::new(path, "image", msg);
    let reader =
        image::ImageReader::open(path).map_err(|e| err(format!("cannot read the map image: {e}")))?;
    let reader = reader.with_guessed_format().map_err(|e| err(format!("cannot read the map image: {e}")))?;
    if reader.format().is_none() {
        return Err(err("not a PGM or PNG image".into()));
    }
    Ok(reader)
}

/// Opens and decodes the image, refusing more than `max_pixels` pixels from
/// the header and letting the decoder allocate at most
/// [`BYTES_PER_PIXEL`] bytes per allowed pixel.
fn decode_image(path: &Path, max_pixels: usize) -> Result<DynamicImage, SceneError> {
    let err = |msg: String| SceneError::new(path, "image", msg);
    let mut limits = image::Limits::default();
    let max_alloc = (max_pixels as u64).saturating_mul(BYTES_PER_PIXEL);
    limits.max_alloc = Some(max_alloc);
    let mut header = open_image(path)?;
    header.limits(limits.clone());
    let (w, h) = header.into_dimensions().map_err(|e| err(format!("cannot decode the map image: {e}")))?;
    let pixels = u64::from(w) * u64::from(h);
    if pixels > max_pixels as u64 {
        let what = format!("pixels ({w} x {h})");
        let count = usize::try_from(pixels).unwrap_or(usize::MAX);
        return Err(err(crate::limits::exceeded_message("max_map_pixels", max_pixels, count, &what)));
    }
    let mut reader = open_image(path)?;
    reader.limits(limits);
    reader.decode().map_err(|e| match e {
        image::ImageError::Limits(_) => err(format!(
            "the image is too large: decoding it needs more than {} MiB (8 bytes per pixel of the \
             limit max_map_pixels = {max_pixels}; raise it with \"limits\": {{\"max_map_pixels\": N}} in \
             the scene file)",
            max_alloc >> 20
        )),
        image::ImageError::IoError(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
            err(format!("cannot decode the map image: the file is truncated ({io})"))
        }
        e => err(format!("cannot decode the map image: {e}")),
    })
}

/// The cells of an image, bottom row first; `None` if the pixel buffer is
/// shorter than the image's size says (which the decoder should not allow).
fn classify_image(img: &DynamicImage, rule: &CellRule) -> Option<Vec<CellState>> {
    let (w, h) = (img.width() as usize, img.height() as usize);
    match img {
        DynamicImage::ImageLuma8(b) => classify_samples(b.as_raw(), w, h, 1, 1, rule),
        DynamicImage::ImageLumaA8(b) => classify_samples(b.as_raw(), w, h, 2, 1, rule),
        DynamicImage::ImageRgb8(b) => classify_samples(b.as_raw(), w, h, 3, 3, rule),
        DynamicImage::ImageRgba8(b) => classify_samples(b.as_raw(), w, h, 4, 3, rule),
        other => classify_samples(other.to_rgb8().as_raw(), w, h, 3, 3, rule),
    }
}

/// Classifies interleaved 8-bit samples (`channels` per pixel, the first
/// `colour` of which are averaged), image rows top first, into cells bottom
/// row first.
fn classify_samples(
    samples: &[u8],
    w: usize,
    h: usize,
    channels: usize,
    colour: usize,
    rule: &CellRule,
) -> Option<Vec<CellState>> {
    let row_len = w.checked_mul(channels)?;
    if samples.len() < row_len.checked_mul(h)? {
        return None;
    }
    let mut cells = Vec::with_capacity(w.checked_mul(h)?);
    for iy in 0..h {
        let start = (h - 1 - iy) * row_len;
        let row = samples.get(start..start + row_len)?;
        cells.extend(row.chunks_exact(channels).map(|px| {
            let sum: u32 = px[..colour].iter().map(|&c| u32::from(c)).sum();
            rule.classify(f64::from(sum) / colour as f64)
        }));
    }
    Some(cells)
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::Point;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// A fresh, empty folder under the system temp dir.
    fn temp_dir(tag: &str) -> PathBuf {
        static N: AtomicUsize = AtomicUsize::new(0);
        let n = N.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("actgraph-ros-map-unit-{}-{tag}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// A binary PGM of `w x h` pixels, rows top first.
    fn pgm(w: usize, h: usize, px: &[u8]) -> Vec<u8> {
        let mut out = format!("P5\n{w} {h}\n255\n").into_bytes();
        out.extend_from_slice(px);
        out
    }

    fn yaml(image: &str, extra: &str) -> String {
        format!(
            "image: {image}\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n\
             occupied_thresh: 0.65\nfree_thresh: 0.196\n{extra}"
        )
    }

    /// Writes `map.yaml` (with `yaml_text`) and `map.pgm` into a temp dir and loads it.
    fn load(tag: &str, yaml_text: &str, image: &[u8]) -> Result<OccupancyGrid, SceneError> {
        let dir = temp_dir(tag);
        std::fs::write(dir.join("map.pgm"), image).unwrap();
        let y = dir.join("map.yaml");
        std::fs::write(&y, yaml_text).unwrap();
        let r = load_ros_map(&y);
        let _ = std::fs::remove_dir_all(&dir);
        r
    }

    const TRINARY: CellRule =
        CellRule { mode: MapMode::Trinary, negate: false, occupied_thresh: 0.65, free_thresh: 0.196 };

    #[test]
    fn trinary_thresholds_match_map_server() {
        let r = TRINARY;
        assert_eq!(r.classify(0.0), CellState::Occupied);
        assert_eq!(r.classify(254.0), CellState::Free);
        assert_eq!(r.classify(255.0), CellState::Free);
        // p = 50/255 = 0.19608 is just above 0.196: unknown (map_saver's grey).
        assert_eq!(r.classify(205.0), CellState::Unknown);
        // p = 0.65 exactly is not above occupied_thresh.
        let half = CellRule { occupied_thresh: 0.6, free_thresh: 0.2, ..r };
        assert_eq!(half.classify(102.0), CellState::Unknown); // p = 0.6
        assert_eq!(half.classify(204.0), CellState::Unknown); // p = 0.2
        assert_eq!(half.classify(205.0), CellState::Free);
        assert_eq!(half.classify(101.0), CellState::Occupied);
    }

    #[test]
    fn raw_mode_reads_ros_cell_values() {
        let r = CellRule { mode: MapMode::Raw, negate: true, ..TRINARY };
        assert_eq!(r.classify(0.0), CellState::Free);
        assert_eq!(r.classify(19.0), CellState::Free);
        assert_eq!(r.classify(20.0), CellState::Unknown);
        assert_eq!(r.classify(64.0), CellState::Unknown);
        assert_eq!(r.classify(65.0), CellState::Occupied);
        assert_eq!(r.classify(100.0), CellState::Occupied);
        assert_eq!(r.classify(101.0), CellState::Unknown);
        assert_eq!(r.classify(255.0), CellState::Unknown);
    }

    #[test]
    fn rows_are_flipped_and_negate_inverts() {
        // 2 x 2 image: top row black, white; bottom row grey 205, white.
        let img = pgm(2, 2, &[0, 255, 205, 255]);
        let g = load("flip", &yaml("map.pgm", ""), &img).unwrap();
        assert_eq!((g.width(), g.height()), (2, 2));
        assert_eq!(g.cell(0, 1), CellState::Occupied);
        assert_eq!(g.cell(1, 1), CellState::Free);
        assert_eq!(g.cell(0, 0), CellState::Unknown);
        assert_eq!(g.cell(1, 0), CellState::Free);

        let neg = yaml("map.pgm", "").replace("negate: 0", "negate: 1");
        let g = load("negate", &neg, &img).unwrap();
        assert_eq!(g.cell(0, 1), CellState::Free); // black is free
        assert_eq!(g.cell(1, 1), CellState::Occupied); // white is occupied
        assert_eq!(g.cell(0, 0), CellState::Occupied); // p = 205/255 = 0.80
        assert_eq!(g.cell(1, 0), CellState::Occupied);

        let neg_bool = yaml("map.pgm", "").replace("negate: 0", "negate: true");
        assert_eq!(load("negate-bool", &neg_bool, &img).unwrap().cell(0, 1), CellState::Free);
    }

    #[test]
    fn origin_yaw_turns_the_grid() {
        let text =
            yaml("map.pgm", "").replace("origin: [0.0, 0.0, 0.0]", "origin: [1.0, 2.0, 1.5707963267948966]");
        // 3 wide, 2 high; only the bottom-right pixel is occupied.
        let img = pgm(3, 2, &[254, 254, 254, 254, 254, 0]);
        let g = load("yaw", &text, &img).unwrap();
        assert_eq!(g.origin(), Pose2::new(1.0, 2.0, std::f64::consts::FRAC_PI_2));
        assert_eq!(g.cell(2, 0), CellState::Occupied);
        // Grid x runs along map +y, grid y along map -x.
        let c = g.cell_center(2, 0);
        assert!((c.x - (1.0 - 0.25)).abs() < 1e-12, "{c:?}");
        assert!((c.y - (2.0 + 1.25)).abs() < 1e-12, "{c:?}");
        assert_eq!(g.world_to_cell(&Point::new(0.75, 3.25)), (2, 0));
        assert!(g.is_blocked(2, 0));
        assert!(!g.is_blocked(0, 0));
        let e = g.extent();
        assert!((e.min.x - 0.0).abs() < 1e-12 && (e.max.x - 1.0).abs() < 1e-12, "{e:?}");
        assert!((e.min.y - 2.0).abs() < 1e-12 && (e.max.y - 3.5).abs() < 1e-12, "{e:?}");
    }

    #[test]
    fn ascii_pgm_and_modes() {
        let img = b"P2\n# a comment\n3 1\n255\n0 50 255\n";
        let g = load("p2", &yaml("map.pgm", ""), img).unwrap();
        assert_eq!(g.counts(), (1, 2, 0));
        let g = load("raw", &yaml("map.pgm", "mode: raw\n"), img).unwrap();
        assert_eq!(
            [g.cell(0, 0), g.cell(1, 0), g.cell(2, 0)],
            [CellState::Free, CellState::Unknown, CellState::Unknown]
        );
        let g = load("scale", &yaml("map.pgm", "mode: scale\n"), img).unwrap();
        assert_eq!(g.counts(), (1, 2, 0));
        let e = load("bad-mode", &yaml("map.pgm", "mode: fancy\n"), img).unwrap_err();
        assert_eq!(e.field, "mode");
    }

    #[test]
    fn png_channels_are_averaged() {
        let dir = temp_dir("png");
        // One RGBA row: (0,0,255) averages 85 -> p = 0.667 occupied;
        // (255,255,0) averages 170 -> p = 0.333 unknown; white transparent -> free.
        let px = [0u8, 0, 255, 255, 255, 255, 0, 255, 255, 255, 255, 0];
        image::save_buffer(dir.join("m.png"), &px, 3, 1, image::ExtendedColorType::Rgba8).unwrap();
        std::fs::write(dir.join("m.yaml"), yaml("m.png", "")).unwrap();
        let g = load_ros_map(&dir.join("m.yaml")).unwrap();
        assert_eq!(
            [g.cell(0, 0), g.cell(1, 0), g.cell(2, 0)],
            [CellState::Occupied, CellState::Unknown, CellState::Free]
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn yaml_errors_name_the_field() {
        let y = Path::new("/maps/m.yaml");
        let field = |text: &str| parse_map_yaml(y, text).unwrap_err().field;
        let ok = yaml("map.pgm", "");
        assert!(parse_map_yaml(y, &ok).is_ok());
        assert_eq!(parse_map_yaml(y, &ok).unwrap().image, Path::new("/maps/map.pgm"));
        let abs = yaml("/elsewhere/map.pgm", "");
        assert_eq!(parse_map_yaml(y, &abs).unwrap().image, Path::new("/elsewhere/map.pgm"));
        assert_eq!(field(&ok.replace("resolution: 0.5", "resolution: abc")), "resolution");
        assert_eq!(field(&ok.replace("resolution: 0.5", "resolution: .inf")), "resolution");
        assert_eq!(field(&ok.replace("resolution: 0.5", "resolution: 0")), "resolution");
        assert_eq!(field(&ok.replace("[0.0, 0.0, 0.0]", "[0.0, 0.0]")), "origin");
        assert_eq!(field(&ok.replace("[0.0, 0.0, 0.0]", "[0.0, x, 0.0]")), "origin[1]");
        assert_eq!(field(&ok.replace("[0.0, 0.0, 0.0]", "[0.0, 0.0, .inf]")), "origin");
        assert_eq!(field(&ok.replace("negate: 0", "negate: 2")), "negate");
        assert_eq!(field(&ok.replace("negate: 0", "negate: maybe")), "negate");
        assert_eq!(field(&ok.replace("negate: 0\n", "")), "negate");
        assert_eq!(field(&ok.replace("free_thresh: 0.196", "free_thresh: -0.1")), "free_thresh");
        assert_eq!(field(&ok.replace("free_thresh: 0.196", "free_thresh: .nan")), "free_thresh");
        assert_eq!(field(&ok.replace("free_thresh: 0.196", "free_thresh: 0.7")), "free_thresh");
        assert_eq!(field(&ok.replace("occupied_thresh: 0.65", "occupied_thresh: 2")), "occupied_thresh");
        assert_eq!(field(&ok.replace("image: map.pgm", "image: ''")), "image");
        assert_eq!(field(&ok.replace("image: map.pgm", "image: ~")), "image");
        assert_eq!(field(""), "image");
        assert!(parse_map_yaml(y, "[1, 2]").unwrap_err().message.contains("map_server keys"));
        assert_eq!(field("image: a\nimage: b\n"), "image");
        for bad in [
            "image: a\n b: c\n",
            "image: a\nresolution: 1\norigin: [1, 2, 3\n",
            "image: 'a\n",
            "a: b: c\n",
            "image: a\n\tres: 1\n",
        ] {
            let e = parse_map_yaml(y, bad).unwrap_err();
            assert!(e.field.starts_with("line "), "{bad:?}: {e}");
            assert!(!e.message.contains(&format!(" at {}", e.field)), "said once: {e}");
        }
        // Extra keys, comments and integer numbers are fine.
        let extra = format!("{ok}# comment\nextra_key: [1, 2]\n").replace("0.5", "1");
        assert_eq!(parse_map_yaml(y, &extra).unwrap().resolution, 1.0);
    }

    #[test]
    fn bad_images_never_panic() {
        let mut png = Vec::new();
        let px: Vec<u8> = (0..=255u8).cycle().take(7 * 5 * 3).collect();
        image::DynamicImage::ImageRgb8(image::RgbImage::from_raw(7, 5, px).unwrap())
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .unwrap();
        let p5 = pgm(7, 5, &[100u8; 35]);
        let dir = temp_dir("fuzz");
        let y = dir.join("map.yaml");
        std::fs::write(&y, yaml("map.pgm", "")).unwrap();
        let mut cases: Vec<Vec<u8>> = Vec::new();
        for good in [&png, &p5] {
            cases.extend((0..good.len()).map(|n| good[..n].to_vec()));
            for i in 0..good.len() {
                let mut bad = good.clone();
                bad[i] ^= 0xA5;
                cases.push(bad);
            }
        }
        cases.push(b"P5\n0 0\n255\n".to_vec());
        cases.push(b"P5\n0 5\n255\n".to_vec());
        cases.push(b"P5\n100000 100000\n255\n".to_vec());
        cases.push(b"P5\n4294967295 4294967295\n255\n".to_vec());
        cases.push(b"P5\n99999999999999999999 1\n255\n".to_vec());
        cases.push(b"P5\n2 2\n0\n\0\0\0\0".to_vec());
        cases.push(b"P2\n2 1\n255\n300 -1\n".to_vec());
        cases.push(b"garbage".to_vec());
        for (i, bytes) in cases.iter().enumerate() {
            std::fs::write(dir.join("map.pgm"), bytes).unwrap();
            match load_ros_map(&y) {
                Ok(g) => assert_eq!(g.width() * g.height(), g.counts().0 + g.counts().1 + g.counts().2),
                Err(e) => {
                    assert_eq!(e.file, dir.join("map.pgm"), "case {i}: {e}");
                    assert_eq!(e.field, "image", "case {i}: {e}");
                }
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
