//! `states.csv`, `summary.json` and the run plots, written as each state finishes so an
//! interrupted run keeps every finished state.

use super::{Branch, Ending, StateMeasurement, Weighting, fit_hyperbolic};
use crate::plot::{Figure, Marker, Series, Style};
use anyhow::{Context, Result};
use plotters::chart::SeriesLabelPosition;
use std::fs::File;
use std::path::{Path, PathBuf};

/// Writes `states.csv` row by row (flushed), and the plots of the rows so far. The
/// file is created with the first row, so a run stopped before its first state leaves
/// no empty `states.csv` (the header comes from the first row).
pub struct StatesWriter {
    dir: PathBuf,
    csv: Option<csv::Writer<File>>,
    rows: Vec<StateMeasurement>,
    plots: bool,
    sample: Option<String>,
}

/// The row as `states.csv` shows it: the input column `suction_kpa` without the noise
/// of its unit conversion ([`crate::units::without_noise`]); every computed column, and
/// `summary.json`, keep the exact values.
fn echoed(row: &StateMeasurement) -> StateMeasurement {
    StateMeasurement {
        suction_kpa: crate::units::without_noise(row.suction_kpa),
        ..row.clone()
    }
}

impl StatesWriter {
    /// A writer of `dir/states.csv` (created with the first row).
    pub fn new(dir: &Path, plots: bool) -> Self {
        StatesWriter {
            dir: dir.to_path_buf(),
            csv: None,
            rows: Vec::new(),
            plots,
            sample: None,
        }
    }

    /// Name the sample in the plot titles (the configuration's `name`).
    pub fn named(mut self, sample: Option<&str>) -> Self {
        self.sample = sample.map(str::to_string);
        self
    }

    /// Append one state, flush it to disk and refresh the plots.
    pub fn push(&mut self, row: StateMeasurement) -> Result<()> {
        let csv = match &mut self.csv {
            Some(csv) => csv,
            None => self.csv.insert(self.create()?),
        };
        csv.serialize(echoed(&row))?;
        csv.flush()?;
        self.rows.push(row);
        if self.plots {
            self.plot()?;
        }
        Ok(())
    }

    /// Start again from the `rows` of an interrupted run (before any push): `states.csv`
    /// is rewritten with them, the same bytes the run wrote, and the plots redrawn; with
    /// no rows, a `states.csv` left by the interrupted run is removed.
    pub fn resume_from(&mut self, rows: Vec<StateMeasurement>) -> Result<()> {
        if rows.is_empty() {
            let path = self.dir.join("states.csv");
            if path.is_file() {
                std::fs::remove_file(&path)
                    .with_context(|| format!("removing {}", path.display()))?;
            }
            return Ok(());
        }
        let mut csv = self.create()?;
        for row in &rows {
            csv.serialize(echoed(row))?;
        }
        csv.flush()?;
        self.csv = Some(csv);
        self.rows = rows;
        if self.plots {
            self.plot()?;
        }
        Ok(())
    }

    fn create(&self) -> Result<csv::Writer<File>> {
        let path = self.dir.join("states.csv");
        csv::Writer::from_path(&path).with_context(|| format!("creating {}", path.display()))
    }

    /// The rows written so far.
    pub fn rows(&self) -> &[StateMeasurement] {
        &self.rows
    }

    /// One series per branch; a branch that follows another starts from the state where
    /// the path turned, so the curves join (drying then wetting).
    fn series(&self, y: impl Fn(&StateMeasurement) -> f64, style: Style) -> Vec<Series> {
        [Branch::Drying, Branch::Wetting]
            .into_iter()
            .filter_map(|dir| {
                let first = self.rows.iter().position(|r| r.direction == dir)?;
                let turn = first.checked_sub(1).map(|k| &self.rows[k]);
                let pts: Vec<(f64, f64)> = turn
                    .into_iter()
                    .chain(self.rows[first..].iter().filter(|r| r.direction == dir))
                    .map(|r| (r.suction_kpa, y(r)))
                    .collect();
                Some(Series::new(dir.name(), pts, style))
            })
            .collect()
    }

    /// The states that did not end balanced, as marker series: step-capped (not in
    /// equilibrium) and stationary (accepted with the unbalanced force above tolerance).
    fn marks(&self, y: impl Fn(&StateMeasurement) -> f64) -> Vec<Series> {
        [
            (Ending::StepCap, "step cap reached", Marker::Cross),
            (Ending::Stationary, "stationary", Marker::Triangle),
        ]
        .into_iter()
        .map(|(ending, name, marker)| {
            let pts = self
                .rows
                .iter()
                .filter(|r| r.equilibrium == ending)
                .map(|r| (r.suction_kpa, y(r)))
                .collect();
            Series::new(name, pts, Style::Points).marked(marker)
        })
        .collect()
    }

    /// The hyperbolic SSCC fitted to the drying states (as in `summary.json`), drawn
    /// over their suction range, with a and b in its label.
    fn fitted_hyperbola(&self) -> Option<Series> {
        let fit = fit_hyperbolic(&self.rows, Weighting::Unweighted)?;
        let (lo, hi) = self
            .rows
            .iter()
            .filter(|r| r.direction == Branch::Drying && r.suction_kpa > 0.0)
            .fold((f64::INFINITY, 0.0_f64), |(lo, hi), r| {
                (lo.min(r.suction_kpa), hi.max(r.suction_kpa))
            });
        let n = 100;
        let pts = (0..=n)
            .map(|i| {
                let su = lo * (hi / lo).powf(f64::from(i) / f64::from(n));
                (su, su / (fit.a + fit.b_per_kpa * su))
            })
            .collect();
        Some(Series::new(
            format!(
                "fit σs = Su/(a + b·Su): a = {}, b = {} /kPa (R² = {:.3})",
                crate::units::short(fit.a),
                crate::units::short(fit.b_per_kpa),
                fit.r2
            ),
            pts,
            Style::Line,
        ))
    }

    fn title(&self, what: &str) -> String {
        match &self.sample {
            Some(name) => format!("{what}: {name}"),
            None => what.to_string(),
        }
    }

    fn plot(&self) -> Result<()> {
        let su = "Suction Su (kPa)";
        let saturation = |r: &StateMeasurement| r.saturation;
        let mut swcc = Figure::new(self.title("SWCC"), su, "Degree of saturation Sr (-)").log_x();
        swcc.series = self.series(saturation, Style::LinePoints);
        swcc.series.extend(self.marks(saturation));
        swcc.save(&self.dir.join("swcc"))?;
        let sigma = |r: &StateMeasurement| r.suction_stress_kpa;
        let mut sscc = Figure::new(self.title("SSCC"), su, "Suction stress σs (kPa)")
            .log_x()
            .legend_at(SeriesLabelPosition::UpperLeft);
        sscc.series = self.series(sigma, Style::LinePoints);
        sscc.series.extend(self.fitted_hyperbola());
        sscc.series.extend(self.marks(sigma));
        sscc.save(&self.dir.join("sscc"))?;
        let mut micro = Figure::new(
            self.title("Bridges per particle Ke and mean fusion number Me"),
            su,
            "Ke, Me (-)",
        )
        .log_x();
        for (name, f) in [
            (
                "Ke",
                (|r: &StateMeasurement| r.bridges_per_particle) as fn(&StateMeasurement) -> f64,
            ),
            ("Me", |r: &StateMeasurement| r.mean_fusion_number),
        ] {
            for mut s in self.series(f, Style::LinePoints) {
                s.name = format!("{name} ({})", s.name);
                micro.series.push(s);
            }
        }
        micro.save(&self.dir.join("micro"))
    }
}
