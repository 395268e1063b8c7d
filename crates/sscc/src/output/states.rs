//! `states.csv`, `summary.json` and the run plots, written as each state finishes so an
//! interrupted run keeps every finished state.

use crate::plot::{Figure, Series, Style};
use anyhow::{Context, Result};
use plotters::chart::SeriesLabelPosition;
use serde::Serialize;
use std::fs::File;
use std::path::{Path, PathBuf};

/// One equilibrium state of a suction path: a row of `states.csv` (units in the names).
#[derive(Debug, Clone, Serialize)]
pub struct StateRecord {
    /// Index along the path (0-based).
    pub state: usize,
    /// `drying` or `wetting`.
    pub direction: &'static str,
    /// Suction Su = u_a − u_w (kPa).
    pub suction_kpa: f64,
    /// Degree of saturation S_r = V_w/V_V.
    pub saturation: f64,
    /// Suction stress σ_s = tr(σ^cap)/3 (kPa, ≥ 0 for attraction).
    pub suction_stress_kpa: f64,
    /// Bishop's χ = σ_s/Su (NaN at Su = 0).
    pub chi: f64,
    /// Ke = 2·bridges/spheres.
    pub bridges_per_particle: f64,
    /// Me = mean fusion number per bridge.
    pub mean_fusion_number: f64,
    /// Contacts per sphere.
    pub coordination_number: f64,
    /// Porosity n = V_V/V.
    pub porosity: f64,
    /// Mean net stress tr(σ_contact − σ^cap)/3 (kPa, compression positive).
    pub net_stress_kpa: f64,
    /// Mean effective (contact) stress σ' = net + σ_s (kPa).
    pub effective_stress_kpa: f64,
    /// DEM steps taken for this state.
    pub steps: usize,
    /// Unbalanced-force ratio at the end of the state.
    pub unbalanced_force: f64,
    /// Whether the state was accepted as equilibrium before the step cap.
    pub converged: bool,
    /// How: `balanced` (unbalanced force below tolerance, stress on target),
    /// `stationary` (suction stress and porosity stationary, stress on target),
    /// `frozen` (no dynamics) or `step-cap` (not in equilibrium).
    pub equilibrium: &'static str,
    /// Number of liquid bridges.
    pub bridges: usize,
    /// Liquid volume of the pendular bridges ΣV_m (mm³).
    pub bridge_volume_mm3: f64,
    /// Water volume V_w (mm³): ΣV_m plus the pore water of the paper's Eq. 1.
    pub water_volume_mm3: f64,
    /// Capillary stress tensor components (kPa, positive for attraction).
    pub sigma_cap_xx_kpa: f64,
    /// σ^cap_yy (kPa).
    pub sigma_cap_yy_kpa: f64,
    /// σ^cap_zz (kPa).
    pub sigma_cap_zz_kpa: f64,
    /// σ^cap_xy (kPa).
    pub sigma_cap_xy_kpa: f64,
    /// σ^cap_xz (kPa).
    pub sigma_cap_xz_kpa: f64,
    /// σ^cap_yz (kPa).
    pub sigma_cap_yz_kpa: f64,
    /// Wall time of this state (s).
    pub wall_seconds: f64,
}

/// Writes `states.csv` row by row (flushed), and the plots of the rows so far.
pub struct StatesWriter {
    dir: PathBuf,
    csv: csv::Writer<File>,
    rows: Vec<StateRecord>,
    plots: bool,
}

impl StatesWriter {
    /// Create `dir/states.csv`.
    pub fn create(dir: &Path, plots: bool) -> Result<Self> {
        let path = dir.join("states.csv");
        let csv = csv::Writer::from_path(&path)
            .with_context(|| format!("creating {}", path.display()))?;
        Ok(StatesWriter {
            dir: dir.to_path_buf(),
            csv,
            rows: Vec::new(),
            plots,
        })
    }

    /// Append one state, flush it to disk and refresh the plots.
    pub fn push(&mut self, row: StateRecord) -> Result<()> {
        self.csv.serialize(&row)?;
        self.csv.flush()?;
        self.rows.push(row);
        if self.plots {
            self.plot()?;
        }
        Ok(())
    }

    /// The rows written so far.
    pub fn rows(&self) -> &[StateRecord] {
        &self.rows
    }

    /// One series per branch; a branch that follows another starts from the state where
    /// the path turned, so the curves join (drying then wetting).
    fn series(&self, y: impl Fn(&StateRecord) -> f64, style: Style) -> Vec<Series> {
        ["drying", "wetting"]
            .iter()
            .filter_map(|dir| {
                let first = self.rows.iter().position(|r| r.direction == *dir)?;
                let turn = first.checked_sub(1).map(|k| &self.rows[k]);
                let pts: Vec<(f64, f64)> = turn
                    .into_iter()
                    .chain(self.rows[first..].iter().filter(|r| r.direction == *dir))
                    .map(|r| (r.suction_kpa, y(r)))
                    .collect();
                Some(Series::new(*dir, pts, style))
            })
            .collect()
    }

    fn plot(&self) -> Result<()> {
        let su = "Suction Su (kPa)";
        let mut swcc = Figure::new("SWCC", su, "Degree of saturation Sr (-)").log_x();
        swcc.series = self.series(|r| r.saturation, Style::LinePoints);
        swcc.save(&self.dir.join("swcc"))?;
        let mut sscc = Figure::new("SSCC", su, "Suction stress σs (kPa)")
            .log_x()
            .legend_at(SeriesLabelPosition::UpperLeft);
        sscc.series = self.series(|r| r.suction_stress_kpa, Style::LinePoints);
        sscc.save(&self.dir.join("sscc"))?;
        let mut micro = Figure::new(
            "Bridges per particle Ke and mean fusion number Me",
            su,
            "Ke, Me (-)",
        )
        .log_x();
        for (name, f) in [
            (
                "Ke",
                (|r: &StateRecord| r.bridges_per_particle) as fn(&StateRecord) -> f64,
            ),
            ("Me", |r: &StateRecord| r.mean_fusion_number),
        ] {
            for mut s in self.series(f, Style::LinePoints) {
                s.name = format!("{name} ({})", s.name);
                micro.series.push(s);
            }
        }
        micro.save(&self.dir.join("micro"))
    }
}

/// Write `value` as pretty JSON to `path` (replacing it).
pub fn write_json(path: &Path, value: &impl Serialize) -> Result<()> {
    let text = serde_json::to_string_pretty(value)?;
    std::fs::write(path, text + "\n").with_context(|| format!("writing {}", path.display()))
}
