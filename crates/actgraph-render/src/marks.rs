//! Shared marks of the HRI figures: round tick values and their labels, the
//! colour map and its colour bar, people, the minimum's cross and the robot.

use crate::canvas::{PathData, Svg, num};
use crate::palette;
use crate::scene_layer::HALO;

/// Colours of people (and their series in charts), in order; none is grey,
/// the obstacle colour, nor the trajectory blue or the minimum's red.
pub(crate) const PEOPLE: [&str; 6] = ["#ff7f0e", "#e377c2", "#17becf", "#8c564b", "#bcbd22", "#9467bd"];

/// The colour of person (or series) `i`.
pub(crate) fn person_color(i: usize) -> &'static str {
    PEOPLE[i % PEOPLE.len()]
}

/// The robot and its trajectory.
pub(crate) const ROBOT: &str = "#1439c8";
/// The minimum / destination cross.
pub(crate) const MINIMUM: &str = "#e61414";

/// Round tick values covering `[lo, hi]`, about `n` of them (steps of 1, 2
/// or 5 times a power of ten), and the step.
pub(crate) fn ticks(lo: f64, hi: f64, n: usize) -> (Vec<f64>, f64) {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        let v = if lo.is_finite() { lo } else { 0.0 };
        return (vec![v], 1.0);
    }
    let raw = (hi - lo) / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * mag).find(|s| *s >= raw).unwrap_or(10.0 * mag);
    // A little slack, so that 0.6 / 0.1 = 5.999... still gives the tick 0.6.
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    let values = (first..=last).map(|k| k as f64 * step).collect();
    (values, step)
}

/// A tick label with as many decimals as the step needs (`-0` is `0`).
pub(crate) fn tick_label(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 { 0 } else { (-step.log10().floor()) as usize };
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// A viridis-like colour map for `t` in `[0, 1]` (dark purple to yellow).
pub(crate) fn colormap(t: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 6] = [
        [68.0, 1.0, 84.0],
        [65.0, 68.0, 135.0],
        [42.0, 120.0, 142.0],
        [34.0, 168.0, 132.0],
        [122.0, 209.0, 81.0],
        [253.0, 231.0, 37.0],
    ];
    let t = (if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 }) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let c = |k: usize| (STOPS[i][k] + f * (STOPS[i + 1][k] - STOPS[i][k])).round() as u8;
    [c(0), c(1), c(2)]
}

/// `#rrggbb` of a colour.
pub(crate) fn hex([r, g, b]: [u8; 3]) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// Width of the colour bar block: bar, tick labels and gap (px).
pub(crate) const COLOUR_BAR_WIDTH: f64 = 96.0;

/// A vertical colour bar with its top-left corner at `(x, y)`, `height` px
/// tall, for values `lo` (bottom) to `hi` (top), with round tick values and
/// `label` above it.
pub(crate) fn draw_colour_bar(svg: &mut Svg, (x, y): (f64, f64), height: f64, lo: f64, hi: f64, label: &str) {
    const BAR: f64 = 16.0;
    const STOPS: usize = 16;
    svg.open_group("class=\"colour-bar\"");
    let mut stops = String::new();
    for k in 0..=STOPS {
        let t = k as f64 / STOPS as f64;
        // The gradient runs from the top (hi) to the bottom (lo).
        stops.push_str(&format!("<stop offset=\"{}\" stop-color=\"{}\"/>", num(t), hex(colormap(1.0 - t))));
    }
    svg.raw(&format!(
        "<defs><linearGradient id=\"colour-bar-gradient\" x1=\"0\" y1=\"0\" x2=\"0\" y2=\"1\">{stops}</linearGradient></defs>\n"
    ));
    svg.text(
        (x, y - 8.0),
        label,
        &format!("font-size=\"11\" font-weight=\"bold\" fill=\"{}\"", palette::TEXT),
    );
    svg.rect(
        (x, y),
        (BAR, height),
        "fill=\"url(#colour-bar-gradient)\" stroke=\"#444444\" stroke-width=\"1\"",
    );
    let (values, step) = ticks(lo, hi, 5);
    for v in values {
        let py = y + height * (1.0 - (v - lo) / (hi - lo).max(f64::MIN_POSITIVE));
        svg.line((x + BAR, py), (x + BAR + 4.0, py), "stroke=\"#444444\" stroke-width=\"1\"");
        svg.text(
            (x + BAR + 7.0, py + 4.0),
            &tick_label(v, step),
            &format!("font-size=\"11\" fill=\"{}\"", palette::TEXT),
        );
    }
    svg.close_group();
}

/// A person at pixel `p`: a disc in its colour with a white rim, a facing
/// arrow of `arrow` px and its id beside it.
pub(crate) fn draw_person(
    svg: &mut Svg,
    p: (f64, f64),
    facing: f64,
    r: f64,
    arrow: f64,
    colour: &str,
    id: &str,
) {
    let tip = (p.0 + arrow * facing.cos(), p.1 - arrow * facing.sin());
    svg.line(p, tip, "stroke=\"#ffffff\" stroke-width=\"5\" stroke-linecap=\"round\"");
    svg.line(p, tip, &format!("stroke=\"{colour}\" stroke-width=\"2.5\" stroke-linecap=\"round\""));
    let mut d = PathData::new();
    d.disc(p, r);
    svg.path(&d, &format!("fill=\"{colour}\" stroke=\"#ffffff\" stroke-width=\"2\""));
    svg.text(
        (p.0 + r + 4.0, p.1 - r - 2.0),
        id,
        &format!("font-size=\"12\" font-weight=\"bold\" fill=\"{colour}\" {HALO}"),
    );
}

/// A cross of half-size `s` px at pixel `p`, white-rimmed.
pub(crate) fn draw_cross(svg: &mut Svg, p: (f64, f64), s: f64, colour: &str) {
    let mut d = PathData::new();
    d.move_to((p.0 - s, p.1 - s)).line_to((p.0 + s, p.1 + s));
    d.move_to((p.0 - s, p.1 + s)).line_to((p.0 + s, p.1 - s));
    svg.path(&d, "stroke=\"#ffffff\" stroke-width=\"6\" stroke-linecap=\"round\"");
    svg.path(&d, &format!("stroke=\"{colour}\" stroke-width=\"3\" stroke-linecap=\"round\""));
}

/// The robot at pixel `p` facing `yaw`: a ring of `r` px with a heading line.
pub(crate) fn draw_robot(svg: &mut Svg, p: (f64, f64), yaw: f64, r: f64) {
    let mut d = PathData::new();
    d.disc(p, r);
    svg.path(&d, &format!("fill=\"{ROBOT}\" fill-opacity=\"0.2\" stroke=\"{ROBOT}\" stroke-width=\"2.5\""));
    let tip = (p.0 + 1.6 * r * yaw.cos(), p.1 - 1.6 * r * yaw.sin());
    svg.line(p, tip, &format!("stroke=\"{ROBOT}\" stroke-width=\"2.5\" stroke-linecap=\"round\""));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_inside() {
        let (v, s) = ticks(-3.7, 0.0, 5);
        assert_eq!(s, 1.0);
        assert_eq!(v, vec![-3.0, -2.0, -1.0, 0.0]);
        let (v, s) = ticks(0.0, 0.6, 6);
        assert!((s - 0.1).abs() < 1e-12);
        assert_eq!(v.len(), 7);
        let labels: Vec<String> = v.iter().map(|x| tick_label(*x, s)).collect();
        assert_eq!(labels, ["0.0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6"]);
        assert_eq!(ticks(1.0, 1.0, 5).0, vec![1.0]);
        assert_eq!(ticks(f64::NAN, 1.0, 5).0, vec![0.0]);
        assert_eq!(tick_label(-0.0, 0.5), "0.0");
        assert_eq!(tick_label(-2.0, 1.0), "-2");
    }

    #[test]
    fn colormap_runs_dark_to_light() {
        let lum = |c: [u8; 3]| u32::from(c[0]) + u32::from(c[1]) + u32::from(c[2]);
        assert_eq!(colormap(0.0), [68, 1, 84]);
        assert_eq!(colormap(1.0), [253, 231, 37]);
        assert!(lum(colormap(0.2)) < lum(colormap(0.8)));
        assert_eq!(colormap(f64::NAN), colormap(0.0));
        assert_eq!(hex([255, 0, 16]), "#ff0010");
    }
}
