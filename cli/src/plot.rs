//! SVG plots comparing the complete and the simplified dynamic model, one panel per actuator.
//!
//! Rendering is pure: [`comparison_svg`] returns the SVG document as a `String`. Text uses
//! plotters' built-in font metrics, so no system font library is needed.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// What a comparison plot shows: one quantity of the three actuators, complete model against
/// simplified model, over time. Per-leg arrays are in the order A, B, C.
#[derive(Clone, Debug, PartialEq)]
pub struct ComparisonPlot {
    /// Title at the top of the figure.
    pub title: String,
    /// Name of the quantity for the y axis, e.g. `"torque"`.
    pub quantity: String,
    /// Symbol of the quantity, e.g. `"tau"` (the panel of leg A is labelled `tau_A`).
    pub symbol: String,
    /// Unit of the quantity, e.g. `"N m"`.
    pub unit: String,
    /// Sample times `[s]`.
    pub t: Vec<f64>,
    /// Complete-model values per leg, one per sample time.
    pub complete: [Vec<f64>; 3],
    /// Simplified-model values per leg, one per sample time.
    pub simplified: [Vec<f64>; 3],
}

/// Why a plot could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Fewer than two samples, or series of unequal length.
    #[error("a plot needs at least two samples and one value per sample")]
    BadData,
    /// A value to plot is NaN or infinite.
    #[error("cannot plot a non-finite value ({value}) of the {model} model of leg {leg}")]
    NonFinite {
        /// `"complete"` or `"simplified"`.
        model: &'static str,
        /// `"A"`, `"B"` or `"C"`.
        leg: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The drawing library reported an error.
    #[error("drawing failed: {0}")]
    Drawing(String),
}

/// Figure size as displayed `[px]`.
const WIDTH: u32 = 960;
const HEIGHT: u32 = 1080;
/// The figure is drawn on a canvas `SCALE` times larger and displayed at `WIDTH` x `HEIGHT`
/// through the SVG `viewBox`: plotters rounds coordinates to whole canvas pixels, which would
/// make gently sloped curves visibly stepped at display size.
pub const SCALE: i32 = 2;
/// Height of the header with the title and the legend `[display px]`.
const HEADER: i32 = 92;
/// The font family of every text.
pub const FONT: &str = "sans-serif";
const LEGS: [&str; 3] = ["A", "B", "C"];
/// Complete model: solid dark blue; simplified model: dashed orange (tell apart in grey too).
const COMPLETE_COLOR: RGBColor = RGBColor(31, 87, 160);
const SIMPLIFIED_COLOR: RGBColor = RGBColor(230, 110, 20);
/// Legend text of the complete model.
pub const COMPLETE_LABEL: &str = "complete model";
/// Legend text of the simplified model.
pub const SIMPLIFIED_LABEL: &str = "simplified model (distal links as point masses)";

/// A length in display pixels as canvas pixels.
pub const fn px(v: i32) -> i32 {
    v * SCALE
}

/// A font size in display pixels, as plotters takes it.
pub fn font(size: i32) -> TextStyle<'static> {
    TextStyle::from((FONT, f64::from(px(size))))
}

/// Renders `plot` as an SVG document: a title and a legend, then three panels (actuators A,
/// B, C) sharing the time axis, each with the complete model (solid) and the simplified model
/// (dashed) on a common y range.
pub fn comparison_svg(plot: &ComparisonPlot) -> Result<String, PlotError> {
    check(plot)?;
    render_svg((WIDTH, HEIGHT), |root| draw(root, plot)).map_err(PlotError::Drawing)
}

/// Draws with `draw` on a canvas [`SCALE`] times the display size `display` `[px]` and
/// returns the SVG document shown at the display size: its viewBox keeps the canvas
/// coordinates. Every figure of the command line is rendered through here; the error is the
/// drawing library's message.
pub fn render_svg(
    display: (u32, u32),
    draw: impl FnOnce(&Area<'_>) -> DrawResult,
) -> Result<String, String> {
    let canvas = (display.0 * SCALE as u32, display.1 * SCALE as u32);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, canvas).into_drawing_area();
        draw(&root).map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    let canvas_size = format!("<svg width=\"{}\" height=\"{}\"", canvas.0, canvas.1);
    let display_size = format!("<svg width=\"{}\" height=\"{}\"", display.0, display.1);
    Ok(svg.replacen(&canvas_size, &display_size, 1))
}

fn check(plot: &ComparisonPlot) -> Result<(), PlotError> {
    let n = plot.t.len();
    let series = plot.complete.iter().chain(&plot.simplified);
    if n < 2 || series.clone().any(|s| s.len() != n) || plot.t.iter().any(|t| !t.is_finite()) {
        return Err(PlotError::BadData);
    }
    for (model, values) in [
        ("complete", &plot.complete),
        ("simplified", &plot.simplified),
    ] {
        for (leg, s) in LEGS.iter().zip(values) {
            if let Some(&value) = s.iter().find(|v| !v.is_finite()) {
                return Err(PlotError::NonFinite { model, leg, value });
            }
        }
    }
    Ok(())
}

/// A drawing area of an SVG canvas.
pub type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;
/// What drawing on an [`Area`] returns.
pub type DrawResult =
    Result<(), DrawingAreaErrorKind<<SVGBackend<'static> as DrawingBackend>::ErrorType>>;

fn draw(root: &Area<'_>, plot: &ComparisonPlot) -> DrawResult {
    root.fill(&WHITE)?;
    let (header, body) = root.split_vertically(px(HEADER));
    draw_header(&header, plot)?;

    let (t0, t1) = (plot.t[0], plot.t[plot.t.len() - 1]);
    let (y0, y1) = y_range(
        plot.complete
            .iter()
            .chain(&plot.simplified)
            .flatten()
            .copied(),
    );
    let panels = body.margin(0, px(10), px(10), px(20)).split_evenly((3, 1));
    for (i, panel) in panels.iter().enumerate() {
        let last = i == panels.len() - 1;
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("Actuator {}", LEGS[i]), font(21))
            .margin_top(px(4))
            .margin_right(px(16))
            .margin_bottom(px(if last { 0 } else { 8 }))
            .x_label_area_size(px(if last { 54 } else { 28 }))
            .y_label_area_size(px(80))
            .build_cartesian_2d(t0..t1, y0..y1)?;
        let mut mesh = chart.configure_mesh();
        mesh.y_desc(format!(
            "{} {}_{} [{}]",
            plot.quantity, plot.symbol, LEGS[i], plot.unit
        ))
        .label_style(font(15))
        .axis_desc_style(font(17))
        .axis_style(BLACK.mix(0.6).stroke_width(px(1) as u32))
        .bold_line_style(BLACK.mix(0.12).stroke_width(px(1) as u32))
        .light_line_style(TRANSPARENT)
        .set_all_tick_mark_size(px(5))
        .x_labels(11)
        .y_labels(7);
        if last {
            mesh.x_desc("time t [s]");
        }
        mesh.draw()?;

        if y0 < 0.0 && y1 > 0.0 {
            chart.draw_series(LineSeries::new(
                [(t0, 0.0), (t1, 0.0)],
                BLACK.mix(0.45).stroke_width(px(1) as u32),
            ))?;
        }
        let points = |s: &[f64]| -> Vec<(f64, f64)> {
            plot.t.iter().copied().zip(s.iter().copied()).collect()
        };
        chart.draw_series(LineSeries::new(
            points(&plot.complete[i]),
            COMPLETE_COLOR.stroke_width(px(2) as u32),
        ))?;
        chart.draw_series(DashedLineSeries::new(
            points(&plot.simplified[i]),
            px(10),
            px(6),
            SIMPLIFIED_COLOR.stroke_width(px(2) as u32),
        ))?;
    }
    Ok(())
}

/// Title centred on the first line, legend centred below it.
fn draw_header(header: &Area<'_>, plot: &ComparisonPlot) -> DrawResult {
    let (width, _) = header.dim_in_pixel();
    let centre = width as i32 / 2;
    let title = TextStyle::from((FONT, f64::from(px(27))).into_font().style(FontStyle::Bold))
        .pos(Pos::new(HPos::Center, VPos::Top));
    header.draw_text(&plot.title, &title, (centre, px(14)))?;

    let text = font(17).pos(Pos::new(HPos::Left, VPos::Center));
    let (sample, gap, spacing) = (px(44), px(10), px(48));
    let text_width = |s: &str| -> i32 {
        header
            .estimate_text_size(s, &text)
            .map_or(px(8) * s.len() as i32, |(w, _)| w as i32)
    };
    let entry = |s: &str| sample + gap + text_width(s);
    let total = entry(COMPLETE_LABEL) + spacing + entry(SIMPLIFIED_LABEL);
    let y = px(68);
    let mut x = centre - total / 2;
    header.draw(&PathElement::new(
        vec![(x, y), (x + sample, y)],
        COMPLETE_COLOR.stroke_width(px(2) as u32),
    ))?;
    header.draw_text(COMPLETE_LABEL, &text, (x + sample + gap, y))?;
    x += entry(COMPLETE_LABEL) + spacing;
    header.draw(&DashedPathElement::new(
        vec![(x, y), (x + sample, y)],
        px(10),
        px(6),
        SIMPLIFIED_COLOR.stroke_width(px(2) as u32),
    ))?;
    header.draw_text(SIMPLIFIED_LABEL, &text, (x + sample + gap, y))?;
    Ok(())
}

/// A y range covering every value with 8 % of padding on each side; a symmetric range around
/// a constant value.
fn y_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - half, hi + half);
    }
    let pad = 0.08 * span;
    (lo - pad, hi + pad)
}

/// Plots of several quantities over time, one panel per quantity with up to three labelled
/// series each (e.g. the actuated angles of legs A, B, C): the plot of `simulate`.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeSeriesPlot {
    /// Title at the top of the figure.
    pub title: String,
    /// Sample times `[s]`.
    pub t: Vec<f64>,
    /// The panels, top to bottom, sharing the time axis.
    pub panels: Vec<Panel>,
}

/// One panel of a [`TimeSeriesPlot`].
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Caption above the panel.
    pub caption: String,
    /// Label of the y axis, with the unit.
    pub y_label: String,
    /// `(legend label, one value per sample time)`; at most three series.
    pub series: Vec<(String, Vec<f64>)>,
}

/// Colours of the series of a panel: blue, orange, green (distinct in grey too by their
/// dashes: solid, long dashes, short dashes).
const SERIES_COLORS: [RGBColor; 3] = [
    RGBColor(31, 87, 160),
    RGBColor(230, 110, 20),
    RGBColor(40, 150, 70),
];

/// Renders `plot` as an SVG document (same size and style as [`comparison_svg`]).
pub fn time_series_svg(plot: &TimeSeriesPlot) -> Result<String, PlotError> {
    let n = plot.t.len();
    let bad_series = |p: &Panel| p.series.len() > 3 || p.series.iter().any(|(_, v)| v.len() != n);
    if n < 2
        || plot.panels.is_empty()
        || plot.panels.iter().any(bad_series)
        || plot.t.iter().any(|t| !t.is_finite())
        || plot
            .panels
            .iter()
            .flat_map(|p| &p.series)
            .flat_map(|(_, v)| v)
            .any(|v| !v.is_finite())
    {
        return Err(PlotError::BadData);
    }
    render_svg((WIDTH, HEIGHT), |root| draw_time_series(root, plot)).map_err(PlotError::Drawing)
}

fn draw_time_series(root: &Area<'_>, plot: &TimeSeriesPlot) -> DrawResult {
    root.fill(&WHITE)?;
    let (header, body) = root.split_vertically(px(60));
    let (width, _) = header.dim_in_pixel();
    let title = TextStyle::from((FONT, f64::from(px(27))).into_font().style(FontStyle::Bold))
        .pos(Pos::new(HPos::Center, VPos::Top));
    header.draw_text(&plot.title, &title, (width as i32 / 2, px(14)))?;
    let (t0, t1) = (plot.t[0], plot.t[plot.t.len() - 1]);
    let panels = body
        .margin(0, px(10), px(10), px(20))
        .split_evenly((plot.panels.len(), 1));
    for (i, (area, panel)) in panels.iter().zip(&plot.panels).enumerate() {
        let last = i == panels.len() - 1;
        let (y0, y1) = y_range(panel.series.iter().flat_map(|(_, v)| v).copied());
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.caption, font(21))
            .margin_top(px(4))
            .margin_right(px(16))
            .margin_bottom(px(if last { 0 } else { 8 }))
            .x_label_area_size(px(if last { 54 } else { 28 }))
            .y_label_area_size(px(80))
            .build_cartesian_2d(t0..t1, y0..y1)?;
        let mut mesh = chart.configure_mesh();
        mesh.y_desc(panel.y_label.as_str())
            .label_style(font(15))
            .axis_desc_style(font(17))
            .axis_style(BLACK.mix(0.6).stroke_width(px(1) as u32))
            .bold_line_style(BLACK.mix(0.12).stroke_width(px(1) as u32))
            .light_line_style(TRANSPARENT)
            .set_all_tick_mark_size(px(5))
            .x_labels(11)
            .y_labels(7);
        if last {
            mesh.x_desc("time t [s]");
        }
        mesh.draw()?;
        for (k, (label, values)) in panel.series.iter().enumerate() {
            let color = SERIES_COLORS[k];
            let style = color.stroke_width(px(2) as u32);
            let points: Vec<(f64, f64)> =
                plot.t.iter().copied().zip(values.iter().copied()).collect();
            let dashes = [(0, 0), (px(12), px(6)), (px(4), px(4))][k];
            let legend = move |(x, y): (i32, i32)| {
                PathElement::new(
                    vec![(x, y), (x + px(30), y)],
                    color.stroke_width(px(2) as u32),
                )
            };
            if dashes.0 == 0 {
                chart
                    .draw_series(LineSeries::new(points, style))?
                    .label(label.as_str())
                    .legend(legend);
            } else {
                chart
                    .draw_series(DashedLineSeries::new(points, dashes.0, dashes.1, style))?
                    .label(label.as_str())
                    .legend(move |(x, y): (i32, i32)| {
                        DashedPathElement::new(
                            vec![(x, y), (x + px(30), y)],
                            dashes.0,
                            dashes.1,
                            color.stroke_width(px(2) as u32),
                        )
                    });
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(font(15))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .legend_area_size(px(36))
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plot(n: usize) -> ComparisonPlot {
        let t: Vec<f64> = (0..n).map(|j| j as f64 / (n - 1) as f64).collect();
        let wave = |k: f64| t.iter().map(|t| (k * t).sin()).collect::<Vec<f64>>();
        ComparisonPlot {
            title: "Actuator torques".into(),
            quantity: "torque".into(),
            symbol: "tau".into(),
            unit: "N m".into(),
            complete: [wave(1.0), wave(2.0), wave(3.0)],
            simplified: [wave(1.1), wave(2.1), wave(3.1)],
            t,
        }
    }

    #[test]
    fn svg_has_title_legend_panels_and_units() {
        let svg = comparison_svg(&plot(21)).expect("plot");
        assert!(svg.starts_with("<svg width=\"960\" height=\"1080\" viewBox=\"0 0 1920 2160\""));
        for text in [
            "Actuator torques",
            COMPLETE_LABEL,
            SIMPLIFIED_LABEL,
            "Actuator A",
            "Actuator B",
            "Actuator C",
            "tau_A [N m]",
            "time t [s]",
        ] {
            assert!(svg.contains(text), "missing {text:?}");
        }
    }

    #[test]
    fn non_finite_values_are_rejected_with_their_place() {
        let mut p = plot(5);
        p.simplified[1][3] = f64::NAN;
        let err = comparison_svg(&p).expect_err("NaN must be rejected");
        assert!(
            matches!(
                err,
                PlotError::NonFinite {
                    model: "simplified",
                    leg: "B",
                    ..
                }
            ),
            "{err}"
        );
    }

    #[test]
    fn too_few_or_mismatched_samples_are_rejected() {
        let mut p = plot(5);
        p.complete[0].pop();
        assert!(matches!(comparison_svg(&p), Err(PlotError::BadData)));
        let mut p = plot(2);
        p.t.truncate(1);
        assert!(matches!(comparison_svg(&p), Err(PlotError::BadData)));
    }

    #[test]
    fn time_series_have_captions_legends_and_refuse_bad_data() {
        let t: Vec<f64> = (0..11).map(|j| j as f64 / 10.0).collect();
        let series = |k: f64| t.iter().map(|t| (k * t).sin()).collect::<Vec<f64>>();
        let mut plot = TimeSeriesPlot {
            title: "Simulated motion".into(),
            panels: vec![Panel {
                caption: "Actuated angles".into(),
                y_label: "phi10 [rad]".into(),
                series: vec![
                    ("phi10_A".into(), series(1.0)),
                    ("phi10_B".into(), series(2.0)),
                    ("phi10_C".into(), series(3.0)),
                ],
            }],
            t,
        };
        let svg = time_series_svg(&plot).expect("plot");
        for text in [
            "Simulated motion",
            "Actuated angles",
            "phi10 [rad]",
            "phi10_C",
            "time t [s]",
        ] {
            assert!(svg.contains(text), "missing {text:?}");
        }
        plot.panels[0].series[1].1[4] = f64::NAN;
        assert!(matches!(time_series_svg(&plot), Err(PlotError::BadData)));
    }

    #[test]
    fn y_range_pads_and_handles_constants() {
        let (lo, hi) = y_range([0.0, 10.0].into_iter());
        assert!((lo + 0.8).abs() < 1e-12 && (hi - 10.8).abs() < 1e-12);
        assert_eq!(y_range([0.0, 0.0].into_iter()), (-1.0, 1.0));
        let (lo, hi) = y_range([2.0, 2.0].into_iter());
        assert!(lo < 2.0 && hi > 2.0);
    }
}
