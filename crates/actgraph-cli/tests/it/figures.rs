//! Every PNG the command line writes is its SVG rendered with the shipped
//! font: it has a title, a legend and a scale, all with visible text.
//! Checked on the pixels: the title band and the legend box hold dark
//! (text) pixels, and the people's colours appear.

use crate::common::{TempDir, stdout_of};
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 temp path")
}

fn decode(file: &Path) -> image::RgbImage {
    image::open(file).unwrap_or_else(|e| panic!("{}: not an image: {e}", file.display())).to_rgb8()
}

/// Pixels in `[x0, x1) x [y0, y1)` darker than mid grey (text, lines).
fn dark(img: &image::RgbImage, (x0, y0): (u32, u32), (x1, y1): (u32, u32)) -> usize {
    let (x1, y1) = (x1.min(img.width()), y1.min(img.height()));
    (y0..y1)
        .flat_map(|y| (x0..x1).map(move |x| (x, y)))
        .filter(|&(x, y)| img.get_pixel(x, y).0.iter().map(|c| u32::from(*c)).sum::<u32>() < 250)
        .count()
}

fn has_colour(img: &image::RgbImage, rgb: [u8; 3]) -> bool {
    img.pixels().any(|p| p.0.iter().zip(rgb).all(|(a, b)| a.abs_diff(b) <= 2))
}

/// The title (top band, from the left margin) and the legend (its
/// "Legend" heading, top right) carry text.
fn assert_title_and_legend(img: &image::RgbImage, what: &str) {
    assert!(dark(img, (16, 14), (400, 36)) > 150, "{what}: no title text");
    let w = img.width();
    assert!(dark(img, (w - 16 - 215, 58), (w - 16, 90)) > 40, "{what}: no legend text");
}

#[test]
fn field_png_has_title_colour_bar_legend_and_people_colours() {
    let dir = TempDir::new("field-png");
    let png = dir.join("field.png");
    stdout_of(&["field", "fixtures/scenes/hri-2.1.json", "--json", "--png", s(&png)], 0);
    let img = decode(&png);
    assert_title_and_legend(&img, "field --png");
    // The first two people's colours (orange, pink) are drawn.
    assert!(has_colour(&img, [0xff, 0x7f, 0x0e]) && has_colour(&img, [0xe3, 0x77, 0xc2]));
}

#[test]
fn approach_png_and_svg_are_one_figure() {
    let dir = TempDir::new("approach-png");
    let (png, svg) = (dir.join("a.png"), dir.join("a.svg"));
    stdout_of(&["approach", "fixtures/scenes/hri-1.1.json", "--json", "--png", s(&png), "--svg", s(&svg)], 0);
    let text = std::fs::read_to_string(&svg).unwrap();
    for needle in [
        ">Legend<",
        "class=\"scale-bar\"",
        ">time (s)<",
        "class=\"trajectory\"",
        " \u{2014} approaching people<",
    ] {
        assert!(text.contains(needle), "approach --svg: {needle} missing");
    }
    let img = decode(&png);
    assert_title_and_legend(&img, "approach --png");
    let width: f64 =
        text.split("width=\"").nth(1).and_then(|r| r.split('"').next()).unwrap().parse().unwrap();
    assert_eq!(img.width(), width.ceil() as u32, "the PNG is the SVG at one pixel per unit");
}

#[test]
fn fit_model_png_has_axes_and_legend() {
    let dir = TempDir::new("fit-png");
    // Rows of a smooth falling reliability over distance, at two angles.
    let mut csv = String::from("d,phi_deg,reliability\n");
    for i in 1..=30 {
        let d = f64::from(i) * 0.2;
        for phi in [0.0, 60.0] {
            let r = 0.9 * (-0.4 * d).exp() * (1.0 - phi / 200.0);
            csv.push_str(&format!("{d:.2},{phi:.1},{r:.4}\n"));
        }
    }
    let data = dir.write("rows.csv", &csv);
    let png = dir.join("fit.png");
    stdout_of(&["fit-model", s(&data), "--model", "image", "--json", "--png", s(&png)], 0);
    let img = decode(&png);
    assert_title_and_legend(&img, "fit-model --png");
    // The x axis caption sits under the plot area, centred.
    let h = img.height();
    assert!(dark(&img, (300, h - 40), (480, h - 16)) > 60, "no x axis caption");
}

#[test]
fn plan_svg_layouts() {
    let dir = TempDir::new("plan-layout");
    let (grid, row) = (dir.join("grid.svg"), dir.join("row.svg"));
    let scene = "fixtures/scenes/astron-exp3-3.3.json";
    stdout_of(&["plan", scene, "--svg", s(&grid)], 0);
    stdout_of(&["plan", scene, "--svg", s(&row), "--layout", "row"], 0);
    let width = |f: &Path| -> f64 {
        let t = std::fs::read_to_string(f).unwrap();
        t.split("width=\"").nth(1).and_then(|r| r.split('"').next()).unwrap().parse().unwrap()
    };
    assert!(width(&grid) <= 1200.0, "grid layout is {} px wide", width(&grid));
    assert!(width(&row) > width(&grid));
    let text = std::fs::read_to_string(&grid).unwrap();
    // Each of the six layers ends one strategy; each panel draws its own.
    assert_eq!(text.matches("<g class=\"panel\"").count(), 6);
    assert_eq!(text.matches("<g class=\"strategy\"").count(), 6, "one strategy per panel");
    let bad = crate::common::actgraph(["plan", scene, "--svg", s(&dir.join("x.svg")), "--layout", "column"]);
    assert_eq!(bad.code, Some(2), "{bad:?}");
    assert!(!dir.join("x.svg").exists());
}

#[test]
fn field_action_draws_one_action_models_field_and_its_candidates() {
    let dir = TempDir::new("field-action");
    let png = dir.join("model.png");
    let scene = "fixtures/scenes/exp2-handover-p5.json";
    let out = stdout_of(&["field", scene, "--action", "handover", "--json", "--png", s(&png)], 0);
    let img = decode(&png);
    assert_title_and_legend(&img, "field --action --png");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // The goal relations name one person; the model's group takes the table's three.
    assert_eq!(v["target"], "person5a");
    let ids: Vec<&str> = v["people"].as_array().unwrap().iter().map(|p| p["id"].as_str().unwrap()).collect();
    assert_eq!(ids, ["person5a", "person5b", "person5c"]);
    let candidates = v["candidates"].as_array().unwrap();
    assert!(!candidates.is_empty() && candidates.len() <= 16);
    assert_eq!(v["best"], candidates[0]);
    let at = |c: &serde_json::Value| [c["position"][0].as_f64().unwrap(), c["position"][1].as_f64().unwrap()];
    for (i, c) in candidates.iter().enumerate() {
        let r = c["reliability"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&r), "candidate {i}: reliability {r}");
        if i > 0 {
            // best first by potential, and the suppression keeps them apart
            assert!(c["potential"].as_f64() >= candidates[i - 1]["potential"].as_f64());
        }
        for d in &candidates[..i] {
            let (p, q) = (at(c), at(d));
            assert!((p[0] - q[0]).hypot(p[1] - q[1]) >= 0.4 - 1e-9, "candidates {i} too close");
        }
    }
    // The plan executes the hand-over at one of these candidates, with its reliability.
    let plan: serde_json::Value = serde_json::from_str(&stdout_of(&["plan", scene, "--json"], 0)).unwrap();
    let best = plan["best"].as_u64().unwrap() as usize;
    let step = plan["strategies"][best - 1]["steps"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["action"] == "handover")
        .expect("a hand-over step")
        .clone();
    let (p, r) = (at(&serde_json::json!({"position": step["at"]})), step["reliability"].as_f64().unwrap());
    assert!(
        candidates.iter().any(|c| {
            let q = at(c);
            (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-3 && (c["reliability"].as_f64().unwrap() - r).abs() < 1e-3
        }),
        "the plan's hand-over at {p:?} (r {r}) is not one of the field's candidates"
    );
}

#[test]
fn field_action_refuses_what_it_cannot_draw() {
    let dir = TempDir::new("field-action-bad");
    let png = dir.join("never.png");
    let p5 = "fixtures/scenes/exp2-handover-p5.json";
    for (args, needle) in [
        (vec!["field", p5, "--action", "nope", "--png", s(&png)], "--action: no action 'nope'"),
        (
            vec!["field", p5, "--action", "handover", "--target", "ghost", "--png", s(&png)],
            "--target: no object 'ghost'",
        ),
        (
            vec!["field", "fixtures/scenes/hri-2.1.json", "--action", "handover", "--png", s(&png)],
            "--action: the scene has no knowledge",
        ),
    ] {
        let run = crate::common::actgraph(&args);
        assert_eq!(run.code, Some(2), "{args:?}: {run:#?}");
        assert!(run.stderr.contains(needle), "{args:?}: {}", run.stderr);
        assert!(!png.exists(), "{args:?}: wrote a figure");
    }
}
