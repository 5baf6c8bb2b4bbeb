//! SVG plot of time histories (one panel per column, against the first column `time`).

use std::path::Path;

use plotters::prelude::*;

use super::plot::{font, register_bundled_font, write_svg_text, PlotError};

const WIDTH: u32 = 900;
const PANEL_HEIGHT: u32 = 220;
/// Most panels drawn; further columns are left out (the CSV has them all).
pub const MAX_PANELS: usize = 8;
/// Most points drawn per panel (every k-th sample beyond).
const MAX_POINTS: usize = 4000;

/// Draw `columns[1..]` against `columns[0]` to `path` (SVG), titled `title`.
///
/// # Errors
/// [`PlotError`] for a path not ending in `.svg`, a font or drawing failure, or I/O.
pub fn time_histories(
    path: &Path,
    title: &str,
    names: &[String],
    columns: &[Vec<f64>],
) -> Result<(), PlotError> {
    if path.extension().and_then(|e| e.to_str()) != Some("svg") {
        return Err(PlotError::UnsupportedFormat {
            path: path.to_path_buf(),
        });
    }
    register_bundled_font()?;
    let panels = (names.len().saturating_sub(1)).min(MAX_PANELS);
    let height = 60 + PANEL_HEIGHT * panels.max(1) as u32;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
        let e = |err: DrawingAreaErrorKind<_>| PlotError::Backend {
            path: path.to_path_buf(),
            message: err.to_string(),
        };
        root.fill(&WHITE).map_err(e)?;
        let (head, body) = root.split_vertically(60);
        head.titled(title, font(22.0).color(&BLACK)).map_err(e)?;
        let t = &columns[0];
        let stride = (t.len() / MAX_POINTS).max(1);
        let (t0, t1) = (
            t.first().copied().unwrap_or(0.0),
            t.last().copied().unwrap_or(1.0),
        );
        for (p, area) in body
            .split_evenly((panels.max(1), 1))
            .iter()
            .enumerate()
            .take(panels)
        {
            let y = &columns[p + 1];
            let (lo, hi) = y
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                });
            let pad = ((hi - lo) * 0.05).max(1e-12 * hi.abs().max(1.0));
            let mut chart = ChartBuilder::on(area)
                .caption(&names[p + 1], font(16.0).color(&BLACK))
                .margin(6)
                .x_label_area_size(26)
                .y_label_area_size(80)
                .build_cartesian_2d(t0..t1.max(t0 + 1e-12), (lo - pad)..(hi + pad))
                .map_err(e)?;
            chart
                .configure_mesh()
                .x_desc("time [s]")
                .label_style(font(13.0).color(&BLACK))
                .max_light_lines(0)
                .draw()
                .map_err(e)?;
            chart
                .draw_series(LineSeries::new(
                    t.iter().zip(y).step_by(stride).map(|(&a, &b)| (a, b)),
                    RGBColor(31, 91, 160).stroke_width(1),
                ))
                .map_err(e)?;
        }
        root.present().map_err(e)?;
    }
    write_svg_text(path, &svg)
}
