//! The cost of a PNG figure: a 200 x 200-cell field drawn as SVG, and that
//! SVG rendered to PNG by resvg with the shipped font.

use actgraph_render::{FieldFigure, GridFrame, PersonMark, field_svg, svg_to_png};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn field(values: &[f32], people: &[PersonMark]) -> String {
    field_svg(&FieldFigure {
        title: "bench \u{2014} multimodal potential field",
        subtitle: "200 x 200 cells of 0.05 m",
        grid: GridFrame { min: [0.0, 0.0], resolution: 0.05, width: 200, height: 200 },
        values,
        blocked: &[],
        value_label: "potential P",
        range: None,
        people,
        minimum: Some([5.0, 5.0]),
        robot: Some([1.0, 1.0, 0.0]),
        robot_radius: 0.2,
        candidates: &[],
    })
}

fn bench(c: &mut Criterion) {
    let values: Vec<f32> = (0..200 * 200)
        .map(|k| {
            let (x, y) = ((k % 200) as f32 - 100.0, (k / 200) as f32 - 100.0);
            -(-(x * x + y * y) / 2000.0).exp()
        })
        .collect();
    let people: Vec<PersonMark> = (0..3)
        .map(|i| PersonMark { id: format!("person{i}"), position: [3.0 + 2.0 * i as f64, 6.0], facing: -1.5 })
        .collect();
    let svg = field(&values, &people);
    c.bench_function("field_svg_200x200", |b| b.iter(|| field(black_box(&values), &people)));
    c.bench_function("svg_to_png_field_200x200", |b| b.iter(|| svg_to_png(black_box(&svg), 1.0).unwrap()));
}

criterion_group!(benches, bench);
criterion_main!(benches);
