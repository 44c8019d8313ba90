//! Figures: the field as a heat map (Figs. 4.5-4.7), the approach
//! trajectory and the held reliability over time (Fig. 4.17 c), as PNG
//! bytes (the `image` crate) or SVG text. Writing files is the caller's
//! business (atomically).

use crate::ApproachReport;
use crate::field::{Field, FieldPerson, ObstaclePotential};
use image::{Rgb, RgbImage};
use std::fmt::Write as _;

/// Distinct colours for people / series.
pub const SERIES: [[u8; 3]; 6] =
    [[214, 39, 40], [31, 119, 180], [44, 160, 44], [255, 127, 14], [148, 103, 189], [23, 190, 207]];

/// A viridis-like colour map for `t` in `[0, 1]`.
pub fn colormap(t: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 6] = [
        [68.0, 1.0, 84.0],
        [65.0, 68.0, 135.0],
        [42.0, 120.0, 142.0],
        [34.0, 168.0, 132.0],
        [122.0, 209.0, 81.0],
        [253.0, 231.0, 37.0],
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let c = |k: usize| (STOPS[i][k] + f * (STOPS[i + 1][k] - STOPS[i][k])).round() as u8;
    [c(0), c(1), c(2)]
}

/// A raster canvas with a world-to-pixel transform.
struct Canvas {
    img: RgbImage,
    min: [f64; 2],
    scale: f64,
    height_px: u32,
}

impl Canvas {
    fn px(&self, x: f64, y: f64) -> (f64, f64) {
        ((x - self.min[0]) * self.scale, self.height_px as f64 - (y - self.min[1]) * self.scale)
    }
    fn put(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as u32) < self.img.width() && (y as u32) < self.img.height() {
            self.img.put_pixel(x as u32, y as u32, Rgb(c));
        }
    }
    fn dot(&mut self, cx: f64, cy: f64, r: f64, c: [u8; 3]) {
        let ri = r.ceil() as i64;
        for dy in -ri..=ri {
            for dx in -ri..=ri {
                if (dx * dx + dy * dy) as f64 <= r * r {
                    self.put(cx.round() as i64 + dx, cy.round() as i64 + dy, c);
                }
            }
        }
    }
    fn line_px(&mut self, a: (f64, f64), b: (f64, f64), width: f64, c: [u8; 3]) {
        let n = ((b.0 - a.0).hypot(b.1 - a.1)).ceil().max(1.0) as usize;
        for i in 0..=n {
            let t = i as f64 / n as f64;
            self.dot(a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1), width * 0.5, c);
        }
    }
    fn line(&mut self, a: [f64; 2], b: [f64; 2], width: f64, c: [u8; 3]) {
        let (pa, pb) = (self.px(a[0], a[1]), self.px(b[0], b[1]));
        self.line_px(pa, pb, width, c);
    }
    fn ring(&mut self, x: f64, y: f64, r_world: f64, width: f64, c: [u8; 3]) {
        let (cx, cy) = self.px(x, y);
        let r = r_world * self.scale;
        let n = (r * 8.0).max(24.0) as usize;
        for i in 0..n {
            let (a0, a1) = (
                i as f64 / n as f64 * std::f64::consts::TAU,
                (i + 1) as f64 / n as f64 * std::f64::consts::TAU,
            );
            self.line_px(
                (cx + r * a0.cos(), cy - r * a0.sin()),
                (cx + r * a1.cos(), cy - r * a1.sin()),
                width,
                c,
            );
        }
    }
    fn arrow(&mut self, x: f64, y: f64, yaw: f64, len: f64, c: [u8; 3]) {
        let tip = [x + len * yaw.cos(), y + len * yaw.sin()];
        self.line([x, y], tip, 3.0, c);
        for s in [-1.0, 1.0] {
            let a = yaw + std::f64::consts::PI - s * 0.5;
            self.line(tip, [tip[0] + 0.35 * len * a.cos(), tip[1] + 0.35 * len * a.sin()], 3.0, c);
        }
    }
    fn cross(&mut self, x: f64, y: f64, size_px: f64, c: [u8; 3]) {
        let (cx, cy) = self.px(x, y);
        self.line_px((cx - size_px, cy - size_px), (cx + size_px, cy + size_px), 4.0, c);
        self.line_px((cx - size_px, cy + size_px), (cx + size_px, cy - size_px), 4.0, c);
    }
}

fn png_bytes(img: &RgbImage) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).expect("encoding a PNG in memory cannot fail");
    out.into_inner()
}

fn people_layer(c: &mut Canvas, people: &[FieldPerson]) {
    for (i, p) in people.iter().enumerate() {
        let col = SERIES[i % SERIES.len()];
        c.ring(p.position.x, p.position.y, 0.3, 3.0, [255, 255, 255]);
        c.ring(p.position.x, p.position.y, 0.3, 1.5, col);
        c.arrow(p.position.x, p.position.y, p.facing, 0.6, [255, 255, 255]);
    }
}

fn cells_per_pixel(w: usize, h: usize) -> u32 {
    ((900.0 / w.max(h) as f64).floor() as u32).clamp(1, 16)
}

/// The field as a heat map (dark: low potential = good), obstacles dark
/// grey, people as rings with facing arrows, the minimum as a red cross and
/// a colour bar on the right (bottom = the minimum, top = 0 and above).
pub fn field_png(
    field: &Field,
    obstacles: &ObstaclePotential,
    people: &[FieldPerson],
    robot: Option<[f64; 3]>,
) -> Vec<u8> {
    let g = field.grid;
    let k = cells_per_pixel(g.width, g.height);
    let (w, h) = (g.width as u32 * k, g.height as u32 * k);
    let bar = 40;
    let mut c = Canvas {
        img: RgbImage::from_pixel(w + bar, h, Rgb([255, 255, 255])),
        min: g.min,
        scale: k as f64 / g.resolution,
        height_px: h,
    };
    let lo = f64::from(field.min_value());
    let hi = 0.0f64.max(lo + 1e-6);
    for iy in 0..g.height {
        for ix in 0..g.width {
            let idx = iy * g.width + ix;
            let col = if obstacles.clearance()[idx] <= 0.0 {
                [90, 90, 90]
            } else {
                colormap((f64::from(field.values[idx]) - lo) / (hi - lo))
            };
            let py0 = (g.height - 1 - iy) as u32 * k;
            for dy in 0..k {
                for dx in 0..k {
                    c.img.put_pixel(ix as u32 * k + dx, py0 + dy, Rgb(col));
                }
            }
        }
    }
    for py in 0..h {
        let col = colormap(1.0 - py as f64 / (h - 1).max(1) as f64);
        for px in w + 10..w + bar - 10 {
            c.img.put_pixel(px, py, Rgb(col));
        }
    }
    people_layer(&mut c, people);
    if let Some([x, y, yaw]) = robot {
        c.ring(x, y, 0.22, 3.0, [0, 160, 255]);
        c.arrow(x, y, yaw, 0.4, [0, 160, 255]);
    }
    let m = field.min_position();
    c.ring(m.x, m.y, 0.12, 3.0, [255, 255, 255]);
    c.cross(m.x, m.y, 9.0, [230, 20, 20]);
    png_bytes(&c.img)
}

/// The approach: the final field faint in the background is not needed, so
/// obstacles (grey), people (rings, facing), the trajectory (blue, start
/// disc, end ring) and the last destination (red cross) on white; below it
/// the held reliability over time, one colour per person, with grid lines
/// every 0.1 and every 5 s.
pub fn approach_png(
    report: &ApproachReport,
    obstacles: &ObstaclePotential,
    people: &[FieldPerson],
) -> Vec<u8> {
    let g = *obstacles.grid();
    let k = cells_per_pixel(g.width, g.height);
    let (w, h) = (g.width as u32 * k, g.height as u32 * k);
    let plot_h = 260u32;
    let mut c = Canvas {
        img: RgbImage::from_pixel(w.max(400), h + plot_h + 20, Rgb([255, 255, 255])),
        min: g.min,
        scale: k as f64 / g.resolution,
        height_px: h,
    };
    for iy in 0..g.height {
        for ix in 0..g.width {
            let cl = obstacles.clearance()[iy * g.width + ix];
            let col = if cl <= 0.0 {
                [110, 110, 110]
            } else {
                let t = (f64::from(cl) / 1.5).min(1.0);
                let v = (215.0 + 40.0 * t) as u8;
                [v, v, v]
            };
            let py0 = (g.height - 1 - iy) as u32 * k;
            for dy in 0..k {
                for dx in 0..k {
                    c.img.put_pixel(ix as u32 * k + dx, py0 + dy, Rgb(col));
                }
            }
        }
    }
    for (i, p) in people.iter().enumerate() {
        let col = SERIES[i % SERIES.len()];
        c.ring(p.position.x, p.position.y, 0.3, 3.0, col);
        c.arrow(p.position.x, p.position.y, p.facing, 0.6, col);
    }
    for wnd in report.trajectory.windows(2) {
        c.line([wnd[0][1], wnd[0][2]], [wnd[1][1], wnd[1][2]], 3.0, [20, 60, 200]);
    }
    if let (Some(first), Some(last)) = (report.trajectory.first(), report.trajectory.last()) {
        let p = c.px(first[1], first[2]);
        c.dot(p.0, p.1, 7.0, [20, 60, 200]);
        c.ring(last[1], last[2], 0.22, 3.0, [20, 60, 200]);
        c.arrow(last[1], last[2], last[3], 0.4, [20, 60, 200]);
    }
    let d = report.final_state.destination;
    c.cross(d[0], d[1], 8.0, [230, 20, 20]);
    // Reliability panel.
    let (x0, y0) = (40.0, (h + 20) as f64);
    let pw = c.img.width() as f64 - 60.0;
    let ph = plot_h as f64 - 30.0;
    let t_max = report.reliability.t.last().copied().unwrap_or(1.0).max(1.0);
    let (r_lo, r_hi) = (0.0, 0.6);
    let to_px = |t: f64, r: f64| (x0 + t / t_max * pw, y0 + ph - (r - r_lo) / (r_hi - r_lo) * ph);
    for i in 0..=6 {
        let r = i as f64 * 0.1;
        let col = if i == 4 || i == 5 { [200, 160, 160] } else { [225, 225, 225] };
        c.line_px(to_px(0.0, r), to_px(t_max, r), 1.0, col);
    }
    let mut t = 0.0;
    while t <= t_max {
        c.line_px(to_px(t, r_lo), to_px(t, r_hi), 1.0, [225, 225, 225]);
        t += 5.0;
    }
    c.line_px(to_px(0.0, r_lo), to_px(t_max, r_lo), 2.0, [0, 0, 0]);
    c.line_px(to_px(0.0, r_lo), to_px(0.0, r_hi), 2.0, [0, 0, 0]);
    for (i, (_, series)) in report.reliability.held.iter().enumerate() {
        let col = SERIES[i % SERIES.len()];
        for (ts, vs) in report.reliability.t.windows(2).zip(series.windows(2)) {
            c.line_px(to_px(ts[0], vs[0]), to_px(ts[1], vs[1]), 2.0, col);
        }
    }
    png_bytes(&c.img)
}

/// The approach as SVG: trajectory over the obstacles and people, and the
/// held reliability over time with labelled axes.
pub fn approach_svg(
    report: &ApproachReport,
    obstacles: &ObstaclePotential,
    people: &[FieldPerson],
) -> String {
    let g = *obstacles.grid();
    let s = 600.0 / (g.width.max(g.height) as f64 * g.resolution);
    let (w, h) = (g.width as f64 * g.resolution * s, g.height as f64 * g.resolution * s);
    let px = |x: f64, y: f64| ((x - g.min[0]) * s, h - (y - g.min[1]) * s);
    let mut o = String::new();
    let total_h = h + 300.0;
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{total_h:.0}" font-family="sans-serif" font-size="12">"#,
        w.max(500.0)
    );
    let _ = writeln!(
        o,
        r#"<rect width="100%" height="100%" fill="white"/><rect width="{w:.1}" height="{h:.1}" fill="none" stroke="black"/>"#
    );
    // Obstacle cells as runs per row.
    let cell = g.resolution * s;
    for iy in 0..g.height {
        let mut ix = 0;
        while ix < g.width {
            if obstacles.clearance()[iy * g.width + ix] <= 0.0 {
                let start = ix;
                while ix < g.width && obstacles.clearance()[iy * g.width + ix] <= 0.0 {
                    ix += 1;
                }
                let (x, y) =
                    px(g.min[0] + start as f64 * g.resolution, g.min[1] + (iy + 1) as f64 * g.resolution);
                let _ = writeln!(
                    o,
                    r##"<rect x="{x:.1}" y="{y:.1}" width="{:.1}" height="{cell:.1}" fill="#777"/>"##,
                    (ix - start) as f64 * cell + 0.3
                );
            } else {
                ix += 1;
            }
        }
    }
    for (i, p) in people.iter().enumerate() {
        let [r, gg, b] = SERIES[i % SERIES.len()];
        let (x, y) = px(p.position.x, p.position.y);
        let (tx, ty) = px(p.position.x + 0.6 * p.facing.cos(), p.position.y + 0.6 * p.facing.sin());
        let _ = writeln!(
            o,
            r#"<circle cx="{x:.1}" cy="{y:.1}" r="{:.1}" fill="none" stroke="rgb({r},{gg},{b})" stroke-width="2"/><line x1="{x:.1}" y1="{y:.1}" x2="{tx:.1}" y2="{ty:.1}" stroke="rgb({r},{gg},{b})" stroke-width="2"/><text x="{:.1}" y="{:.1}">{}</text>"#,
            0.3 * s,
            x + 0.35 * s,
            y - 0.35 * s,
            p.id
        );
    }
    let pts: Vec<String> = report
        .trajectory
        .iter()
        .map(|r| {
            let (x, y) = px(r[1], r[2]);
            format!("{x:.1},{y:.1}")
        })
        .collect();
    let _ = writeln!(
        o,
        r##"<polyline points="{}" fill="none" stroke="#1439c8" stroke-width="2"/>"##,
        pts.join(" ")
    );
    let d = report.final_state.destination;
    let (dx, dy) = px(d[0], d[1]);
    let _ = writeln!(
        o,
        r##"<text x="{dx:.1}" y="{dy:.1}" fill="#e61414" text-anchor="middle" dominant-baseline="middle" font-size="18">×</text>"##
    );
    // Reliability panel.
    let (x0, y0, pw, ph) = (50.0, h + 30.0, w.max(500.0) - 80.0, 220.0);
    let t_max = report.reliability.t.last().copied().unwrap_or(1.0).max(1.0);
    let tp = |t: f64, r: f64| (x0 + t / t_max * pw, y0 + ph - r / 0.6 * ph);
    for i in 0..=6 {
        let r = i as f64 * 0.1;
        let (a, b) = (tp(0.0, r), tp(t_max, r));
        let _ = writeln!(
            o,
            r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{r:.1}</text>"##,
            a.0,
            a.1,
            b.0,
            b.1,
            a.0 - 4.0,
            a.1 + 4.0
        );
    }
    let (ax, ay) = tp(t_max, 0.0);
    let _ = writeln!(
        o,
        r#"<text x="{ax:.1}" y="{:.1}" text-anchor="end">t = {t_max:.1} s</text><text x="{x0:.1}" y="{:.1}">held image reliability</text>"#,
        ay + 16.0,
        y0 - 6.0
    );
    for (i, (id, series)) in report.reliability.held.iter().enumerate() {
        let [r, gg, b] = SERIES[i % SERIES.len()];
        let pts: Vec<String> = report
            .reliability
            .t
            .iter()
            .zip(series)
            .map(|(t, v)| {
                let (x, y) = tp(*t, *v);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let _ = writeln!(
            o,
            r#"<polyline points="{}" fill="none" stroke="rgb({r},{gg},{b})" stroke-width="1.5"/><text x="{:.1}" y="{:.1}" fill="rgb({r},{gg},{b})">{id}</text>"#,
            pts.join(" "),
            x0 + 10.0 + 90.0 * i as f64,
            y0 + 14.0
        );
    }
    o.push_str("</svg>\n");
    o
}

/// Data and fit: measured reliability over distance (dots, coloured by
/// angle band 0-30, 30-60, 60-90, >90 degrees) and the fitted model at
/// 0, 45, 90 and 135 degrees (lines in the same colours); grid lines every
/// 0.5 m and 0.1.
pub fn fit_png(data: &[crate::fit::Sample], model: &dyn crate::ReliabilityModel) -> Vec<u8> {
    let (w, h) = (800u32, 500u32);
    let mut c = Canvas {
        img: RgbImage::from_pixel(w, h, Rgb([255, 255, 255])),
        min: [0.0, 0.0],
        scale: 1.0,
        height_px: h,
    };
    let d_max = data.iter().map(|s| s.d).fold(1.0, f64::max) * 1.05;
    let r_max = data.iter().map(|s| s.r).fold(0.1, f64::max).max(model.evaluate(d_max * 0.5, 0.0)) * 1.1;
    let (x0, y0, pw, ph) = (50.0, 20.0, w as f64 - 70.0, h as f64 - 60.0);
    let to = |d: f64, r: f64| (x0 + d / d_max * pw, y0 + ph - r / r_max * ph);
    let mut d = 0.0;
    while d <= d_max {
        c.line_px(to(d, 0.0), to(d, r_max), 1.0, [225, 225, 225]);
        d += 0.5;
    }
    let mut r = 0.0;
    while r <= r_max {
        c.line_px(to(0.0, r), to(d_max, r), 1.0, [225, 225, 225]);
        r += 0.1;
    }
    c.line_px(to(0.0, 0.0), to(d_max, 0.0), 2.0, [0, 0, 0]);
    c.line_px(to(0.0, 0.0), to(0.0, r_max), 2.0, [0, 0, 0]);
    let band = |phi_deg: f64| ((phi_deg / 30.0).floor() as usize).min(3);
    let bands = if model.uses_angle() { 4 } else { 1 };
    for (b, &colour) in SERIES.iter().enumerate().take(bands) {
        let phi = (b as f64 * 45.0).to_radians();
        let n = 400;
        for i in 0..n {
            let (da, db) = (i as f64 / n as f64 * d_max, (i + 1) as f64 / n as f64 * d_max);
            c.line_px(to(da, model.evaluate(da, phi)), to(db, model.evaluate(db, phi)), 2.0, colour);
        }
    }
    for s in data {
        let col = if model.uses_angle() { SERIES[band(s.phi.to_degrees())] } else { SERIES[0] };
        let (px, py) = to(s.d, s.r);
        c.dot(px, py, 3.5, [0, 0, 0]);
        c.dot(px, py, 2.5, col);
    }
    png_bytes(&c.img)
}
