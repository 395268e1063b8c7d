//! Line and scatter figures written as PNG and SVG, with an embedded font (no system fonts).

use anyhow::{Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The embedded font is valid TrueType; registration only fails on a corrupt file.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Straight segments between points.
    Line,
    /// Markers only.
    Points,
    /// Segments and markers.
    LinePoints,
}

/// One named series of (x, y) points.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub name: String,
    /// Data points (x, y); non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// Drawing style.
    pub style: Style,
}

impl Series {
    /// A series from its name, points and style.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Series {
            name: name.into(),
            points,
            style,
        }
    }
}

/// A 2D figure with axis labels (units included by the caller) and optional log x axis.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Title drawn above the plot.
    pub title: String,
    /// x-axis label, with units.
    pub x_label: String,
    /// y-axis label, with units.
    pub y_label: String,
    /// Logarithmic x axis (points with x ≤ 0 are skipped).
    pub x_log: bool,
    /// Logarithmic y axis (points with y ≤ 0 are skipped).
    pub y_log: bool,
    /// The data.
    pub series: Vec<Series>,
    /// Where the legend goes (pick a corner the curves leave empty).
    pub legend: SeriesLabelPosition,
}

impl Figure {
    /// An empty figure with linear axes.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Figure {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_log: false,
            y_log: false,
            series: Vec::new(),
            legend: SeriesLabelPosition::UpperRight,
        }
    }

    /// Use a logarithmic x axis.
    pub fn log_x(mut self) -> Self {
        self.x_log = true;
        self
    }

    /// Use a logarithmic y axis.
    pub fn log_y(mut self) -> Self {
        self.y_log = true;
        self
    }

    /// Put the legend at `position`.
    pub fn legend_at(mut self, position: SeriesLabelPosition) -> Self {
        self.legend = position;
        self
    }

    /// Add a series.
    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    fn visible(&self) -> Vec<Vec<(f64, f64)>> {
        self.series
            .iter()
            .map(|s| {
                s.points
                    .iter()
                    .copied()
                    .filter(|&(x, y)| {
                        x.is_finite()
                            && y.is_finite()
                            && (!self.x_log || x > 0.0)
                            && (!self.y_log || y > 0.0)
                    })
                    .collect()
            })
            .collect()
    }

    /// Write `<stem>.png` and `<stem>.svg`.
    pub fn save(&self, stem: &Path) -> Result<()> {
        register_font();
        let png = stem.with_extension("png");
        let svg = stem.with_extension("svg");
        {
            let root = BitMapBackend::new(&png, (900, 640)).into_drawing_area();
            self.draw(&root)
                .with_context(|| format!("drawing {}", png.display()))?;
            root.present()
                .with_context(|| format!("writing {}", png.display()))?;
        }
        {
            let root = SVGBackend::new(&svg, (900, 640)).into_drawing_area();
            self.draw(&root)
                .with_context(|| format!("drawing {}", svg.display()))?;
            root.present()
                .with_context(|| format!("writing {}", svg.display()))?;
        }
        Ok(())
    }

    fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if !lo.is_finite() {
            return if log { (0.1, 10.0) } else { (0.0, 1.0) };
        }
        if log {
            if hi <= lo * 1.0001 {
                (lo / 2.0, hi * 2.0)
            } else {
                (lo / 1.2, hi * 1.2)
            }
        } else {
            let pad = if hi > lo {
                0.05 * (hi - lo)
            } else {
                0.5 * lo.abs().max(1.0)
            };
            (lo - pad, hi + pad)
        }
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e:?}"))?;
        let data = self.visible();
        let x = Self::range(data.iter().flatten().map(|p| p.0), self.x_log);
        let y = Self::range(data.iter().flatten().map(|p| p.1), self.y_log);
        let mut builder = ChartBuilder::on(root);
        builder
            .caption(&self.title, ("sans-serif", 26))
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(70);
        macro_rules! body {
            ($chart:expr) => {{
                let mut chart = $chart;
                chart
                    .configure_mesh()
                    .x_desc(&self.x_label)
                    .y_desc(&self.y_label)
                    .label_style(("sans-serif", 16))
                    .axis_desc_style(("sans-serif", 18))
                    .draw()
                    .map_err(|e| anyhow::anyhow!("{e:?}"))?;
                for (k, (series, pts)) in self.series.iter().zip(&data).enumerate() {
                    let color = Palette99::pick(k).to_rgba();
                    let style = ShapeStyle::from(color).stroke_width(2);
                    let anno = match series.style {
                        Style::Line | Style::LinePoints => chart
                            .draw_series(LineSeries::new(pts.iter().copied(), style))
                            .map_err(|e| anyhow::anyhow!("{e:?}"))?,
                        Style::Points => chart
                            .draw_series(pts.iter().map(|&p| Circle::new(p, 4, style.filled())))
                            .map_err(|e| anyhow::anyhow!("{e:?}"))?,
                    };
                    anno.label(series.name.clone()).legend(move |(lx, ly)| {
                        PathElement::new(vec![(lx, ly), (lx + 20, ly)], color.stroke_width(3))
                    });
                    if series.style == Style::LinePoints {
                        chart
                            .draw_series(pts.iter().map(|&p| Circle::new(p, 4, style.filled())))
                            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
                    }
                }
                chart
                    .configure_series_labels()
                    .position(self.legend.clone())
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 16))
                    .draw()
                    .map_err(|e| anyhow::anyhow!("{e:?}"))?;
            }};
        }
        match (self.x_log, self.y_log) {
            (false, false) => body!(
                builder
                    .build_cartesian_2d(x.0..x.1, y.0..y.1)
                    .map_err(|e| anyhow::anyhow!("{e:?}"))?
            ),
            (true, false) => body!(
                builder
                    .build_cartesian_2d((x.0..x.1).log_scale(), y.0..y.1)
                    .map_err(|e| anyhow::anyhow!("{e:?}"))?
            ),
            (false, true) => body!(
                builder
                    .build_cartesian_2d(x.0..x.1, (y.0..y.1).log_scale())
                    .map_err(|e| anyhow::anyhow!("{e:?}"))?
            ),
            (true, true) => body!(
                builder
                    .build_cartesian_2d((x.0..x.1).log_scale(), (y.0..y.1).log_scale())
                    .map_err(|e| anyhow::anyhow!("{e:?}"))?
            ),
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_png_and_svg() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("fig");
        Figure::new("SSCC", "Suction Su (kPa)", "Suction stress σs (kPa)")
            .log_x()
            .with(Series::new(
                "DEM",
                vec![(1.0, 0.5), (10.0, 3.0), (100.0, 4.0)],
                Style::LinePoints,
            ))
            .with(Series::new(
                "fit",
                vec![(1.0, 0.4), (100.0, 4.1)],
                Style::Line,
            ))
            .save(&stem)
            .unwrap();
        let png = std::fs::metadata(stem.with_extension("png")).unwrap().len();
        let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
        assert!(png > 5_000, "png only {png} bytes");
        assert!(svg.contains("Suction stress"), "svg lacks the axis label");
    }
}
