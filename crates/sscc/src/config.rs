//! The experiment file (`sscc run CONFIG.toml`): sample, material, bridge, path,
//! equilibrium and outputs, with unit strings. Unknown keys and bad units are errors
//! that name the file, line and key; [`Config::validate`] checks the physics before any
//! work starts.

use crate::input_error;
use crate::units::serde_units::{Angle, Length, Pressure, SurfaceTension};
use anyhow::Result;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A whole experiment.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Free-text name, copied into the summary.
    #[serde(default)]
    pub name: Option<String>,
    /// What to simulate.
    pub sample: SampleCfg,
    /// Mechanical and capillary material constants.
    #[serde(default)]
    pub material: MaterialCfg,
    /// Liquid-bridge model.
    #[serde(default)]
    pub bridge: BridgeCfg,
    /// Suction path.
    pub path: PathCfg,
    /// Equilibrium criterion at each state.
    #[serde(default)]
    pub equilibrium: EquilibriumCfg,
    /// Outputs and threads.
    #[serde(default)]
    pub output: OutputCfg,
}

/// The sample: a random packing from a size distribution, a regular lattice, or a file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SampleCfg {
    /// Number of spheres of a random packing.
    #[serde(default)]
    pub particles: Option<usize>,
    /// Size distribution of a random packing.
    #[serde(default)]
    pub psd: Option<PsdCfg>,
    /// A regular lattice instead of a random packing.
    #[serde(default)]
    pub lattice: Option<LatticeCfg>,
    /// A packing file (Yade's SpherePack text format) instead of generating one.
    #[serde(default)]
    pub packing: Option<String>,
    /// Isotropic confining net stress (σ − u_a) the sample is compressed to and held at.
    #[serde(default = "default_net_stress")]
    pub net_stress: Pressure,
    /// Interparticle friction during compaction (sets the density): lower is denser.
    #[serde(default = "default_compaction_friction")]
    pub compaction_friction: Angle,
    /// Seed of the random generation.
    #[serde(default = "default_seed")]
    pub seed: u64,
}

/// A particle size distribution (diameters).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum PsdCfg {
    /// Diameters uniform in [d_min, d_max] by number.
    Uniform {
        /// Smallest diameter.
        d_min: Length,
        /// Largest diameter.
        d_max: Length,
    },
    /// Log-normal diameters: median d50 and standard deviation of ln d, optionally clipped.
    Lognormal {
        /// Median diameter.
        d50: Length,
        /// Standard deviation of ln d.
        sigma: f64,
        /// Lower clip.
        #[serde(default)]
        d_min: Option<Length>,
        /// Upper clip.
        #[serde(default)]
        d_max: Option<Length>,
    },
    /// The paper's regularized incomplete beta curve: passing by volume F(d) = I_x(a, b).
    Beta {
        /// Smallest diameter.
        d_min: Length,
        /// Largest diameter.
        d_max: Length,
        /// First shape parameter.
        a: f64,
        /// Second shape parameter.
        b: f64,
    },
    /// A tabulated sieve curve: diameters and percent passing by mass (increasing).
    Sieve {
        /// Sieve diameters.
        diameters: Vec<Length>,
        /// Percent passing by mass at each diameter.
        passing_percent: Vec<f64>,
    },
}

/// A regular lattice of touching equal spheres.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatticeCfg {
    /// Lattice type.
    pub kind: LatticeKind,
    /// Sphere radius.
    pub radius: Length,
    /// Unit cells per side.
    #[serde(default = "default_cells")]
    pub cells: usize,
}

/// The two verification lattices of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum LatticeKind {
    /// Simple cubic: 6 contacts, critical filling angle 45°.
    SimpleCubic,
    /// Face-centred cubic ("tetrahedral"): 12 contacts, critical filling angle 30°.
    Fcc,
}

/// Material constants (DESIGN §2 defaults: the paper's values).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialCfg {
    /// Particle density (kg/m³).
    #[serde(default = "default_density")]
    pub density: f64,
    /// Young's modulus E of the contact law k_n = 2E·R1R2/(R1+R2).
    #[serde(default = "default_young")]
    pub young: Pressure,
    /// α = k_s/k_n.
    #[serde(default = "default_stiffness_ratio")]
    pub stiffness_ratio: f64,
    /// Interparticle friction angle φ_p.
    #[serde(default = "default_friction")]
    pub friction: Angle,
    /// Cundall local damping coefficient.
    #[serde(default = "default_damping")]
    pub damping: f64,
    /// Liquid surface tension γ.
    #[serde(default = "default_gamma")]
    pub surface_tension: SurfaceTension,
    /// Contact angle θ, in [0°, 80°).
    #[serde(default)]
    pub contact_angle: Option<Angle>,
}

/// Liquid-bridge model choices.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BridgeCfg {
    /// `young-laplace` (exact, default) or `toroidal`.
    #[serde(default = "default_model")]
    pub model: bridge::Model,
    /// Force reduction by fusion: `linear` F/(1+m) (the paper), `binary` (Yade) or `none`.
    #[serde(default)]
    pub fusion: dem::capillary::fusion::FusionRule,
}

/// Direction of a suction path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// Increasing suction from a wet start (bridges at every pair within rupture first).
    #[default]
    Drying,
    /// Decreasing suction; bridges form only at contact.
    Wetting,
    /// Drying to the highest suction, then wetting back.
    DryingWetting,
}

/// How the sample is held while suction changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum PathControl {
    /// The servo holds the net stress (contact − capillary) at its target.
    #[default]
    NetStress,
    /// Fixed cell: the particles move, the volume does not.
    ConstantVolume,
    /// No dynamics: bridges evaluated on the fixed packing (fast SWCC/SSCC).
    Frozen,
}

/// A logarithmic range of suctions.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LogRange {
    /// Lowest suction (> 0).
    pub from: Pressure,
    /// Highest suction.
    pub to: Pressure,
    /// Number of suctions, ends included (≥ 2).
    pub points: usize,
}

/// The suction path.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathCfg {
    /// Explicit suctions (sorted along the path's direction).
    #[serde(default)]
    pub suctions: Option<Vec<Pressure>>,
    /// Log-spaced suctions instead of a list.
    #[serde(default)]
    pub log_range: Option<LogRange>,
    /// Drying, wetting or drying then wetting.
    #[serde(default)]
    pub direction: Direction,
    /// Net stress, constant volume, or frozen geometry.
    #[serde(default)]
    pub control: PathControl,
    /// Σm in the saturated regime; by default taken at the path's lowest suction.
    #[serde(default)]
    pub m_sat: Option<f64>,
}

/// Equilibrium criterion (DESIGN §4).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EquilibriumCfg {
    /// Unbalanced-force ratio below which a state is in equilibrium.
    #[serde(default = "default_unbalanced")]
    pub unbalanced_force: f64,
    /// Relative tolerance on the net stress target.
    #[serde(default = "default_stress_tolerance")]
    pub stress_tolerance: f64,
    /// Step cap per state (reported when hit).
    #[serde(default = "default_max_steps")]
    pub max_steps: usize,
    /// Also accept a state whose suction stress and porosity spread by less than
    /// `stationary_tolerance` over this many checks of 100 steps, with the stress on
    /// target (fusion chatter can keep the unbalanced force up); 0 turns it off.
    #[serde(default = "default_stationary_window")]
    pub stationary_window: u64,
    /// Relative spread allowed for a stationary state.
    #[serde(default = "default_stationary_tolerance")]
    pub stationary_tolerance: f64,
    /// Step cap of the sample preparation (compression).
    #[serde(default = "default_prepare_steps")]
    pub prepare_max_steps: usize,
}

/// Outputs.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputCfg {
    /// Write ParaView snapshots per state.
    #[serde(default = "yes")]
    pub vtk: bool,
    /// Write PNG/SVG plots.
    #[serde(default = "yes")]
    pub plots: bool,
    /// Worker threads (0: all cores).
    #[serde(default)]
    pub threads: usize,
}

fn default_net_stress() -> Pressure {
    Pressure(50e3)
}
fn default_compaction_friction() -> Angle {
    Angle(5f64.to_radians())
}
fn default_seed() -> u64 {
    1
}
fn default_cells() -> usize {
    4
}
fn default_density() -> f64 {
    2650.0
}
fn default_young() -> Pressure {
    Pressure(50e6)
}
fn default_stiffness_ratio() -> f64 {
    0.4
}
fn default_friction() -> Angle {
    Angle(30f64.to_radians())
}
fn default_damping() -> f64 {
    0.2
}
fn default_gamma() -> SurfaceTension {
    SurfaceTension(0.0728)
}
fn default_model() -> bridge::Model {
    bridge::Model::YoungLaplace
}
fn default_unbalanced() -> f64 {
    1e-3
}
fn default_stress_tolerance() -> f64 {
    0.01
}
fn default_max_steps() -> usize {
    20_000
}
fn default_stationary_window() -> u64 {
    50
}
fn default_stationary_tolerance() -> f64 {
    1e-3
}
fn default_prepare_steps() -> usize {
    100_000
}
fn yes() -> bool {
    true
}

impl Default for MaterialCfg {
    fn default() -> Self {
        MaterialCfg {
            density: default_density(),
            young: default_young(),
            stiffness_ratio: default_stiffness_ratio(),
            friction: default_friction(),
            damping: default_damping(),
            surface_tension: default_gamma(),
            contact_angle: None,
        }
    }
}

impl Default for BridgeCfg {
    fn default() -> Self {
        BridgeCfg {
            model: default_model(),
            fusion: Default::default(),
        }
    }
}

impl Default for EquilibriumCfg {
    fn default() -> Self {
        EquilibriumCfg {
            unbalanced_force: default_unbalanced(),
            stress_tolerance: default_stress_tolerance(),
            max_steps: default_max_steps(),
            stationary_window: default_stationary_window(),
            stationary_tolerance: default_stationary_tolerance(),
            prepare_max_steps: default_prepare_steps(),
        }
    }
}

impl Default for OutputCfg {
    fn default() -> Self {
        OutputCfg {
            vtk: true,
            plots: true,
            threads: 0,
        }
    }
}

/// Largest dimensionless suction u* = Su·R2/γ the bridge tables cover.
pub const MAX_SUCTION_STAR: f64 = 1e4;

impl MaterialCfg {
    /// Contact angle in radians (0 when not given).
    pub fn theta(&self) -> f64 {
        self.contact_angle.map_or(0.0, |a| a.0)
    }
}

impl PathCfg {
    /// The suctions of the path in the order they are applied (Pa).
    pub fn suctions(&self) -> Vec<f64> {
        let mut base: Vec<f64> = match (&self.suctions, &self.log_range) {
            (Some(list), _) => list.iter().map(|p| p.0).collect(),
            (None, Some(r)) => {
                let n = r.points.max(2);
                let (a, b) = (r.from.0.ln(), r.to.0.ln());
                (0..n)
                    .map(|k| (a + (b - a) * k as f64 / (n - 1) as f64).exp())
                    .collect()
            }
            (None, None) => Vec::new(),
        };
        base.sort_by(f64::total_cmp);
        base.dedup();
        match self.direction {
            Direction::Drying => base,
            Direction::Wetting => base.into_iter().rev().collect(),
            Direction::DryingWetting => {
                let back: Vec<f64> = base.iter().rev().skip(1).copied().collect();
                base.extend(back);
                base
            }
        }
    }
}

impl Config {
    /// Read and validate a configuration file.
    pub fn load(path: &Path) -> Result<Config> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| input_error!("cannot read {}: {e}", path.display()))?;
        Self::parse(&text, &path.display().to_string())
    }

    /// Parse and validate configuration text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Config> {
        let config: Config = toml::from_str(text).map_err(|e| input_error!("{origin}: {e}"))?;
        config
            .validate()
            .map_err(|e| input_error!("{origin}: {e}"))?;
        Ok(config)
    }

    /// Check values a parser cannot: ranges, exclusive choices, the tables' domain.
    pub fn validate(&self) -> std::result::Result<(), String> {
        let s = &self.sample;
        let sources = [
            s.particles.is_some() || s.psd.is_some(),
            s.lattice.is_some(),
            s.packing.is_some(),
        ];
        if sources.iter().filter(|&&b| b).count() != 1 {
            return Err(
                "[sample] needs exactly one of: `particles` with `psd`, `lattice`, or `packing`"
                    .into(),
            );
        }
        if s.particles.is_some() != s.psd.is_some() {
            return Err("[sample] a random packing needs both `particles` and `psd`".into());
        }
        if s.particles == Some(0) {
            return Err("sample.particles = 0: expected at least 1 sphere".into());
        }
        if !(s.net_stress.0.is_finite() && s.net_stress.0 >= 0.0) {
            return Err(format!(
                "sample.net_stress = {} Pa: expected a pressure ≥ 0",
                s.net_stress.0
            ));
        }
        if let Some(psd) = &s.psd {
            psd.validate()?;
        }
        if let Some(l) = &s.lattice {
            if !(l.radius.0 > 0.0 && l.radius.0.is_finite()) {
                return Err(format!(
                    "sample.lattice.radius = {} m: expected a length > 0",
                    l.radius.0
                ));
            }
            if l.cells < 2 {
                return Err(format!(
                    "sample.lattice.cells = {}: expected at least 2",
                    l.cells
                ));
            }
        }
        let m = &self.material;
        let positive = [
            ("material.density", m.density),
            ("material.young", m.young.0),
            ("material.stiffness_ratio", m.stiffness_ratio),
            ("material.surface_tension", m.surface_tension.0),
        ];
        for (key, v) in positive {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("{key} = {v}: expected a positive value"));
            }
        }
        if !(0.0..1.0).contains(&m.damping) {
            return Err(format!(
                "material.damping = {}: expected a value in [0, 1)",
                m.damping
            ));
        }
        if !(0.0..90f64.to_radians()).contains(&m.friction.0) {
            return Err(format!(
                "material.friction = {}°: expected [0°, 90°)",
                m.friction.0.to_degrees()
            ));
        }
        if !(0.0..80f64.to_radians()).contains(&m.theta()) {
            return Err(format!(
                "material.contact_angle = {}°: expected [0°, 80°)",
                m.theta().to_degrees()
            ));
        }
        let p = &self.path;
        match (&p.suctions, &p.log_range) {
            (Some(_), Some(_)) => {
                return Err("[path] give either `suctions` or `log_range`, not both".into());
            }
            (None, None) => return Err("[path] needs `suctions` (a list) or `log_range`".into()),
            (Some(list), None) => {
                if list.is_empty() {
                    return Err("path.suctions is empty: expected at least one suction".into());
                }
                if let Some((k, v)) = list
                    .iter()
                    .enumerate()
                    .find(|(_, v)| !(v.0 >= 0.0 && v.0.is_finite()))
                {
                    return Err(format!(
                        "path.suctions[{k}] = {} kPa: suction Su = u_a − u_w must be ≥ 0",
                        v.0 / 1e3
                    ));
                }
            }
            (None, Some(r)) => {
                if !(r.from.0 > 0.0 && r.to.0 > r.from.0 && r.to.0.is_finite()) {
                    return Err(format!(
                        "path.log_range from {} kPa to {} kPa: expected 0 < from < to",
                        r.from.0 / 1e3,
                        r.to.0 / 1e3
                    ));
                }
                if r.points < 2 {
                    return Err(format!(
                        "path.log_range.points = {}: expected at least 2",
                        r.points
                    ));
                }
            }
        }
        if let Some(ms) = p.m_sat
            && !(ms >= 0.0 && ms.is_finite())
        {
            return Err(format!("path.m_sat = {ms}: expected a value ≥ 0"));
        }
        let su_max = p.suctions().into_iter().fold(0.0, f64::max);
        let r_max = self.largest_radius();
        let u_star = su_max * r_max / m.surface_tension.0;
        if u_star > MAX_SUCTION_STAR {
            return Err(format!(
                "path: suction {} kPa gives u* = Su·R/γ = {u_star:.3e} for the largest sphere, above the tables' range u* ≤ {MAX_SUCTION_STAR:e}",
                su_max / 1e3
            ));
        }
        let e = &self.equilibrium;
        if !(e.unbalanced_force > 0.0 && e.stress_tolerance > 0.0 && e.stationary_tolerance > 0.0)
            || e.max_steps == 0
        {
            return Err("[equilibrium] tolerances and max_steps must be positive".into());
        }
        Ok(())
    }

    /// Largest sphere radius the sample can hold (m); for a packing file, 0 until loaded.
    pub fn largest_radius(&self) -> f64 {
        let s = &self.sample;
        if let Some(l) = &s.lattice {
            return l.radius.0;
        }
        match &s.psd {
            Some(PsdCfg::Uniform { d_max, .. }) | Some(PsdCfg::Beta { d_max, .. }) => d_max.0 / 2.0,
            Some(PsdCfg::Lognormal {
                d50, sigma, d_max, ..
            }) => d_max.map_or(d50.0 * (4.0 * sigma).exp(), |d| d.0) / 2.0,
            Some(PsdCfg::Sieve { diameters, .. }) => {
                diameters.iter().map(|d| d.0).fold(0.0, f64::max) / 2.0
            }
            None => 0.0,
        }
    }
}

impl PsdCfg {
    fn validate(&self) -> std::result::Result<(), String> {
        let pos = |key: &str, v: f64| {
            if v > 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(format!("sample.psd.{key} = {v}: expected a positive value"))
            }
        };
        match self {
            PsdCfg::Uniform { d_min, d_max } | PsdCfg::Beta { d_min, d_max, .. } => {
                pos("d_min", d_min.0)?;
                pos("d_max", d_max.0)?;
                if d_max.0 < d_min.0 {
                    return Err(format!(
                        "sample.psd: d_max = {} mm is below d_min = {} mm",
                        d_max.0 * 1e3,
                        d_min.0 * 1e3
                    ));
                }
                if let PsdCfg::Beta { a, b, .. } = self {
                    pos("a", *a)?;
                    pos("b", *b)?;
                }
                Ok(())
            }
            PsdCfg::Lognormal { d50, sigma, .. } => {
                pos("d50", d50.0)?;
                pos("sigma", *sigma)
            }
            PsdCfg::Sieve {
                diameters,
                passing_percent,
            } => {
                if diameters.len() < 2 || diameters.len() != passing_percent.len() {
                    return Err("sample.psd: a sieve curve needs ≥ 2 diameters and as many passing_percent values".into());
                }
                for w in diameters.windows(2).zip(passing_percent.windows(2)) {
                    if w.0[1].0 <= w.0[0].0 || w.1[1] < w.1[0] {
                        return Err("sample.psd: sieve diameters must increase and passing_percent must not decrease".into());
                    }
                }
                Ok(())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const QUICK: &str = r#"
        [sample]
        particles = 100
        psd = { kind = "uniform", d_min = "0.09mm", d_max = "0.11 mm" }
        net_stress = "50kPa"
        [path]
        log_range = { from = "1kPa", to = "100kPa", points = 3 }
    "#;

    #[test]
    fn parses_units_and_defaults() {
        let c = Config::parse(QUICK, "quick.toml").unwrap();
        assert_eq!(c.sample.particles, Some(100));
        assert!((c.sample.net_stress.0 - 5e4).abs() < 1e-9);
        assert!((c.material.young.0 - 50e6).abs() < 1e-6);
        let su = c.path.suctions();
        assert_eq!(su.len(), 3);
        assert!((su[1] - 1e4).abs() < 1e-6, "{su:?}");
    }

    #[test]
    fn path_directions() {
        let mut p = Config::parse(QUICK, "q").unwrap().path;
        p.direction = Direction::Wetting;
        assert!(p.suctions()[0] > p.suctions()[2]);
        p.direction = Direction::DryingWetting;
        let s = p.suctions();
        assert_eq!(s.len(), 5);
        assert!((s[0] - s[4]).abs() < 1e-9 && s[2] > s[1]);
    }

    fn err(text: &str) -> String {
        Config::parse(text, "bad.toml").unwrap_err().to_string()
    }

    #[test]
    fn bad_inputs_name_the_key() {
        let unknown = err(&QUICK.replace("net_stress", "net_strss"));
        assert!(
            unknown.contains("bad.toml")
                && unknown.contains("net_strss")
                && unknown.contains("line"),
            "{unknown}"
        );
        let unit = err(&QUICK.replace("\"50kPa\"", "\"50 parsec\""));
        assert!(
            unit.contains("50 parsec") && unit.contains("line"),
            "{unit}"
        );
        let negative = err(&QUICK.replace(
            "log_range = { from = \"1kPa\", to = \"100kPa\", points = 3 }",
            "suctions = [\"1kPa\", \"-5kPa\"]",
        ));
        assert!(
            negative.contains("path.suctions[1]") && negative.contains("≥ 0"),
            "{negative}"
        );
        let empty = err(&QUICK.replace(
            "log_range = { from = \"1kPa\", to = \"100kPa\", points = 3 }",
            "suctions = []",
        ));
        assert!(empty.contains("empty"), "{empty}");
        let huge = err(&QUICK.replace("100kPa", "1000GPa"));
        assert!(huge.contains("tables' range"), "{huge}");
    }

    #[test]
    fn every_example_parses() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
        let mut n = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                Config::load(&path).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
                n += 1;
            }
        }
        assert!(n >= 5, "only {n} examples");
    }
}
