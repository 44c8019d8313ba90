//! `load_ros_map` on the real maps in `fixtures/maps/` (see its SOURCES.md)
//! and on broken inputs.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use actgraph_geometry::{CellState, Point, Pose2};
use actgraph_scene::ros_map::load_ros_map;

fn fixture(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/maps").join(rel)
}

/// Loads a fixture and checks size, resolution, origin and
/// (free, occupied, unknown) counts.
fn check_map(
    rel: &str,
    size: (usize, usize),
    resolution: f64,
    origin: [f64; 3],
    counts: (usize, usize, usize),
) {
    let grid = load_ros_map(&fixture(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"));
    assert_eq!((grid.width(), grid.height()), size, "{rel}: size");
    assert_eq!(grid.resolution(), resolution, "{rel}: resolution");
    assert_eq!(grid.origin(), Pose2::from(origin), "{rel}: origin");
    assert_eq!(grid.counts(), counts, "{rel}: free/occupied/unknown");
    // The lower-left corner of the grid is the yaml origin (yaw 0 here).
    let e = grid.extent();
    let (w, h) = (size.0 as f64 * resolution, size.1 as f64 * resolution);
    assert!((e.min.x - origin[0]).abs() < 1e-9 && (e.min.y - origin[1]).abs() < 1e-9, "{rel}");
    assert!((e.max.x - origin[0] - w).abs() < 1e-9 && (e.max.y - origin[1] - h).abs() < 1e-9);
}

#[test]
fn aws_small_house() {
    check_map("aws_small_house/map.yaml", (500, 500), 0.05, [-12.5, -12.5, 0.0], (63021, 3442, 183537));
}

#[test]
fn turtlebot3_world() {
    check_map("turtlebot3_world/map.yaml", (384, 384), 0.05, [-10.0, -10.0, 0.0], (7939, 795, 138722));
    // The centre pillar stands at (0, 0): a blocked cell there, free space
    // around it inside the arena.
    let grid = load_ros_map(&fixture("turtlebot3_world/map.yaml")).unwrap();
    let (ix, iy) = grid.world_to_cell(&Point::new(0.0, 0.0));
    assert_eq!((ix, iy), (200, 200));
    let near = (-3..=3).flat_map(|dy| (-3..=3).map(move |dx| (ix + dx, iy + dy)));
    assert!(near.clone().any(|(x, y)| grid.cell(x as usize, y as usize) == CellState::Occupied));
    assert!(!grid.is_blocked(ix + 10, iy));
}

#[test]
fn pal_small_office() {
    check_map("pal_small_office/map.yaml", (204, 297), 0.05, [-5.1, -12.825, 0.0], (54689, 2613, 3286));
}

#[test]
fn aws_small_warehouse_rgb_png() {
    check_map("aws_small_warehouse/map.yaml", (286, 423), 0.05, [-7.0, -10.5, 0.0], (93698, 3673, 23607));
}

#[test]
fn willow_garage_010() {
    check_map(
        "willow_garage/willow-2010-02-18-0.10.yaml",
        (566, 608),
        0.10,
        [0.0, 0.0, 0.0],
        (109207, 544, 234377),
    );
}

#[test]
fn image_rows_are_flipped() {
    // The small house's top and bottom image rows are unknown grey, like
    // every map_saver border; the first free cell from the bottom is where
    // the first free image row from the bottom is.
    let grid = load_ros_map(&fixture("aws_small_house/map.yaml")).unwrap();
    let bytes = std::fs::read(fixture("aws_small_house/map.pgm")).unwrap();
    let pixels = &bytes[bytes.len() - 500 * 500..];
    for (row, cells_row) in [(0usize, 499usize), (499, 0), (250, 249), (123, 376)] {
        for col in 0..500 {
            let v = pixels[row * 500 + col];
            let expected = match v {
                0 => CellState::Occupied,
                254 => CellState::Free,
                _ => CellState::Unknown,
            };
            assert_eq!(grid.cell(col, cells_row), expected, "pixel ({col}, {row}) = {v}");
        }
    }
}

// ---------------------------------------------------------------- errors

/// A fresh, empty folder under the system temp dir.
fn temp_dir(tag: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let n = N.fetch_add(1, Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("actgraph-ros-map-it-{}-{tag}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const GOOD_YAML: &str = "image: map.pgm\nresolution: 0.05\norigin: [1.0, 2.0, 0.0]\n\
                         negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

/// A 2 x 2 binary PGM.
const GOOD_PGM: &[u8] = b"P5\n2 2\n255\n\x00\xfe\xcd\xfe";

/// Writes `map.yaml` and `map.pgm` (when given) into a fresh temp dir and
/// returns the loader's error, the dir and the yaml path.
fn load_err(tag: &str, yaml: &str, pgm: Option<&[u8]>) -> (actgraph_scene::SceneError, PathBuf) {
    let dir = temp_dir(tag);
    if let Some(p) = pgm {
        std::fs::write(dir.join("map.pgm"), p).unwrap();
    }
    let y = dir.join("map.yaml");
    std::fs::write(&y, yaml).unwrap();
    let e = load_ros_map(&y).expect_err("should fail");
    let _ = std::fs::remove_dir_all(&dir);
    (e, dir)
}

#[test]
fn good_tiny_map_loads() {
    let dir = temp_dir("good");
    std::fs::write(dir.join("map.pgm"), GOOD_PGM).unwrap();
    std::fs::write(dir.join("map.yaml"), GOOD_YAML).unwrap();
    let g = load_ros_map(&dir.join("map.yaml")).unwrap();
    assert_eq!(g.counts(), (2, 1, 1));
    assert_eq!(g.cell(0, 1), CellState::Occupied);
    assert_eq!(g.cell(0, 0), CellState::Unknown);
    assert_eq!(g.origin(), Pose2::new(1.0, 2.0, 0.0));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn missing_yaml() {
    let dir = temp_dir("missing-yaml");
    let y = dir.join("nope.yaml");
    let e = load_ros_map(&y).unwrap_err();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(e.file, y);
    assert_eq!(e.field, "");
    assert!(e.message.contains("cannot read"), "{e}");
    assert!(e.to_string().starts_with(&y.display().to_string()), "{e}");
}

#[test]
fn malformed_yaml_names_the_line() {
    // A key indented under a scalar: the error is at the line.
    let text = "image: map.pgm\nresolution: 0.05\n  origin: [1.0, 2.0, 0.0]\nnegate: 0\n";
    let (e, dir) = load_err("malformed", text, Some(GOOD_PGM));
    assert_eq!(e.file, dir.join("map.yaml"));
    assert!(e.field.starts_with("line 3 column "), "{e}");
    assert!(e.message.contains("not allowed"), "{e}");
    let (e, _) = load_err("tabs", "image: map.pgm\n\tresolution: 0.05\n", Some(GOOD_PGM));
    assert!(e.field.starts_with("line 2"), "{e}");
    // An unclosed list.
    let (e, _) = load_err("unclosed", &GOOD_YAML.replace("0.0]", "0.0"), Some(GOOD_PGM));
    assert!(e.field.starts_with("line "), "{e}");
}

#[test]
fn missing_resolution() {
    let (e, dir) = load_err("no-res", &GOOD_YAML.replace("resolution: 0.05\n", ""), Some(GOOD_PGM));
    assert_eq!((&e.file, e.field.as_str()), (&dir.join("map.yaml"), "resolution"));
    assert!(e.message.contains("missing"), "{}", e.message);
}

#[test]
fn wrong_type_names_the_field() {
    let (e, dir) = load_err("type", &GOOD_YAML.replace("0.05", "fine"), Some(GOOD_PGM));
    assert_eq!((&e.file, e.field.as_str()), (&dir.join("map.yaml"), "resolution"));
}

#[test]
fn negative_resolution() {
    let (e, dir) = load_err("neg-res", &GOOD_YAML.replace("0.05", "-0.05"), Some(GOOD_PGM));
    assert_eq!((&e.file, e.field.as_str()), (&dir.join("map.yaml"), "resolution"));
}

#[test]
fn nan_origin() {
    let text = GOOD_YAML.replace("[1.0, 2.0, 0.0]", "[.nan, 2.0, 0.0]");
    let (e, dir) = load_err("nan-origin", &text, Some(GOOD_PGM));
    assert_eq!((&e.file, e.field.as_str()), (&dir.join("map.yaml"), "origin"));
    let text = GOOD_YAML.replace("[1.0, 2.0, 0.0]", "[1.0, 2.0]");
    let (e, _) = load_err("short-origin", &text, Some(GOOD_PGM));
    assert_eq!(e.field, "origin");
}

#[test]
fn missing_image_file() {
    let (e, dir) = load_err("no-image", GOOD_YAML, None);
    assert_eq!((&e.file, e.field.as_str()), (&dir.join("map.pgm"), "image"));
    assert!(e.message.contains("cannot read"), "{}", e.message);
}

#[test]
fn truncated_image() {
    let (e, dir) = load_err("truncated", GOOD_YAML, Some(&GOOD_PGM[..GOOD_PGM.len() - 1]));
    assert_eq!((&e.file, e.field.as_str()), (&dir.join("map.pgm"), "image"));
    assert!(e.message.contains("truncated"), "{e}");
    // A real map cut in half.
    let real = std::fs::read(fixture("aws_small_warehouse/map_rotated.png")).unwrap();
    let dir = temp_dir("truncated-png");
    std::fs::write(dir.join("map.png"), &real[..real.len() / 2]).unwrap();
    std::fs::write(dir.join("map.yaml"), GOOD_YAML.replace("map.pgm", "map.png")).unwrap();
    let e = load_ros_map(&dir.join("map.yaml")).unwrap_err();
    assert_eq!((&e.file, e.field.as_str()), (&dir.join("map.png"), "image"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn garbage_image() {
    let (e, dir) = load_err("garbage", GOOD_YAML, Some(b"this is not an image at all"));
    assert_eq!((&e.file, e.field.as_str()), (&dir.join("map.pgm"), "image"));
    let (e, dir) = load_err("zero", GOOD_YAML, Some(b"P5\n0 0\n255\n"));
    assert_eq!((&e.file, e.field.as_str()), (&dir.join("map.pgm"), "image"));
    let (e, dir) = load_err("huge", GOOD_YAML, Some(b"P5\n200000 200000\n255\n\0\0"));
    assert_eq!((&e.file, e.field.as_str()), (&dir.join("map.pgm"), "image"));
    assert!(e.message.contains("exceed the limit max_map_pixels"), "{e}");
}

#[test]
fn thresholds_out_of_range() {
    for (from, to, field) in [
        ("occupied_thresh: 0.65", "occupied_thresh: 1.5", "occupied_thresh"),
        ("occupied_thresh: 0.65", "occupied_thresh: -0.1", "occupied_thresh"),
        ("free_thresh: 0.196", "free_thresh: 1.01", "free_thresh"),
        ("free_thresh: 0.196", "free_thresh: .nan", "free_thresh"),
        ("free_thresh: 0.196", "free_thresh: 0.8", "free_thresh"),
    ] {
        let (e, dir) = load_err("thresh", &GOOD_YAML.replace(from, to), Some(GOOD_PGM));
        assert_eq!((&e.file, e.field.as_str()), (&dir.join("map.yaml"), field), "{to}");
    }
}

#[test]
fn absolute_image_path() {
    let img_dir = temp_dir("abs-img");
    std::fs::write(img_dir.join("elsewhere.pgm"), GOOD_PGM).unwrap();
    let yaml_dir = temp_dir("abs-yaml");
    let abs = img_dir.join("elsewhere.pgm");
    let text = GOOD_YAML.replace("map.pgm", &format!("'{}'", abs.display()));
    std::fs::write(yaml_dir.join("map.yaml"), text).unwrap();
    let g = load_ros_map(&yaml_dir.join("map.yaml")).unwrap();
    assert_eq!(g.counts(), (2, 1, 1));
    let _ = std::fs::remove_dir_all(&img_dir);
    let _ = std::fs::remove_dir_all(&yaml_dir);
}

/// A folder with `map.yaml` (the given resolution and origin) and a
/// `w x h` free `map.pgm`.
fn small_map(tag: &str, resolution: &str, origin: &str, w: usize, h: usize) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("actgraph-ros-map-range-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut pgm = format!("P5\n{w} {h}\n255\n").into_bytes();
    pgm.extend(std::iter::repeat_n(254u8, w * h));
    std::fs::write(dir.join("map.pgm"), pgm).unwrap();
    let yaml = format!(
        "image: map.pgm\nresolution: {resolution}\norigin: {origin}\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    );
    std::fs::write(dir.join("map.yaml"), yaml).unwrap();
    dir
}

#[test]
fn resolution_and_origin_are_range_checked() {
    for (tag, res, origin, field) in [
        ("fine", "0.0001", "[0, 0, 0]", "resolution"),
        ("coarse", "11", "[0, 0, 0]", "resolution"),
        ("far", "0.05", "[2e4, 0, 0]", "origin"),
        ("yaw", "0.05", "[0, 0, 7]", "origin"),
        // 40 pixels at 10 m reach 400 m: fine; 2000 at 10 m reach 20 km: not
        ("huge", "10", "[0, 0, 0]", "resolution"),
    ] {
        let w = if tag == "huge" { 2000 } else { 4 };
        let dir = small_map(tag, res, origin, w, 2);
        let e = actgraph_scene::ros_map::load_ros_map(&dir.join("map.yaml")).unwrap_err();
        assert_eq!((e.file.clone(), e.field.as_str()), (dir.join("map.yaml"), field), "{tag}: {e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
    let dir = small_map("ok", "10", "[-100, -100, 6.28]", 40, 2);
    assert!(actgraph_scene::ros_map::load_ros_map(&dir.join("map.yaml")).is_ok());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn too_many_map_pixels_are_refused_before_decoding() {
    let dir = small_map("pixels", "0.05", "[0, 0, 0]", 30, 20);
    let y = dir.join("map.yaml");
    let e = actgraph_scene::ros_map::load_ros_map_limited(&y, 599).unwrap_err();
    assert_eq!((e.file.clone(), e.field.as_str()), (dir.join("map.pgm"), "image"), "{e}");
    assert!(e.message.contains("600 pixels (30 x 20) exceed the limit max_map_pixels = 599"), "{e}");
    assert!(e.message.contains(r#""limits": {"max_map_pixels": N}"#), "{e}");
    assert!(actgraph_scene::ros_map::load_ros_map_limited(&y, 600).is_ok());
    // a header that claims 4 billion pixels is refused from the header alone
    std::fs::write(dir.join("map.pgm"), b"P5\n65535 65535\n255\n\0\0\0").unwrap();
    let e = actgraph_scene::ros_map::load_ros_map(&y).unwrap_err();
    assert!(e.message.contains("exceed the limit max_map_pixels = 16000000"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
