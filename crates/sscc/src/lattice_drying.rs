//! The lattice verification of the paper's Figs. 2–3 (docs/physics.md §10.6): a
//! periodic simple-cubic or fcc lattice of touching spheres dried along a list of
//! suctions on frozen geometry.

use anyhow::Result;
use dem::capillary::fusion::FusionRule;

use crate::config::{
    BridgeCfg, Config, Direction, EquilibriumCfg, Formation, LatticeCfg, LatticeKind, MaterialCfg,
    OutputCfg, PathCfg, PathControl, SampleCfg, WaterCfg,
};
use crate::input_error;
use crate::units::serde_units::{Angle, Length, Pressure, SurfaceTension};

/// A lattice study, in SI units and radians.
#[derive(Debug, Clone, PartialEq)]
pub struct LatticeStudy {
    /// Simple cubic or fcc.
    pub kind: LatticeKind,
    /// Sphere radius (m).
    pub radius: f64,
    /// Suctions (Pa).
    pub suctions: Vec<f64>,
    /// Bridge model.
    pub model: bridge::Model,
    /// Force reduction by fusion.
    pub fusion: FusionRule,
    /// Unit cells per side of the periodic lattice.
    pub cells: usize,
    /// Surface tension γ (N/m).
    pub surface_tension: f64,
    /// Contact angle θ (rad).
    pub contact_angle: f64,
}

impl LatticeStudy {
    /// The equivalent experiment: the lattice, the suctions as a drying path on frozen
    /// geometry (the default saturated reference of Eq. 1), validated.
    pub fn config(&self) -> Result<Config> {
        let cfg = Config {
            name: Some(format!(
                "{:?} lattice, R = {} mm",
                self.kind,
                self.radius * 1e3
            )),
            sample: SampleCfg {
                particles: None,
                psd: None,
                lattice: Some(LatticeCfg {
                    kind: self.kind,
                    radius: Length(self.radius),
                    cells: self.cells,
                }),
                packing: None,
                net_stress: Pressure(0.0),
                compaction_friction: Angle(0.0),
                seed: 0,
            },
            material: MaterialCfg {
                surface_tension: SurfaceTension(self.surface_tension),
                contact_angle: Some(Angle(self.contact_angle)),
                ..MaterialCfg::default()
            },
            bridge: BridgeCfg {
                model: self.model,
                fusion: self.fusion,
                formation: Formation::Contacts,
            },
            water: WaterCfg::default(),
            path: PathCfg {
                suctions: Some(self.suctions.iter().copied().map(Pressure).collect()),
                log_range: None,
                direction: Direction::Drying,
                control: PathControl::Frozen,
                m_sat: None,
            },
            equilibrium: EquilibriumCfg::default(),
            output: OutputCfg::default(),
            triaxial: None,
        };
        cfg.validate().map_err(|e| input_error!("{e}"))?;
        Ok(cfg)
    }
}
