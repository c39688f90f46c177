//! PNG figures: a grid of line-chart panels with optional vertical frequency markers.
//!
//! Text is drawn with DejaVu Sans embedded in the binary (crate `dejavu`), registered once for
//! plotters' `ab_glyph` backend, so figures render on machines without system fonts.

use std::path::Path;
use std::sync::Once;

use bearing::signal::Spectrum;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use plotters::style::FontStyle;

use crate::error::CliError;

/// One curve.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text (empty: no legend entry).
    pub label: String,
    /// (x, y) points in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Index into the palette.
    pub color: usize,
}

/// A vertical line at a frequency (or time) of interest, with a short tag drawn at its top.
#[derive(Clone, Debug)]
pub struct Marker {
    /// Position on the x axis.
    pub x: f64,
    /// Tag, e.g. "BPFI" or "2×BPFI".
    pub label: String,
    /// Index into the palette.
    pub color: usize,
}

/// One chart of a figure.
#[derive(Clone, Debug)]
pub struct Panel {
    /// Caption above the chart, e.g. "(a) peak".
    pub title: String,
    /// x axis description with unit.
    pub x_label: String,
    /// y axis description with unit.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Vertical markers.
    pub markers: Vec<Marker>,
    /// x range; None: the data's.
    pub x_range: Option<(f64, f64)>,
}

impl Series {
    /// A curve without a legend entry.
    pub fn unlabelled(points: Vec<(f64, f64)>, color: usize) -> Series {
        Series {
            label: String::new(),
            points,
            color,
        }
    }
}

/// The (frequency, amplitude) points of `spectrum` up to `max_frequency`.
pub fn spectrum_points(spectrum: &Spectrum, max_frequency: f64) -> Vec<(f64, f64)> {
    spectrum
        .frequencies()
        .zip(&spectrum.amplitudes)
        .take_while(|(f, _)| *f <= max_frequency)
        .map(|(f, &a)| (f, a))
        .collect()
}

impl Panel {
    /// A chart of `series` with its caption and axis labels: no markers, the data's x range.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        series: Vec<Series>,
    ) -> Panel {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series,
            markers: Vec::new(),
            x_range: None,
        }
    }

    /// The chart with its x axis from 0 to `x_max`.
    pub fn with_x_up_to(self, x_max: f64) -> Panel {
        Panel {
            x_range: Some((0.0, x_max)),
            ..self
        }
    }

    /// The chart with vertical `markers`.
    pub fn with_markers(self, markers: Vec<Marker>) -> Panel {
        Panel { markers, ..self }
    }
}

static FONTS: Once = Once::new();

fn register_fonts() {
    FONTS.call_once(|| {
        for (style, bytes) in [
            (FontStyle::Normal, dejavu::sans::regular()),
            (FontStyle::Bold, dejavu::sans::bold()),
            (FontStyle::Oblique, dejavu::sans::oblique()),
            (FontStyle::Italic, dejavu::sans::oblique()),
        ] {
            // the bundled TTF is valid; a failure here would be a broken build of the crate
            plotters::style::register_font("sans-serif", style, bytes)
                .unwrap_or_else(|_| panic!("embedded DejaVu Sans font is unreadable"));
        }
    });
}

/// A colour of a palette that stays distinguishable for up to ~20 curves.
pub fn palette(index: usize) -> RGBColor {
    const COLORS: [RGBColor; 10] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    let base = COLORS[index % COLORS.len()];
    if (index / COLORS.len()) % 2 == 1 {
        // second round: darker shades of the same hues
        RGBColor(base.0 / 2, base.1 / 2, base.2 / 2)
    } else {
        base
    }
}

/// An ordered colour scale for curves that differ in one ordered parameter (a speed, a width, a
/// load): curve `i` is drawn in viridis at the position of `values[i]` between the smallest and
/// the largest value, and the figure gets a colour bar with every value labelled. Unlike the
/// qualitative [`palette`], the hue says where a curve lies in the range.
#[derive(Clone, Debug)]
pub struct ColorScale {
    /// Name of the parameter with its unit, shown above the bar, e.g. "speed (rpm)".
    pub label: String,
    /// The parameter's value of each curve, indexed like [`Series::color`].
    pub values: Vec<f64>,
}

/// Upper end of the viridis range used: its last tenth is a yellow too pale for a thin line on
/// white.
const VIRIDIS_TOP: f64 = 0.9;

impl ColorScale {
    /// As [`draw_figure`] into a (rows, cols) `grid`, but every series is coloured by this scale
    /// and a colour bar labelled with its values stands at the right of the panels.
    pub fn draw_figure(
        &self,
        path: &Path,
        size: (u32, u32),
        title: &str,
        grid: (usize, usize),
        panels: &[Panel],
    ) -> Result<(), CliError> {
        draw_grid(path, size, title, grid, panels, Some(self), &[])
    }

    /// Colour of curve `index` (black for an index without a value).
    pub fn color(&self, index: usize) -> RGBColor {
        let Some(&value) = self.values.get(index) else {
            return BLACK;
        };
        let (lo, hi) = data_range(self.values.iter().copied()).unwrap_or((value, value));
        let position = if hi > lo {
            (value - lo) / (hi - lo)
        } else {
            0.0
        };
        ViridisRGB.get_color(position * VIRIDIS_TOP)
    }
}

fn data_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    (lo <= hi).then_some((lo, hi))
}

/// Widens a degenerate range and adds a margin of 5 % of the span on both sides.
fn padded(range: (f64, f64)) -> (f64, f64) {
    let (lo, hi) = range;
    let span = hi - lo;
    if span <= f64::EPSILON * hi.abs().max(lo.abs()).max(1e-300) {
        let half = if hi.abs() > 0.0 { hi.abs() * 0.05 } else { 1.0 };
        (lo - half, hi + half)
    } else {
        (lo - 0.05 * span, hi + 0.05 * span)
    }
}

type DrawResult<T> = Result<T, Box<dyn std::error::Error>>;

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
    series_color: &dyn Fn(usize) -> RGBColor,
    y_range: Option<(f64, f64)>,
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    let x_range = panel
        .x_range
        .or_else(|| {
            data_range(
                panel
                    .series
                    .iter()
                    .flat_map(|s| s.points.iter().map(|p| p.0)),
            )
        })
        .unwrap_or((0.0, 1.0));
    let visible_y = panel.series.iter().flat_map(|s| {
        s.points
            .iter()
            .filter(|p| p.0 >= x_range.0 && p.0 <= x_range.1)
            .map(|p| p.1)
    });
    let (y_lo, y_hi) =
        y_range.unwrap_or_else(|| padded(data_range(visible_y).unwrap_or((0.0, 1.0))));
    let (x_lo, x_hi) = if panel.x_range.is_some() {
        x_range
    } else {
        padded(x_range)
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 20))
        .margin(8)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .light_line_style(WHITE)
        .y_label_formatter(&|v| format_tick(snap_to_zero(*v, y_hi - y_lo)))
        .x_label_formatter(&|v| format_tick(snap_to_zero(*v, x_hi - x_lo)))
        .draw()?;
    let mut visible: Vec<&Marker> = panel
        .markers
        .iter()
        .filter(|m| m.x >= x_lo && m.x <= x_hi)
        .collect();
    visible.sort_by(|a, b| a.x.total_cmp(&b.x));
    // labels closer than 5 % of the axis to the previous one on the same row move a row down
    let mut row_ends: Vec<f64> = Vec::new();
    for marker in visible {
        let color = palette(marker.color).mix(0.55);
        chart.draw_series(LineSeries::new(
            vec![(marker.x, y_lo), (marker.x, y_hi)],
            color.stroke_width(1),
        ))?;
        if marker.label.is_empty() {
            continue;
        }
        let width = 0.05 * (x_hi - x_lo);
        let row = row_ends
            .iter()
            .position(|&end| marker.x >= end)
            .unwrap_or(row_ends.len());
        if row == row_ends.len() {
            row_ends.push(f64::NEG_INFINITY);
        }
        row_ends[row] = marker.x + width;
        let y = y_hi - row as f64 * 0.05 * (y_hi - y_lo);
        chart.draw_series(std::iter::once(Text::new(
            marker.label.clone(),
            (marker.x, y),
            ("sans-serif", 12).into_font().color(&palette(marker.color)),
        )))?;
    }
    let mut has_legend = false;
    for series in &panel.series {
        let color = series_color(series.color);
        let drawn = chart.draw_series(LineSeries::new(
            series.points.iter().copied(),
            color.stroke_width(if panel.series.len() > 1 { 2 } else { 1 }),
        ))?;
        if !series.label.is_empty() {
            has_legend = true;
            drawn.label(series.label.clone()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
        }
    }
    if has_legend {
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 11))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    Ok(())
}

/// A discrete colour bar: one block per value, the smallest at the bottom, each labelled.
fn draw_color_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    scale: &ColorScale,
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    let (_, height) = area.dim_in_pixel();
    let mut order: Vec<usize> = (0..scale.values.len()).collect();
    order.sort_by(|&a, &b| scale.values[b].total_cmp(&scale.values[a]));
    let (top, bottom) = (60, height as i32 - 60);
    let block = (bottom - top) / order.len().max(1) as i32;
    let (x0, x1) = (10, 40);
    area.draw(&Text::new(
        scale.label.clone(),
        (x0, top - 30),
        ("sans-serif", 15).into_font(),
    ))?;
    for (row, &i) in order.iter().enumerate() {
        let y0 = top + row as i32 * block;
        area.draw(&Rectangle::new(
            [(x0, y0), (x1, y0 + block)],
            scale.color(i).filled(),
        ))?;
        area.draw(&Text::new(
            format_tick(scale.values[i]),
            (x1 + 8, y0 + block / 2 - 7),
            ("sans-serif", 14).into_font(),
        ))?;
    }
    area.draw(&Rectangle::new(
        [(x0, top), (x1, top + block * order.len() as i32)],
        BLACK.mix(0.5).stroke_width(1),
    ))?;
    Ok(())
}

/// A tick a rounding error away from zero (relative to the axis span) is zero.
fn snap_to_zero(v: f64, span: f64) -> f64 {
    if v.abs() <= 1e-9 * span.abs() {
        0.0
    } else {
        v
    }
}

/// Tick text: plain decimals for ordinary magnitudes, scientific notation for tiny or huge ones.
pub fn format_tick(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.1e}")
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 1.0 {
        format!("{v:.2}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .into()
    } else {
        format!("{v:.4}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .into()
    }
}

/// Draws `panels` row by row into a `rows` × `cols` grid, with a figure title, as a PNG; series
/// colours from the qualitative [`palette`].
pub fn draw_figure(
    path: &Path,
    size: (u32, u32),
    title: &str,
    rows: usize,
    cols: usize,
    panels: &[Panel],
) -> Result<(), CliError> {
    draw_grid(path, size, title, (rows, cols), panels, None, &[])
}

/// As [`draw_figure`], with the y range of panel i fixed to `y_ranges[i]` where it is Some
/// (e.g. two panels on the same scale); missing entries: the data's range.
pub fn draw_figure_with_y_ranges(
    path: &Path,
    size: (u32, u32),
    title: &str,
    grid: (usize, usize),
    panels: &[Panel],
    y_ranges: &[Option<(f64, f64)>],
) -> Result<(), CliError> {
    draw_grid(path, size, title, grid, panels, None, y_ranges)
}

/// Width \[px\] of the colour bar's strip: the bar, its value labels and a margin.
const COLOR_BAR_WIDTH: u32 = 130;

fn draw_grid(
    path: &Path,
    size: (u32, u32),
    title: &str,
    (rows, cols): (usize, usize),
    panels: &[Panel],
    scale: Option<&ColorScale>,
    y_ranges: &[Option<(f64, f64)>],
) -> Result<(), CliError> {
    register_fonts();
    let result: DrawResult<()> = (|| {
        let root = BitMapBackend::new(path, size).into_drawing_area();
        root.fill(&WHITE)?;
        let root = if title.is_empty() {
            root
        } else {
            root.titled(title, ("sans-serif", 24))?
        };
        let (grid, series_color): (_, Box<dyn Fn(usize) -> RGBColor>) = match scale {
            Some(scale) => {
                let width = root.dim_in_pixel().0;
                let (grid, bar) = root.split_horizontally(width.saturating_sub(COLOR_BAR_WIDTH));
                draw_color_bar(&bar, scale)?;
                (grid, Box::new(|i| scale.color(i)))
            }
            None => (root, Box::new(palette)),
        };
        let areas = grid.split_evenly((rows, cols));
        for (i, (area, panel)) in areas.iter().zip(panels).enumerate() {
            let y_range = y_ranges.get(i).copied().flatten();
            draw_panel(area, panel, &series_color, y_range)?;
        }
        grid.present()?;
        Ok(())
    })();
    result.map_err(|e| CliError::Plot {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Every `step`-th point of a long record and the extremes in between, so that a PNG a few
/// thousand pixels wide still shows every impact's peak.
pub fn min_max_decimated(points: &[(f64, f64)], max_points: usize) -> Vec<(f64, f64)> {
    if points.len() <= max_points || max_points < 4 {
        return points.to_vec();
    }
    let chunk = points.len().div_ceil(max_points / 2);
    let mut out = Vec::with_capacity(max_points + 2);
    for c in points.chunks(chunk) {
        let (min_i, max_i) = c.iter().enumerate().fold((0, 0), |(lo, hi), (i, p)| {
            (
                if p.1 < c[lo].1 { i } else { lo },
                if p.1 > c[hi].1 { i } else { hi },
            )
        });
        let (a, b) = if min_i <= max_i {
            (min_i, max_i)
        } else {
            (max_i, min_i)
        };
        out.push(c[a]);
        if b != a {
            out.push(c[b]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_short() {
        assert_eq!(format_tick(0.0), "0");
        assert_eq!(format_tick(162.8), "163");
        assert_eq!(format_tick(2.50), "2.5");
        assert_eq!(format_tick(0.0125), "0.0125");
        assert_eq!(format_tick(2.9e-5), "2.9e-5");
        assert_eq!(format_tick(snap_to_zero(-1.1e-16, 1.4)), "0");
        assert_eq!(format_tick(snap_to_zero(2e-7, 1e-6)), "2.0e-7");
    }

    #[test]
    fn decimation_keeps_the_extremes() {
        let points: Vec<(f64, f64)> = (0..10_000)
            .map(|k| (k as f64, if k == 4321 { 50.0 } else { (k % 7) as f64 }))
            .collect();
        let reduced = min_max_decimated(&points, 500);
        assert!(reduced.len() <= 502);
        assert!(reduced.contains(&(4321.0, 50.0)));
        assert!(reduced.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn draws_a_png_with_text() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.png");
        let sine = Series {
            label: "sine".into(),
            points: (0..100)
                .map(|k| (k as f64, (k as f64 / 10.0).sin()))
                .collect(),
            color: 0,
        };
        let panel = Panel::new("(a) test", "frequency (Hz)", "amplitude (g)", vec![sine])
            .with_markers(vec![Marker {
                x: 50.0,
                label: "BPFI".into(),
                color: 3,
            }]);
        draw_figure(
            &path,
            (400, 300),
            "figure",
            1,
            1,
            std::slice::from_ref(&panel),
        )
        .unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        let scale = ColorScale {
            label: "speed (rpm)".into(),
            values: vec![500.0],
        };
        let ordered = dir.path().join("ordered.png");
        scale
            .draw_figure(&ordered, (600, 300), "figure", (1, 1), &[panel])
            .unwrap();
        assert_eq!(&std::fs::read(&ordered).unwrap()[1..4], b"PNG");
    }

    /// Relative luminance (Rec. 709 weights of the sRGB values, no linearization): enough to
    /// order colours from dark to light.
    fn luminance(c: RGBColor) -> f64 {
        0.2126 * f64::from(c.0) + 0.7152 * f64::from(c.1) + 0.0722 * f64::from(c.2)
    }

    #[test]
    fn an_ordered_scale_gets_lighter_with_the_value_and_never_repeats() {
        // Curves in any order: the colour follows the value, not the index.
        let values = vec![1500.0, 500.0, 15_500.0, 2500.0, 9500.0, 10_500.0];
        let scale = ColorScale {
            label: "speed (rpm)".into(),
            values: values.clone(),
        };
        let mut by_value: Vec<usize> = (0..values.len()).collect();
        by_value.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
        let shades: Vec<f64> = by_value
            .iter()
            .map(|&i| luminance(scale.color(i)))
            .collect();
        assert!(shades.windows(2).all(|w| w[0] < w[1]), "{shades:?}");
        // the ends of the range are viridis' dark violet and (short of its palest yellow) green-yellow
        assert_eq!(scale.color(1), ViridisRGB.get_color(0.0));
        assert_eq!(scale.color(2), ViridisRGB.get_color(VIRIDIS_TOP));
        // 9500 and 500 rpm: the qualitative palette gave both the same blue
        assert_ne!(scale.color(4), scale.color(1));
        assert_eq!(scale.color(99), BLACK);
    }
}
