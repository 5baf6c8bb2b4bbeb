//! Mode-shape plots: one panel per elastic mode, the nodes of the drive
//! train along x, written as SVG.
//!
//! The content is that of the mode-shape figures of seed 000 (Li,
//! Masarati & Wang, Figs. 8-13; their captions only survive in the seed
//! text): node angles referred to the reference speed and normalised to
//! max |phi| = 1, plotted against the nodes of the train.
//!
//! # Node order
//!
//! The x axis lists the nodes in a depth-first walk of the tree from the
//! reference node (shafts and gear meshes are the edges). At every junction
//! the smaller branch is walked first, so each branch is a contiguous run of
//! x positions. Every edge is drawn as a segment between the x positions of
//! its two nodes: a branch starts again at its junction node instead of
//! continuing the previous branch's line. Shafts are solid lines, gear
//! meshes dashed.
//!
//! # Size limits
//!
//! At most [`MAX_DRAWN_NODES`] nodes are drawn: larger models are drawn with
//! every k-th node of the depth-first order (the figure title says so), each
//! joined to its nearest drawn ancestor. At most [`MAX_PANELS`] modes are
//! drawn. Text is emitted as SVG `<text>` in the `sans-serif` family; the
//! bundled DejaVu Sans (`assets/fonts/`) is used only to measure labels, so
//! no system font configuration is needed to write a plot.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, FontTransform};

use crate::analysis::{Method, ModalResult};
use crate::model::{Model, NodeId};

/// Most nodes drawn in one panel; larger models are drawn with every k-th node.
pub const MAX_DRAWN_NODES: usize = 2000;

/// Most mode panels in one figure.
pub const MAX_PANELS: usize = 24;

/// Why a plot could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The file name does not end in `.svg`.
    #[error("cannot write the plot `{}`: only SVG plots are supported; give a file name ending in .svg", .path.display())]
    UnsupportedFormat {
        /// Output path as given.
        path: PathBuf,
    },
    /// Nothing to draw: no elastic mode in the result (or `max_modes` is 0).
    #[error("no elastic modes to plot: the result holds {modes} mode(s), {rigid} of them rigid-body, and at most {max_modes} were asked for")]
    NoElasticModes {
        /// Modes in the result.
        modes: usize,
        /// Rigid-body modes among them.
        rigid: usize,
        /// The `max_modes` argument.
        max_modes: usize,
    },
    /// A mode shape does not have one value per node.
    #[error("mode {mode} has {found} shape values but the model has {expected} nodes; the result does not belong to this model")]
    ShapeLength {
        /// Elastic mode number (1-based, as in the panel titles).
        mode: usize,
        /// Nodes in the model.
        expected: usize,
        /// Values in the shape.
        found: usize,
    },
    /// A mode shape value is NaN or infinite.
    #[error(
        "mode {mode} has the non-finite shape value {value} at node `{node}`; nothing was plotted"
    )]
    NonFiniteShape {
        /// Elastic mode number (1-based).
        mode: usize,
        /// Name of the node.
        node: String,
        /// The offending value.
        value: f64,
    },
    /// A mode's frequency is NaN or infinite.
    #[error("mode {mode} has the non-finite frequency {value} Hz; nothing was plotted")]
    NonFiniteFrequency {
        /// Elastic mode number (1-based).
        mode: usize,
        /// The offending value.
        value: f64,
    },
    /// The bundled font could not be parsed (the asset file is damaged).
    #[error(
        "the bundled font assets/fonts/DejaVuSans.ttf could not be loaded; the build is damaged"
    )]
    Font,
    /// The drawing backend failed.
    #[error("cannot draw the plot `{}`: {message}", .path.display())]
    Backend {
        /// Output path.
        path: PathBuf,
        /// The backend's own error text.
        message: String,
    },
    /// The file could not be written.
    #[error("cannot write the plot `{}`: {source}", .path.display())]
    Io {
        /// Output path.
        path: PathBuf,
        /// Underlying error.
        source: std::io::Error,
    },
}

/// A frequency as printed in the panel titles: two decimals (`12.15`), or
/// four significant digits in exponent notation below 0.1 Hz and from 1e6 Hz.
pub fn frequency_label(hz: f64) -> String {
    if hz == 0.0 || (0.1..1e6).contains(&hz.abs()) || !hz.is_finite() {
        format!("{hz:.2}")
    } else {
        format!("{hz:.3e}")
    }
}

/// Draw the mode shapes along the drive train and write them as an SVG file.
///
/// One panel per elastic mode (rigid-body modes are skipped), at most
/// `max_modes` (and at most [`MAX_PANELS`]) in ascending order, titled
/// `Mode k: f = 12.15 Hz (TMM)` with k counting elastic modes. Panels are
/// stacked in one column, or in two columns (filled column by column) when
/// there are more than four; all panels share the node axis, labelled under
/// the last panel of each column. The y axis is the node angle referred to
/// the reference speed, normalised to max |phi| = 1 (a shape whose largest
/// value exceeds 1 is rescaled to 1), from -1.1 to 1.1.
///
/// The file is written atomically (a `.partial` file, then a rename): on
/// any error nothing is left at `path`.
///
/// # Errors
///
/// [`PlotError::UnsupportedFormat`] unless `path` ends in `.svg`;
/// [`PlotError::NoElasticModes`] when nothing is left to draw;
/// [`PlotError::ShapeLength`], [`PlotError::NonFiniteShape`] and
/// [`PlotError::NonFiniteFrequency`] for a result that does not fit the
/// model or holds NaN; [`PlotError::Io`] when the file cannot be written.
pub fn mode_shapes(
    model: &Model,
    result: &ModalResult,
    path: &Path,
    max_modes: usize,
) -> Result<(), PlotError> {
    let is_svg = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    if !is_svg {
        return Err(PlotError::UnsupportedFormat {
            path: path.to_path_buf(),
        });
    }
    let (panels, elastic_total) = select_panels(model, result, max_modes)?;
    register_bundled_font()?;
    let layout = Layout::new(model);
    let svg = render(model, result.method, &panels, elastic_total, &layout).map_err(|message| {
        PlotError::Backend {
            path: path.to_path_buf(),
            message,
        }
    })?;
    write_svg_text(path, &svg)
}

/// One mode to draw.
struct Panel {
    /// Elastic mode number, 1-based.
    number: usize,
    frequency_hz: f64,
    /// Shape by node index, max |.| <= 1.
    shape: Vec<f64>,
}

/// The elastic modes to draw, checked, and the number of elastic modes in the result.
fn select_panels(
    model: &Model,
    result: &ModalResult,
    max_modes: usize,
) -> Result<(Vec<Panel>, usize), PlotError> {
    let elastic: Vec<_> = result.modes.iter().filter(|m| !m.rigid).collect();
    let wanted = max_modes.min(MAX_PANELS).min(elastic.len());
    if wanted == 0 || model.nodes.is_empty() {
        return Err(PlotError::NoElasticModes {
            modes: result.modes.len(),
            rigid: result.modes.len() - elastic.len(),
            max_modes,
        });
    }
    let mut panels = Vec::with_capacity(wanted);
    for (i, mode) in elastic.iter().take(wanted).enumerate() {
        let number = i + 1;
        if !mode.frequency_hz.is_finite() {
            return Err(PlotError::NonFiniteFrequency {
                mode: number,
                value: mode.frequency_hz,
            });
        }
        if mode.shape.len() != model.nodes.len() {
            return Err(PlotError::ShapeLength {
                mode: number,
                expected: model.nodes.len(),
                found: mode.shape.len(),
            });
        }
        if let Some((n, &value)) = mode.shape.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(PlotError::NonFiniteShape {
                mode: number,
                node: model.nodes[n].name.clone(),
                value,
            });
        }
        let peak = mode.shape.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let scale = if peak > 1.0 { 1.0 / peak } else { 1.0 };
        panels.push(Panel {
            number,
            frequency_hz: mode.frequency_hz,
            shape: mode.shape.iter().map(|v| v * scale).collect(),
        });
    }
    Ok((panels, elastic.len()))
}

/// Register DejaVu Sans as `sans-serif` for text measurement, once per process.
pub(crate) fn register_bundled_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(
            FONT,
            FontStyle::Normal,
            include_bytes!("../../assets/fonts/DejaVuSans.ttf"),
        )
        .is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}

pub(crate) fn write_svg_text(path: &Path, svg: &str) -> Result<(), PlotError> {
    super::file::write_atomically(path, svg.as_bytes()).map_err(|source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    })
}

// ---------------------------------------------------------------------------
// Node order and edges

/// What joins a node to its parent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Link {
    Shaft,
    Gear,
}

/// A polyline through consecutive x positions, all of one kind.
#[derive(Clone, Debug, PartialEq)]
struct Run {
    link: Link,
    /// A single edge from a junction to a branch that does not start at the
    /// next x position (drawn thin and light, so it reads as a connector).
    jump: bool,
    /// x positions (indices into [`Layout::drawn`]); a run of k points draws k-1 edges.
    xs: Vec<usize>,
}

/// Nodes along x and the lines between them.
#[derive(Debug)]
struct Layout {
    /// Nodes drawn, in depth-first order; a node's x is its index here.
    drawn: Vec<NodeId>,
    /// Every `stride`-th node of the depth-first order is drawn (1: all).
    stride: usize,
    /// Tree edges, merged into polylines.
    runs: Vec<Run>,
    /// Edges outside the spanning tree (none in a validated model).
    extra: Vec<(usize, usize, Link)>,
}

impl Layout {
    fn new(model: &Model) -> Layout {
        let n = model.nodes.len();
        // Adjacency: (neighbour, link, edge id). Out-of-range edges are ignored.
        let mut adj: Vec<Vec<(NodeId, Link, usize)>> = vec![Vec::new(); n];
        let edges = model
            .shafts
            .iter()
            .map(|s| (s.first, s.second, Link::Shaft))
            .chain(model.gears.iter().map(|g| (g.first, g.second, Link::Gear)));
        let mut edge_list = Vec::new();
        for (id, (a, b, link)) in edges.enumerate() {
            edge_list.push((a, b, link));
            if a < n && b < n && a != b {
                adj[a].push((b, link, id));
                adj[b].push((a, link, id));
            }
        }
        let root = if model.reference.node < n {
            model.reference.node
        } else {
            0
        };
        let roots = std::iter::once(root).chain(0..n);

        // First walk: parents, and subtree sizes to order the children.
        let mut parent: Vec<Option<(NodeId, Link, usize)>> = vec![None; n];
        let mut seen = vec![false; n];
        let mut pre = Vec::with_capacity(n);
        for r in roots.clone() {
            if seen[r] {
                continue;
            }
            seen[r] = true;
            let mut stack = vec![r];
            while let Some(v) = stack.pop() {
                pre.push(v);
                for &(w, link, id) in &adj[v] {
                    if !seen[w] {
                        seen[w] = true;
                        parent[w] = Some((v, link, id));
                        stack.push(w);
                    }
                }
            }
        }
        let mut size = vec![1usize; n];
        for &v in pre.iter().rev() {
            if let Some((p, _, _)) = parent[v] {
                size[p] += size[v];
            }
        }
        let mut children: Vec<Vec<NodeId>> = vec![Vec::new(); n];
        for (v, up) in parent.iter().enumerate() {
            if let Some((p, _, _)) = *up {
                children[p].push(v);
            }
        }
        // Smaller branches first; ties keep the model's order (children are in node order).
        for c in &mut children {
            c.sort_by_key(|&v| size[v]);
        }

        // Second walk: the depth-first order along x.
        let mut order = Vec::with_capacity(n);
        let mut placed = vec![false; n];
        for r in roots {
            if placed[r] {
                continue;
            }
            let mut stack = vec![r];
            while let Some(v) = stack.pop() {
                placed[v] = true;
                order.push(v);
                stack.extend(children[v].iter().rev());
            }
        }

        // Subsample: every stride-th node of the order, always the first.
        let stride = n.div_ceil(MAX_DRAWN_NODES).max(1);
        let mut x_of: Vec<Option<usize>> = vec![None; n];
        let mut drawn = Vec::with_capacity(n.div_ceil(stride));
        for (i, &v) in order.iter().enumerate() {
            if i % stride == 0 {
                x_of[v] = Some(drawn.len());
                drawn.push(v);
            }
        }
        // Nearest drawn ancestor of every node, and whether a gear lies on the way.
        let mut anc: Vec<Option<(NodeId, bool)>> = vec![None; n];
        for &v in &order {
            if let Some((p, link, _)) = parent[v] {
                let gear = link == Link::Gear;
                anc[v] = if x_of[p].is_some() {
                    Some((p, gear))
                } else {
                    anc[p].map(|(a, g)| (a, g || gear))
                };
            }
        }
        let mut runs: Vec<Run> = Vec::new();
        let mut open = false;
        for (x, &v) in drawn.iter().enumerate() {
            let Some((a, gear)) = anc[v] else {
                open = false;
                continue;
            };
            let link = if gear { Link::Gear } else { Link::Shaft };
            let xa = x_of[a].unwrap_or(0);
            let jump = xa + 1 != x;
            match runs.last_mut() {
                Some(run)
                    if open
                        && !jump
                        && !run.jump
                        && run.link == link
                        && run.xs.last() == Some(&xa) =>
                {
                    run.xs.push(x)
                }
                _ => runs.push(Run {
                    link,
                    jump,
                    xs: vec![xa, x],
                }),
            }
            open = true;
        }
        let tree: Vec<bool> = {
            let mut t = vec![false; edge_list.len()];
            for p in parent.iter().flatten() {
                t[p.2] = true;
            }
            t
        };
        let extra = edge_list
            .iter()
            .enumerate()
            .filter(|(id, (a, b, _))| !tree[*id] && *a < n && *b < n && a != b)
            .filter_map(|(_, &(a, b, link))| Some((x_of[a]?, x_of[b]?, link)))
            .collect();
        Layout {
            drawn,
            stride,
            runs,
            extra,
        }
    }
}

// ---------------------------------------------------------------------------
// Drawing

pub(crate) const FONT: &str = "sans-serif";
/// Font sizes as plotters takes them; the SVG font-size is size / 1.24.
const TITLE_SIZE: f64 = 24.0;
const SUBTITLE_SIZE: f64 = 16.0;
const PANEL_TITLE_SIZE: f64 = 19.0;
const TICK_SIZE: f64 = 16.0;

const COLUMN_WIDTH: u32 = 900;
const PANEL_HEIGHT: u32 = 260;
const HEADER_HEIGHT: u32 = 84;
const Y_LABEL_AREA: u32 = 76;
const MARGIN_LEFT: u32 = 8;
const MARGIN_RIGHT: u32 = 24;
/// Longest node label, characters.
const MAX_LABEL_CHARS: usize = 24;
/// Label every node of models up to this size; above, every k-th and the tagged ones.
const LABEL_ALL_UP_TO: usize = 40;

const SHAFT_COLOUR: RGBColor = RGBColor(31, 91, 160);
const GEAR_COLOUR: RGBColor = RGBColor(214, 110, 20);
const ZERO_COLOUR: RGBColor = RGBColor(110, 110, 110);
const GRID_COLOUR: RGBColor = RGBColor(228, 228, 228);
const TEXT_COLOUR: RGBColor = RGBColor(20, 20, 20);

pub(crate) fn font(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FONT), size, FontStyle::Normal)
}

/// Width and height of `text` in pixels, from the bundled font.
fn text_size(text: &str, size: f64) -> (u32, u32) {
    font(size).box_size(text).unwrap_or((
        ((text.chars().count() as f64) * size * 0.5) as u32,
        size as u32,
    ))
}

/// Node label, shortened to [`MAX_LABEL_CHARS`].
fn label(name: &str) -> String {
    if name.chars().count() <= MAX_LABEL_CHARS {
        name.to_string()
    } else {
        let mut s: String = name.chars().take(MAX_LABEL_CHARS - 1).collect();
        s.push('\u{2026}');
        s
    }
}

/// Which x positions get a name, and whether names run vertically.
struct Labels {
    xs: Vec<usize>,
    rotated: bool,
    /// Height of the band under a column that holds the names, px.
    band: u32,
}

impl Labels {
    fn new(model: &Model, layout: &Layout, plot_width: f64) -> Labels {
        let m = layout.drawn.len();
        let pitch = plot_width / m as f64;
        let names: Vec<String> = layout
            .drawn
            .iter()
            .map(|&v| label(&model.nodes[v].name))
            .collect();
        let widths: Vec<u32> = names.iter().map(|s| text_size(s, TICK_SIZE).0).collect();
        let line_height = text_size("Ag", TICK_SIZE).1.max(1) as f64;
        let horizontal_fits =
            m <= LABEL_ALL_UP_TO && widths.iter().all(|&w| f64::from(w) + 8.0 <= pitch);
        if horizontal_fits {
            return Labels {
                xs: (0..m).collect(),
                rotated: false,
                band: line_height as u32 + 14,
            };
        }
        // Candidates by priority: the reference, tagged nodes, then every k-th.
        let k = if m <= LABEL_ALL_UP_TO {
            1
        } else {
            m.div_ceil(LABEL_ALL_UP_TO)
        };
        let tagged = |x: usize| !model.nodes[layout.drawn[x]].tags.is_empty();
        let mut candidates: Vec<usize> = vec![0];
        candidates.extend((1..m).filter(|&x| tagged(x)));
        candidates.extend((1..m).filter(|&x| x % k == 0 && !tagged(x)));
        let gap = line_height + 3.0;
        let mut chosen: Vec<usize> = Vec::new();
        for x in candidates {
            let clear = chosen
                .iter()
                .all(|&c| (c as f64 - x as f64).abs() * pitch >= gap);
            if clear {
                chosen.push(x);
            }
        }
        chosen.sort_unstable();
        let longest = chosen.iter().map(|&x| widths[x]).max().unwrap_or(0);
        Labels {
            xs: chosen,
            rotated: true,
            band: longest + 18,
        }
    }
}

fn ordinal(k: usize) -> String {
    let suffix = match (k % 10, k % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{k}{suffix}")
}

fn method_label(method: Method) -> String {
    method.name().to_uppercase()
}

/// The whole figure as SVG text; errors are the backend's messages.
fn render(
    model: &Model,
    method: Method,
    panels: &[Panel],
    elastic_total: usize,
    layout: &Layout,
) -> Result<String, String> {
    let columns: u32 = if panels.len() > 4 { 2 } else { 1 };
    let per_column = panels.len().div_ceil(columns as usize);
    let plot_width = f64::from(COLUMN_WIDTH - Y_LABEL_AREA - MARGIN_LEFT - MARGIN_RIGHT);
    let labels = Labels::new(model, layout, plot_width);
    let width = COLUMN_WIDTH * columns;
    let height = HEADER_HEIGHT + PANEL_HEIGHT * per_column as u32 + labels.band;

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        let e = |err: DrawingAreaErrorKind<_>| err.to_string();
        root.fill(&WHITE).map_err(e)?;
        draw_header(
            &root,
            model,
            method,
            panels.len(),
            elastic_total,
            layout,
            width,
        )?;
        for (c, column) in panels.chunks(per_column).enumerate() {
            let x0 = COLUMN_WIDTH * c as u32;
            for (r, panel) in column.iter().enumerate() {
                let y0 = HEADER_HEIGHT + PANEL_HEIGHT * r as u32;
                let area = root.clone().shrink((x0, y0), (COLUMN_WIDTH, PANEL_HEIGHT));
                let last = r + 1 == column.len();
                draw_panel(&root, &area, model, method, panel, layout, &labels, last)?;
            }
        }
        root.present().map_err(e)?;
    }
    Ok(svg)
}

fn draw_header(
    root: &DrawingArea<SVGBackend, Shift>,
    model: &Model,
    method: Method,
    shown: usize,
    elastic_total: usize,
    layout: &Layout,
    width: u32,
) -> Result<(), String> {
    let e = |err: DrawingAreaErrorKind<_>| err.to_string();
    let centre = (width / 2) as i32;
    let reference = model
        .nodes
        .get(model.reference.node)
        .map_or("?", |n| n.name.as_str());
    let name = if model.name.chars().count() > 80 {
        let mut n: String = model.name.chars().take(79).collect();
        n.push('\u{2026}');
        n
    } else {
        model.name.clone()
    };
    let title = format!("{name}: torsional mode shapes by {}", method_label(method));
    // Shrink a long title until it fits the figure (bold runs ~10 % wider).
    let mut size = TITLE_SIZE;
    while size > 12.0 && f64::from(text_size(&title, size).0) * 1.1 > f64::from(width) - 24.0 {
        size -= 1.0;
    }
    let top = font(size).style(FontStyle::Bold).color(&TEXT_COLOUR);
    root.draw(&Text::new(
        title,
        (centre, 8),
        top.pos(Pos::new(HPos::Center, VPos::Top)),
    ))
    .map_err(e)?;
    let sub = format!(
        "y: angle referred to reference speed, normalised (max |\u{3c6}| = 1); x: nodes in depth-first order from {reference}"
    );
    let style = font(SUBTITLE_SIZE).color(&TEXT_COLOUR);
    root.draw(&Text::new(
        sub,
        (centre, 36),
        style.pos(Pos::new(HPos::Center, VPos::Top)),
    ))
    .map_err(e)?;

    // Third line: legend, then what was left out.
    let mut notes = Vec::new();
    if layout.stride > 1 {
        notes.push(format!(
            "every {} of {} nodes drawn",
            ordinal(layout.stride),
            model.nodes.len()
        ));
    }
    if shown < elastic_total {
        notes.push(format!("modes 1-{shown} of {elastic_total} shown"));
    }
    let mut entries: Vec<(Option<(Link, bool)>, String)> =
        vec![(Some((Link::Shaft, false)), "shaft".into())];
    if layout.runs.iter().any(|r| r.link == Link::Gear) {
        entries.push((Some((Link::Gear, false)), "gear mesh".into()));
    }
    if layout.runs.iter().any(|r| r.jump) {
        entries.push((
            Some((Link::Shaft, true)),
            "branch back to its junction".into(),
        ));
    }
    if !notes.is_empty() {
        entries.push((None, notes.join("; ")));
    }
    const SAMPLE: i32 = 28;
    const GAP: i32 = 22;
    let widths: Vec<i32> = entries
        .iter()
        .map(|(line, text)| {
            text_size(text, SUBTITLE_SIZE).0 as i32 + if line.is_some() { SAMPLE + 6 } else { 0 }
        })
        .collect();
    let total: i32 = widths.iter().sum::<i32>() + GAP * (entries.len() as i32 - 1);
    let y = 68;
    let mut x = (centre - total / 2).max(4);
    for ((line, text), w) in entries.iter().zip(&widths) {
        let mut tx = x;
        if let Some((link, jump)) = *line {
            let points = vec![(x, y), (x + SAMPLE, y)];
            let style = line_style(link, jump);
            match link {
                Link::Shaft => root.draw(&PathElement::new(points, style)),
                Link::Gear => root.draw(&DashedPathElement::new(points, 7, 4, style)),
            }
            .map_err(e)?;
            tx += SAMPLE + 6;
        }
        let style = font(SUBTITLE_SIZE).color(&TEXT_COLOUR);
        root.draw(&Text::new(
            text.clone(),
            (tx, y),
            style.pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(e)?;
        x += w + GAP;
    }
    Ok(())
}

/// Line style of an edge.
fn line_style(link: Link, jump: bool) -> ShapeStyle {
    let colour = match link {
        Link::Shaft => SHAFT_COLOUR,
        Link::Gear => GEAR_COLOUR,
    };
    if jump {
        colour.mix(0.55).stroke_width(1)
    } else {
        colour.stroke_width(2)
    }
}

#[allow(clippy::too_many_arguments)]
fn draw_panel(
    root: &DrawingArea<SVGBackend, Shift>,
    area: &DrawingArea<SVGBackend, Shift>,
    model: &Model,
    method: Method,
    panel: &Panel,
    layout: &Layout,
    labels: &Labels,
    last_in_column: bool,
) -> Result<(), String> {
    let e = |err: DrawingAreaErrorKind<_>| err.to_string();
    let m = layout.drawn.len();
    let x_max = (m.max(1) - 1) as f64 + 0.5;
    let title = format!(
        "Mode {}: f = {} Hz ({})",
        panel.number,
        frequency_label(panel.frequency_hz),
        method_label(method)
    );
    let mut chart = ChartBuilder::on(area)
        .caption(title, font(PANEL_TITLE_SIZE).color(&TEXT_COLOUR))
        .margin_top(4)
        .margin_bottom(2)
        .margin_left(MARGIN_LEFT)
        .margin_right(MARGIN_RIGHT)
        .x_label_area_size(10)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(-0.5..x_max, -1.1f64..1.1f64)
        .map_err(e)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_labels(5)
        .max_light_lines(0)
        .y_label_formatter(&|v| format!("{v:.1}"))
        .y_label_style(font(TICK_SIZE).color(&TEXT_COLOUR))
        .y_desc("\u{3c6} (normalised)")
        .axis_desc_style(font(TICK_SIZE).color(&TEXT_COLOUR))
        .bold_line_style(GRID_COLOUR)
        .axis_style(TEXT_COLOUR)
        .draw()
        .map_err(e)?;

    // Light vertical grid at the labelled nodes.
    if m > 1 {
        chart
            .draw_series(
                labels.xs.iter().map(|&x| {
                    PathElement::new(vec![(x as f64, -1.1), (x as f64, 1.1)], GRID_COLOUR)
                }),
            )
            .map_err(e)?;
    }
    // Zero line.
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(-0.5, 0.0), (x_max, 0.0)],
            ZERO_COLOUR.stroke_width(1),
        )))
        .map_err(e)?;

    let value = |x: usize| panel.shape[layout.drawn[x]];
    let thin = m > 400;
    let style = |link: Link, jump: bool| {
        let s = line_style(link, jump);
        if thin {
            s.stroke_width(1)
        } else {
            s
        }
    };
    // Connectors first, so the branches' own lines lie on top of them.
    let mut runs: Vec<&Run> = layout.runs.iter().collect();
    runs.sort_by_key(|r| !r.jump);
    for run in runs {
        let points: Vec<(f64, f64)> = run.xs.iter().map(|&x| (x as f64, value(x))).collect();
        let s = style(run.link, run.jump);
        match run.link {
            Link::Shaft => chart.draw_series(LineSeries::new(points, s)).map(|_| ()),
            Link::Gear => chart
                .draw_series(DashedLineSeries::new(points, 7, 4, s))
                .map(|_| ()),
        }
        .map_err(e)?;
    }
    for &(a, b, link) in &layout.extra {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(a as f64, value(a)), (b as f64, value(b))],
                style(link, true),
            )))
            .map_err(e)?;
    }
    let radius = match m {
        0..=60 => 4,
        61..=200 => 3,
        201..=400 => 2,
        _ => 0,
    };
    if radius > 0 {
        chart
            .draw_series(
                (0..m).map(|x| Circle::new((x as f64, value(x)), radius, SHAFT_COLOUR.filled())),
            )
            .map_err(e)?;
    }

    // Tick marks under the axis: every node if few, else the labelled ones.
    let axis_y = chart.plotting_area().get_pixel_range().1.end;
    let tick_xs: Vec<usize> = if m <= 200 {
        (0..m).collect()
    } else {
        labels.xs.clone()
    };
    let px = |x: usize| chart.backend_coord(&(x as f64, 0.0)).0;
    for &x in &tick_xs {
        root.draw(&PathElement::new(
            vec![(px(x), axis_y), (px(x), axis_y + 5)],
            TEXT_COLOUR,
        ))
        .map_err(e)?;
    }
    if last_in_column {
        let base = font(TICK_SIZE).color(&TEXT_COLOUR);
        let style = if labels.rotated {
            base.transform(FontTransform::Rotate270)
                .pos(Pos::new(HPos::Right, VPos::Center))
        } else {
            base.pos(Pos::new(HPos::Center, VPos::Top))
        };
        for &x in &labels.xs {
            let name = label(&model.nodes[layout.drawn[x]].name);
            root.draw(&Text::new(name, (px(x), axis_y + 8), style.clone()))
                .map_err(e)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::{modes, ModalParams, Mode, Selection};

    const TWO_INERTIA: &str = r#"
name = "two inertia"
[reference]
node = "engine"
speed = 10.0
[[node]]
name = "engine"
inertia = 1.0
tags = ["engine"]
[[node]]
name = "rotor"
inertia = 4.0
tags = ["rotor"]
[[shaft]]
between = ["engine", "rotor"]
stiffness = 2.0e4
"#;

    /// a -shaft- b -gear(2)- c: with an ideal mesh, c's inertia referred to b's
    /// speed is J_c / 2^2, so this is a two-inertia system J1 = 1, J2 = 0.5 + 8/4.
    const GEARED: &str = r#"
name = "geared"
[reference]
node = "a"
speed = 10.0
[[node]]
name = "a"
inertia = 1.0
[[node]]
name = "b"
inertia = 0.5
[[node]]
name = "c"
inertia = 8.0
[[shaft]]
between = ["a", "b"]
stiffness = 100.0
[[gear]]
between = ["b", "c"]
ratio = 2.0
"#;

    /// Root r with branches r-a1-a2-a3, r-b1 and r-c1-c2, plus a gear in one branch.
    const BRANCHED: &str = r#"
name = "branched"
[reference]
node = "r"
speed = 10.0
[[node]]
name = "r"
inertia = 1.0
[[node]]
name = "a1"
inertia = 1.0
[[node]]
name = "a2"
inertia = 1.0
[[node]]
name = "a3"
inertia = 1.0
[[node]]
name = "b1"
inertia = 1.0
[[node]]
name = "c1"
inertia = 1.0
[[node]]
name = "c2"
inertia = 1.0
[[shaft]]
between = ["r", "a1"]
stiffness = 100.0
[[shaft]]
between = ["a1", "a2"]
stiffness = 100.0
[[shaft]]
between = ["a2", "a3"]
stiffness = 100.0
[[shaft]]
between = ["r", "b1"]
stiffness = 100.0
[[gear]]
between = ["r", "c1"]
ratio = 3.0
mesh_stiffness = 50.0
[[shaft]]
between = ["c1", "c2"]
stiffness = 100.0
"#;

    fn load(text: &str) -> Model {
        crate::input::load_str("t.toml", text).expect("test model loads")
    }

    fn tmm(model: &Model) -> ModalResult {
        modes(
            model,
            Method::Tmm,
            &ModalParams {
                selection: Selection::Count(3),
                ..Default::default()
            },
        )
        .expect("modes")
    }

    fn temp(name: &str) -> PathBuf {
        std::env::temp_dir().join(format!("rotordrive-plot-{}-{name}", std::process::id()))
    }

    fn two_inertia_hz(k: f64, j1: f64, j2: f64) -> f64 {
        (k * (j1 + j2) / (j1 * j2)).sqrt() / (2.0 * std::f64::consts::PI)
    }

    fn plot_and_read(model: &Model, result: &ModalResult, name: &str) -> String {
        let path = temp(name);
        mode_shapes(model, result, &path, 8).expect("plot written");
        let svg = std::fs::read_to_string(&path).expect("SVG is text");
        let _ = std::fs::remove_file(&path);
        svg
    }

    /// `svg` holds a text element reading exactly `text`.
    fn has_text(svg: &str, text: &str) -> bool {
        svg.split("</text>")
            .filter_map(|piece| piece.rsplit_once('>'))
            .any(|(_, content)| content.trim() == text)
    }

    fn assert_names_and_frequencies(model: &Model, svg: &str, hz: &[f64]) {
        assert!(svg.contains("<svg"), "not an SVG");
        for node in &model.nodes {
            assert!(has_text(svg, &node.name), "node {} not labelled", node.name);
        }
        for (i, f) in hz.iter().enumerate() {
            let title = format!("Mode {}: f = {} Hz (TMM)", i + 1, frequency_label(*f));
            assert!(svg.contains(&title), "missing `{title}`");
        }
    }

    #[test]
    fn two_inertia_plot_names_nodes_and_closed_form_frequency() {
        let model = load(TWO_INERTIA);
        let result = tmm(&model);
        let svg = plot_and_read(&model, &result, "two.svg");
        assert_names_and_frequencies(&model, &svg, &[two_inertia_hz(2.0e4, 1.0, 4.0)]);
        assert_eq!(frequency_label(two_inertia_hz(2.0e4, 1.0, 4.0)), "25.16");
        // One elastic mode, one panel; the rigid mode is not drawn.
        assert_eq!(svg.matches("Mode ").count(), 1);
    }

    #[test]
    fn geared_model_plot_matches_reduced_two_inertia_frequency() {
        let model = load(GEARED);
        let result = tmm(&model);
        let svg = plot_and_read(&model, &result, "geared.svg");
        assert_names_and_frequencies(&model, &svg, &[two_inertia_hz(100.0, 1.0, 0.5 + 8.0 / 4.0)]);
        // The ideal mesh is drawn dashed, in the gear colour.
        assert!(svg.contains("stroke=\"#D66E14\""), "no gear-coloured line");
    }

    #[test]
    fn branches_are_contiguous_runs_starting_at_the_junction() {
        let model = load(BRANCHED);
        let layout = Layout::new(&model);
        let names: Vec<&str> = layout
            .drawn
            .iter()
            .map(|&v| model.nodes[v].name.as_str())
            .collect();
        // Smaller branches first: b1 (1 node), c1-c2 (2), a1-a2-a3 (3).
        assert_eq!(names, ["r", "b1", "c1", "c2", "a1", "a2", "a3"]);
        assert_eq!(
            layout.runs,
            vec![
                Run {
                    link: Link::Shaft,
                    jump: false,
                    xs: vec![0, 1]
                },
                Run {
                    link: Link::Gear,
                    jump: true,
                    xs: vec![0, 2]
                },
                Run {
                    link: Link::Shaft,
                    jump: false,
                    xs: vec![2, 3]
                },
                Run {
                    link: Link::Shaft,
                    jump: true,
                    xs: vec![0, 4]
                },
                Run {
                    link: Link::Shaft,
                    jump: false,
                    xs: vec![4, 5, 6]
                },
            ]
        );
        assert!(layout.extra.is_empty());
        assert_eq!(layout.stride, 1);
        let result = tmm(&model);
        let svg = plot_and_read(&model, &result, "branched.svg");
        let elastic: Vec<f64> = result
            .modes
            .iter()
            .filter(|m| !m.rigid)
            .map(|m| m.frequency_hz)
            .collect();
        assert_eq!(elastic.len(), 3);
        assert_names_and_frequencies(&model, &svg, &elastic);
    }

    #[test]
    fn nan_shape_is_refused_and_no_file_is_left() {
        let model = load(TWO_INERTIA);
        let mut result = tmm(&model);
        let elastic = result
            .modes
            .iter_mut()
            .find(|m| !m.rigid)
            .expect("elastic mode");
        elastic.shape[1] = f64::NAN;
        let path = temp("nan.svg");
        let err = mode_shapes(&model, &result, &path, 8).unwrap_err();
        assert!(
            matches!(&err, PlotError::NonFiniteShape { mode: 1, node, value } if node == "rotor" && value.is_nan()),
            "{err:?}"
        );
        assert!(!path.exists());
        assert!(err.to_string().contains("rotor"));
    }

    #[test]
    fn nan_frequency_and_wrong_shape_length_are_refused() {
        let model = load(TWO_INERTIA);
        let mut result = tmm(&model);
        let elastic = result
            .modes
            .iter_mut()
            .find(|m| !m.rigid)
            .expect("elastic mode");
        elastic.frequency_hz = f64::NAN;
        let err = mode_shapes(&model, &result, &temp("nanf.svg"), 8).unwrap_err();
        assert!(
            matches!(err, PlotError::NonFiniteFrequency { mode: 1, .. }),
            "{err:?}"
        );
        let mut result = tmm(&model);
        result
            .modes
            .iter_mut()
            .find(|m| !m.rigid)
            .unwrap()
            .shape
            .push(0.0);
        let err = mode_shapes(&model, &result, &temp("len.svg"), 8).unwrap_err();
        assert!(
            matches!(
                err,
                PlotError::ShapeLength {
                    mode: 1,
                    expected: 2,
                    found: 3
                }
            ),
            "{err:?}"
        );
    }

    #[test]
    fn zero_elastic_modes_is_an_error() {
        let model = load(TWO_INERTIA);
        let mut result = tmm(&model);
        let err = mode_shapes(&model, &result, &temp("zero.svg"), 0).unwrap_err();
        assert!(
            matches!(err, PlotError::NoElasticModes { max_modes: 0, .. }),
            "{err:?}"
        );
        result.modes.retain(|m| m.rigid);
        let err = mode_shapes(&model, &result, &temp("rigid.svg"), 8).unwrap_err();
        assert!(
            matches!(
                err,
                PlotError::NoElasticModes {
                    modes: 1,
                    rigid: 1,
                    max_modes: 8
                }
            ),
            "{err:?}"
        );
        result.modes.clear();
        assert!(mode_shapes(&model, &result, &temp("none.svg"), 8).is_err());
    }

    #[test]
    fn only_svg_is_written() {
        let model = load(TWO_INERTIA);
        let result = tmm(&model);
        for name in ["x.png", "x", "x.svg.txt"] {
            let path = temp(name);
            let err = mode_shapes(&model, &result, &path, 8).unwrap_err();
            assert!(
                matches!(err, PlotError::UnsupportedFormat { .. }),
                "{err:?}"
            );
            assert!(!path.exists());
        }
        // The extension is case-insensitive.
        let path = temp("upper.SVG");
        mode_shapes(&model, &result, &path, 8).expect("plot written");
        let _ = std::fs::remove_file(path);
    }

    fn fake_mode(frequency_hz: f64, shape: Vec<f64>) -> Mode {
        let n = shape.len();
        Mode {
            frequency_hz,
            rigid: false,
            shape_own_speed: shape.clone(),
            shape,
            shaft_torque: vec![[0.0; 2]; n.saturating_sub(1)],
            gear_torque: Vec::new(),
            modal_inertia: 1.0,
            planet_spin: Vec::new(),
            rotor_inertia: Vec::new(),
            kind: Default::default(),
            tracking_shape: None,
        }
    }

    fn fake_result(modes: Vec<Mode>) -> ModalResult {
        ModalResult {
            method: Method::Fem,
            modes,
            warnings: Vec::new(),
            info: Default::default(),
        }
    }

    #[test]
    fn one_node_model_draws_one_point() {
        let model = load(
            "[reference]\nnode = \"only\"\nspeed = 1.0\n[[node]]\nname = \"only\"\ninertia = 1.0\n",
        );
        let result = fake_result(vec![fake_mode(3.0, vec![1.0])]);
        let svg = plot_and_read(&model, &result, "one.svg");
        assert!(has_text(&svg, "only"));
        assert!(svg.contains("Mode 1: f = 3.00 Hz (FEM)"));
    }

    /// A chain of `n` nodes, built directly (faster than parsing 10 000 nodes).
    fn chain(n: usize) -> Model {
        let mut text = String::from("[reference]\nnode = \"n0\"\nspeed = 1.0\n");
        for i in 0..2 {
            text.push_str(&format!("[[node]]\nname = \"n{i}\"\ninertia = 1.0\n"));
        }
        text.push_str("[[shaft]]\nbetween = [\"n0\", \"n1\"]\nstiffness = 1.0\n");
        let mut model = load(&text);
        let node = model.nodes[1].clone();
        let shaft = model.shafts[0].clone();
        for i in 2..n {
            let mut nd = node.clone();
            nd.name = format!("n{i}");
            if i % 1000 == 0 {
                nd.tags = vec!["gearbox".into()];
            }
            model.nodes.push(nd);
            let mut s = shaft.clone();
            s.first = i - 1;
            s.second = i;
            model.shafts.push(s);
            model.speed_ratio.push(1.0);
        }
        model
    }

    #[test]
    fn ten_thousand_nodes_are_subsampled_with_a_note() {
        let n = 10_000;
        let model = chain(n);
        let layout = Layout::new(&model);
        assert_eq!(layout.stride, 5);
        assert_eq!(layout.drawn.len(), 2000);
        assert_eq!(layout.runs.len(), 1);
        assert_eq!(layout.runs[0].xs.len(), 2000);
        let modes: Vec<Mode> = (1..=6)
            .map(|k| {
                let shape = (0..n)
                    .map(|i| (k as f64 * std::f64::consts::PI * i as f64 / n as f64).cos())
                    .collect();
                fake_mode(k as f64, shape)
            })
            .collect();
        let svg = plot_and_read(&model, &fake_result(modes), "big.svg");
        assert!(svg.contains("every 5th of 10000 nodes drawn"));
        assert!(svg.len() < 2_000_000, "SVG is {} bytes", svg.len());
        // Tagged nodes that are drawn get a label.
        assert!(has_text(&svg, "n5000"));
    }

    #[test]
    fn names_are_escaped_and_long_names_shortened() {
        let text = r#"
[reference]
node = "a<b&c"
speed = 1.0
[[node]]
name = "a<b&c"
inertia = 1.0
[[node]]
name = "a_very_long_node_name_indeed"
inertia = 1.0
[[shaft]]
between = ["a<b&c", "a_very_long_node_name_indeed"]
stiffness = 1.0
"#;
        let model = load(text);
        let result = tmm(&model);
        let svg = plot_and_read(&model, &result, "escape.svg");
        assert!(svg.contains("a&lt;b&amp;c"));
        assert!(!svg.contains("a<b"));
        assert!(has_text(&svg, "a_very_long_node_name_i\u{2026}"));
    }

    #[test]
    fn many_modes_are_drawn_in_two_columns() {
        let model = chain(12);
        let modes: Vec<Mode> = (1..=7)
            .map(|k| fake_mode(k as f64, (0..12).map(|i| ((k * i) as f64).sin()).collect()))
            .collect();
        let svg = plot_and_read(&model, &fake_result(modes), "grid.svg");
        assert!(svg.contains(&format!("width=\"{}\"", 2 * COLUMN_WIDTH)));
        for k in 1..=7 {
            assert!(svg.contains(&format!("Mode {k}: f = {k}.00 Hz (FEM)")));
        }
    }

    #[test]
    fn frequency_labels() {
        assert_eq!(frequency_label(12.149), "12.15");
        assert_eq!(frequency_label(227.67), "227.67");
        assert_eq!(frequency_label(0.05), "5.000e-2");
        assert_eq!(frequency_label(2.5e7), "2.500e7");
    }
}
