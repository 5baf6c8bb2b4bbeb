//! XY line charts written as SVG: fan plots and parameter sweeps.
//!
//! Text uses the bundled DejaVu Sans for measurement (see [`super::plot`]),
//! so no system font configuration is needed.

use std::path::Path;

use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::plot::{register_bundled_font, write_svg_text, PlotError, FONT};

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stroke {
    /// Solid line with point markers.
    Solid,
    /// Thin dashed line (reference lines such as n/rev).
    Dashed,
}

/// One curve; `None` values break the line.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend and label text.
    pub name: String,
    /// (x, y) points in order.
    pub points: Vec<(f64, Option<f64>)>,
    /// Line style.
    pub stroke: Stroke,
}

/// A chart: axes, curves and point markers with text.
#[derive(Clone, Debug, PartialEq)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// x-axis caption.
    pub x_label: String,
    /// y-axis caption.
    pub y_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Curves.
    pub series: Vec<Series>,
    /// Marked points with a short text.
    pub marks: Vec<(f64, f64, String)>,
    /// y range; `None` from the data.
    pub y_range: Option<(f64, f64)>,
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 91, 160),
    RGBColor(214, 110, 20),
    RGBColor(44, 150, 60),
    RGBColor(200, 40, 40),
    RGBColor(130, 80, 170),
    RGBColor(140, 86, 75),
    RGBColor(220, 100, 180),
    RGBColor(90, 90, 90),
];

/// Write `chart` to `path` (must end in `.svg`), atomically.
pub fn write_svg(chart: &Chart, path: &Path) -> Result<(), PlotError> {
    if path.extension().and_then(|e| e.to_str()) != Some("svg") {
        return Err(PlotError::UnsupportedFormat {
            path: path.to_path_buf(),
        });
    }
    register_bundled_font()?;
    let svg = render(chart).map_err(|message| PlotError::Backend {
        path: path.to_path_buf(),
        message,
    })?;
    write_svg_text(path, &svg)
}

fn bounds(chart: &Chart) -> ((f64, f64), (f64, f64)) {
    let xs = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0));
    let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let ys = chart
        .series
        .iter()
        .filter(|s| s.stroke == Stroke::Solid)
        .flat_map(|s| s.points.iter().filter_map(|p| p.1));
    let (y0, y1) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
        (a.min(y), b.max(y))
    });
    let (x0, x1) = if x0.is_finite() && x1 > x0 {
        (x0, x1)
    } else {
        (0.0, 1.0)
    };
    let y = chart.y_range.unwrap_or(if y0.is_finite() && y1 > y0 {
        (y0.min(0.0), y1 * 1.05)
    } else {
        (0.0, 1.0)
    });
    ((x0, x1), y)
}

fn render(chart: &Chart) -> Result<String, String> {
    let ((x0, x1), (y0, y1)) = bounds(chart);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 700)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut builder = ChartBuilder::on(&root);
        builder
            .caption(&chart.title, (FONT, 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70);
        let e = |err: DrawingAreaErrorKind<_>| err.to_string();
        if chart.log_x && x0 > 0.0 {
            let mut c = builder
                .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                .map_err(e)?;
            c.configure_mesh()
                .x_desc(&chart.x_label)
                .y_desc(&chart.y_label)
                .label_style((FONT, 14))
                .draw()
                .map_err(e)?;
            draw_series(&mut c, chart, (y0, y1)).map_err(e)?;
        } else {
            let mut c = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(e)?;
            c.configure_mesh()
                .x_desc(&chart.x_label)
                .y_desc(&chart.y_label)
                .label_style((FONT, 14))
                .draw()
                .map_err(e)?;
            draw_series(&mut c, chart, (y0, y1)).map_err(e)?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

fn draw_series<'a, X, Y>(
    c: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>,
    chart: &Chart,
    (y0, y1): (f64, f64),
) -> Result<(), DrawingAreaErrorKind<std::io::Error>>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let mut solid = 0;
    for s in &chart.series {
        // Runs of defined points, clipped to the y range for reference lines.
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for &(x, y) in &s.points {
            match y {
                Some(y) if s.stroke == Stroke::Solid || (y0..=y1).contains(&y) => {
                    if let Some(r) = runs.last_mut() {
                        r.push((x, y));
                    }
                }
                _ => runs.push(Vec::new()),
            }
        }
        match s.stroke {
            Stroke::Solid => {
                let colour = PALETTE[solid % PALETTE.len()];
                solid += 1;
                for run in runs.iter().filter(|r| !r.is_empty()) {
                    c.draw_series(LineSeries::new(run.clone(), colour.stroke_width(2)))?;
                }
                if let Some(&(x, y)) = runs.iter().flatten().last() {
                    c.draw_series(std::iter::once(Text::new(
                        s.name.clone(),
                        (x, y),
                        (FONT, 12).into_font().color(&colour),
                    )))?;
                }
            }
            Stroke::Dashed => {
                let grey = RGBColor(150, 150, 150);
                for run in runs.iter().filter(|r| r.len() > 1) {
                    c.draw_series(std::iter::once(DashedPathElement::new(
                        run.clone(),
                        6,
                        4,
                        grey.stroke_width(1),
                    )))?;
                }
                if let Some(&(x, y)) = runs.iter().flatten().last() {
                    c.draw_series(std::iter::once(Text::new(
                        s.name.clone(),
                        (x, y),
                        (FONT, 11).into_font().color(&grey),
                    )))?;
                }
            }
        }
    }
    for (x, y, text) in &chart.marks {
        c.draw_series(std::iter::once(Circle::new((*x, *y), 4, RED.filled())))?;
        c.draw_series(std::iter::once(Text::new(
            text.clone(),
            (*x, *y),
            (FONT, 10).into_font(),
        )))?;
    }
    Ok(())
}
