//! One study's plot: RMSE against GPU ms, log-log, each setting labelled, the Pareto front drawn
//! (for trade-off studies) and the default marked. SVG, drawn by `plotters`.

use std::path::Path;

use plotters::prelude::*;

use super::Measured;

pub fn write(path: &Path, m: &Measured) -> Result<(), Box<dyn std::error::Error>> {
    // Log axes need positive values: a zero (no timestamps, an exact result) sits at the floor.
    let floor = |v: f64, min: f64| if v > min { v } else { min };
    let points: Vec<(f64, f64)> = m
        .rows
        .iter()
        .map(|r| (floor(r.gpu_ms, 1e-4), floor(r.rmse, 1e-7)))
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in &points {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    // Some room around the points (and a span even where they coincide), more on the right
    // for the labels and at the top for the legend.
    let (x0, x1) = (x0 / 1.4, (x1 * 2.5).max(x0 * 4.0));
    let (y0, y1) = (y0 / 1.4, (y1 * 2.5).max(y0 * 4.0));

    let root = SVGBackend::new(path, (720, 460)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(m.study.name, ("sans-serif", 20))
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(72)
        // Base 2 in time: ticks at powers of two, so that a span under a decade still has some.
        .build_cartesian_2d((x0..x1).log_scale().base(2.0), (y0..y1).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("GPU ms (log)")
        .y_desc("RMSE against the truth (log)")
        .x_label_formatter(&|v| match *v {
            v if v >= 10.0 => format!("{v:.0}"),
            v if v >= 1.0 => format!("{v:.1}"),
            v => format!("{v:.3}"),
        })
        .y_label_formatter(&|v| format!("{v:.1e}"))
        .draw()?;
    if m.study.kind.is_tradeoff() {
        let front: Vec<(f64, f64)> = m.pareto().iter().map(|&i| points[i]).collect();
        chart
            .draw_series(LineSeries::new(front, BLUE.stroke_width(2)))?
            .label("Pareto front")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLUE.stroke_width(2)));
    }
    chart
        .draw_series(points.iter().map(|&p| Circle::new(p, 4, BLACK.filled())))?
        .label("settings")
        .legend(|(x, y)| Circle::new((x + 9, y), 4, BLACK.filled()));
    if let Some(i) = m.rows.iter().position(|r| r.default) {
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                points[i],
                9,
                RED.filled(),
            )))?
            .label("default")
            .legend(|(x, y)| TriangleMarker::new((x + 9, y), 6, RED.filled()));
    }
    // Labels alternate above and below their points, so that neighbours do not overprint.
    chart.draw_series(points.iter().zip(&m.rows).enumerate().map(|(i, (&p, r))| {
        let offset = if i % 2 == 0 { (8, -16) } else { (8, 6) };
        EmptyElement::at(p) + Text::new(r.setting.clone(), offset, ("sans-serif", 12))
    }))?;
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    root.present()?;
    Ok(())
}
