//! The simulation: state, cell, pair list and the step pipeline with its stages.

use std::time::Instant;

use glam::DVec3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::capillary::{BridgeRecord, Capillary, CapillarySettings};
use crate::cell::Cell;
use crate::contact::{self, ContactLaw, PairBuffers};
use crate::integrator::{self, StepInput};
use crate::material::Material;
use crate::neighbours::{Neighbours, Pairs};
use crate::packing_io::Packing;
use crate::servo::{self, Control, ServoParams};
use crate::state::State;
use crate::stress::{PairSums, StressReport};
use crate::timers::{Stage, Timers};

/// Numerical parameters of a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SimParams {
    /// Time step as a fraction of the critical step min_i √(m_i / (2E·r_i)).
    pub dt_safety: f64,
    /// Scale masses so every sphere has the largest sphere's critical step.
    pub density_scaling: bool,
    /// Verlet skin as a fraction of the mean radius.
    pub skin_factor: f64,
    /// Extra interaction range beyond contact (m), e.g. the largest rupture gap.
    pub interaction_range: f64,
    /// Stress servo gains.
    pub servo: ServoParams,
    /// Steps between recounts of the bridges' fusion numbers (they are also recounted
    /// whenever a bridge forms, and by `update_interactions`).
    pub fusion_interval: u64,
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            dt_safety: 0.3,
            density_scaling: false,
            skin_factor: 0.1,
            interaction_range: 0.0,
            servo: ServoParams::default(),
            fusion_interval: 50,
        }
    }
}

/// Why a simulation cannot be set up.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// The packing has no sphere.
    #[error("the packing has no spheres")]
    NoSpheres,
    /// The packing has no periodic cell (no `##PERIODIC::` line).
    #[error("the packing has no periodic cell (expected a first line `##PERIODIC:: Lx Ly Lz`)")]
    NotPeriodic,
    /// A radius or position is not positive and finite.
    #[error("sphere {index}: radius {radius} must be positive and finite, position finite")]
    BadSphere {
        /// Index of the sphere.
        index: usize,
        /// Its radius.
        radius: f64,
    },
    /// The cell is smaller than the largest sphere's diameter.
    #[error("cell {size:?} m is smaller than the largest diameter {diameter} m")]
    CellTooSmall {
        /// Cell size.
        size: [f64; 3],
        /// Largest diameter.
        diameter: f64,
    },
    /// A material constant is out of range.
    #[error("invalid material: {0}")]
    BadMaterial(String),
}

/// When a state counts as equilibrium.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Equilibrium {
    /// Largest unbalanced-force ratio.
    pub unbalanced: f64,
    /// Relative tolerance on each controlled normal stress.
    pub stress_relative: f64,
    /// Absolute tolerance on each controlled normal stress (Pa), for targets near 0.
    pub stress_absolute: f64,
    /// Steps between checks (and progress reports).
    pub check_interval: u64,
    /// Checks over which a stationary state is recognised (0: off). With capillary
    /// forces whose fusion numbers keep flipping, the unbalanced force can stay above
    /// its tolerance while the macroscopic state no longer changes.
    pub stationary_window: u64,
    /// Largest relative spread of the suction stress (scaled by |σ_s| + |net mean
    /// stress|) and of the porosity over the window for a stationary state.
    pub stationary_tolerance: f64,
}

impl Default for Equilibrium {
    fn default() -> Self {
        Equilibrium {
            unbalanced: 1e-3,
            stress_relative: 1e-2,
            stress_absolute: 1.0,
            check_interval: 100,
            stationary_window: 0,
            stationary_tolerance: 1e-3,
        }
    }
}

/// Progress of [`Simulation::run_to_equilibrium`], reported at each check.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Progress {
    /// Steps done in this run.
    pub steps: u64,
    /// Step cap of this run.
    pub max_steps: u64,
    /// Unbalanced-force ratio.
    pub unbalanced: f64,
    /// Mean net stress (Pa).
    pub mean_stress: f64,
    /// Porosity.
    pub porosity: f64,
}

/// Outcome of [`Simulation::run_to_equilibrium`]; `converged` is false when the step
/// cap was reached first.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EquilibriumReport {
    /// Whether the unbalanced-force criterion was met (with the stress on target).
    pub converged: bool,
    /// Whether the run stopped on a stationary state instead (see
    /// [`Equilibrium::stationary_window`]); false when `converged`.
    pub stationary: bool,
    /// Steps run.
    pub steps: u64,
    /// Final unbalanced-force ratio.
    pub unbalanced: f64,
    /// Final stresses.
    pub stress: StressReport,
}

/// One touching pair, for outputs and tests.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContactRecord {
    /// First sphere.
    pub i: u32,
    /// Second sphere.
    pub j: u32,
    /// Unit normal from i to j.
    pub normal: DVec3,
    /// Overlap r_i + r_j − |l| (m).
    pub overlap: f64,
    /// Contact force on j (N).
    pub force: DVec3,
}

/// A DEM simulation of spheres in a periodic cell.
#[derive(Debug, Clone)]
pub struct Simulation {
    state: State,
    cell: Cell,
    material: Material,
    law: ContactLaw,
    params: SimParams,
    clump: Option<Vec<i64>>,
    pairs: Pairs,
    buf: PairBuffers,
    neighbours: Neighbours,
    dt: f64,
    control: Control,
    timers: Timers,
    contact_sums: PairSums,
    capillary_sums: PairSums,
    stress: StressReport,
    steps: u64,
    capillary: Option<Capillary>,
}

fn check_material(m: &Material) -> Result<(), SimError> {
    let positive = [("density", m.density), ("young", m.young)];
    for (name, v) in positive {
        if !(v > 0.0 && v.is_finite()) {
            return Err(SimError::BadMaterial(format!(
                "{name} = {v} must be positive"
            )));
        }
    }
    if !(m.stiffness_ratio >= 0.0 && m.stiffness_ratio.is_finite()) {
        return Err(SimError::BadMaterial(format!(
            "stiffness ratio {} must be ≥ 0",
            m.stiffness_ratio
        )));
    }
    if !(0.0..90.0).contains(&m.friction_deg) {
        return Err(SimError::BadMaterial(format!(
            "friction angle {}° must be in [0, 90)",
            m.friction_deg
        )));
    }
    if !(0.0..1.0).contains(&m.damping) {
        return Err(SimError::BadMaterial(format!(
            "damping {} must be in [0, 1)",
            m.damping
        )));
    }
    Ok(())
}

impl Simulation {
    /// A simulation at rest on a periodic packing, with a fixed cell.
    pub fn new(packing: Packing, material: Material, params: SimParams) -> Result<Self, SimError> {
        if packing.radii.is_empty() {
            return Err(SimError::NoSpheres);
        }
        if !packing.is_periodic() {
            return Err(SimError::NotPeriodic);
        }
        check_material(&material)?;
        for (index, (&radius, x)) in packing.radii.iter().zip(&packing.positions).enumerate() {
            if !(radius > 0.0 && radius.is_finite() && x.is_finite()) {
                return Err(SimError::BadSphere { index, radius });
            }
        }
        let r_max = packing.radii.iter().copied().fold(0.0, f64::max);
        if packing.cell.min_element() < 2.0 * r_max {
            return Err(SimError::CellTooSmall {
                size: packing.cell.to_array(),
                diameter: 2.0 * r_max,
            });
        }
        let r_mean = packing.radii.iter().sum::<f64>() / packing.radii.len() as f64;
        let state = State::new(
            &packing.positions,
            &packing.radii,
            material.density,
            params.density_scaling,
        );
        let mut sim = Simulation {
            state,
            cell: Cell::new(packing.cell),
            material,
            law: ContactLaw::new(&material),
            params,
            clump: packing.clump,
            pairs: Pairs::default(),
            buf: PairBuffers::default(),
            neighbours: Neighbours::new(
                params.skin_factor * r_mean,
                params.interaction_range,
                r_max,
            ),
            dt: 0.0,
            control: Control::FixedCell,
            timers: Timers::default(),
            contact_sums: PairSums::default(),
            capillary_sums: PairSums::default(),
            stress: StressReport::default(),
            steps: 0,
            capillary: None,
        };
        sim.dt = sim.critical_time_step() * params.dt_safety;
        Ok(sim)
    }

    /// Critical time step min_i √(m_i / (2E·r_i)) (2E·r_i bounds k_n of any pair of i).
    pub fn critical_time_step(&self) -> f64 {
        self.state
            .mass
            .iter()
            .zip(&self.state.radius)
            .map(|(m, r)| (m / (2.0 * self.material.young * r)).sqrt())
            .fold(f64::INFINITY, f64::min)
    }

    /// One step: neighbours → geometry → contact → capillary → cell → integration.
    pub fn step(&mut self) {
        let recount = self
            .steps
            .is_multiple_of(self.params.fusion_interval.max(1));
        let t = self.interactions(self.dt, recount);
        let diag = self.stress.net_diagonal();
        let stiffness = self.contact_sums.stiffness / self.cell.volume();
        self.cell.strain_rate =
            servo::strain_rate(&self.control, diag, stiffness, self.dt, &self.params.servo);
        let t = self.timers.lap(Stage::Cell, t);
        let (reference, reference_size) = self.neighbours.reference();
        let input = StepInput {
            dt: self.dt,
            damping: self.material.damping,
            adjacency: self.neighbours.adjacency(),
            pair_load: &self.buf.load,
            reference,
            reference_size,
        };
        let max2 = integrator::step(&mut self.state, &mut self.cell, &input);
        self.neighbours.set_max_displacement2(max2);
        self.timers.lap(Stage::Integration, t);
        self.timers.steps += 1;
        self.steps += 1;
    }

    /// Run `n` steps.
    pub fn run(&mut self, n: u64) {
        for _ in 0..n {
            self.step();
        }
    }

    /// Neighbours, geometry, contact and capillary forces and the stress tensors, with
    /// the tangential springs advanced over `dt` and fusion numbers recounted when
    /// asked; returns the time stamp after them.
    fn interactions(&mut self, dt: f64, recount_fusion: bool) -> Instant {
        let t = Instant::now();
        if self.neighbours.needs_rebuild(&self.cell) {
            let origin = self
                .neighbours
                .rebuild(&mut self.state, &self.cell, &mut self.pairs);
            self.buf.resize(self.pairs.len());
            if let Some(cap) = &mut self.capillary {
                cap.remap(&origin);
            }
        }
        let t = self.timers.lap(Stage::Neighbours, t);
        contact::geometry(&self.pairs, &self.state.pos, &self.cell, &mut self.buf);
        let t = self.timers.lap(Stage::Geometry, t);
        self.contact_sums = contact::forces(
            &self.law,
            &self.state,
            &self.cell,
            dt,
            &mut self.pairs,
            &mut self.buf,
        );
        let t = self.timers.lap(Stage::Contact, t);
        self.capillary_sums = match &mut self.capillary {
            Some(cap) => cap.stage(&self.state, &mut self.pairs, &mut self.buf, recount_fusion),
            None => PairSums::default(),
        };
        let t = self.timers.lap(Stage::Capillary, t);
        self.stress =
            StressReport::new(&self.contact_sums, &self.capillary_sums, self.cell.volume());
        t
    }

    /// Recompute neighbours, geometry, contact and capillary forces and stresses
    /// without moving anything or advancing tangential springs (frozen geometry).
    pub fn update_interactions(&mut self) {
        self.interactions(0.0, true);
    }

    /// Run under `control` until [`Equilibrium`] holds (checked every
    /// `check_interval` steps) or `max_steps` have run; `on_progress` is called at
    /// each check. The control stays set afterwards.
    pub fn run_to_equilibrium(
        &mut self,
        control: &Control,
        eq: &Equilibrium,
        max_steps: u64,
        mut on_progress: impl FnMut(&Progress),
    ) -> EquilibriumReport {
        self.control = *control;
        let interval = eq.check_interval.max(1);
        let mut steps = 0;
        let mut converged = false;
        let mut stationary = false;
        let window = eq.stationary_window as usize;
        let mut history: std::collections::VecDeque<(f64, f64)> = std::collections::VecDeque::new();
        while steps < max_steps {
            let n = interval.min(max_steps - steps);
            self.run(n);
            steps += n;
            let unbalanced = self.unbalanced_force_ratio();
            on_progress(&Progress {
                steps,
                max_steps,
                unbalanced,
                mean_stress: self.stress.mean_net(),
                porosity: self.porosity(),
            });
            let on_target = self.stress_within(eq);
            if unbalanced <= eq.unbalanced && on_target {
                converged = true;
                break;
            }
            if window > 0 {
                history.push_back((self.stress.suction_stress(), self.porosity()));
                if history.len() > window {
                    history.pop_front();
                }
                if on_target && history.len() == window && self.is_stationary(&history, eq) {
                    stationary = true;
                    break;
                }
            }
        }
        EquilibriumReport {
            converged,
            stationary,
            steps,
            unbalanced: self.unbalanced_force_ratio(),
            stress: self.stress,
        }
    }

    /// Whether the suction stress and porosity of the last checks spread by less than
    /// the stationary tolerance.
    fn is_stationary(
        &self,
        history: &std::collections::VecDeque<(f64, f64)>,
        eq: &Equilibrium,
    ) -> bool {
        let spread = |f: fn(&(f64, f64)) -> f64| {
            let (lo, hi) = history
                .iter()
                .map(f)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                });
            hi - lo
        };
        let (sigma_s, porosity) = history[history.len() - 1];
        let scale = sigma_s.abs() + self.stress.mean_net().abs();
        spread(|h| h.0) <= eq.stationary_tolerance * scale
            && spread(|h| h.1) <= eq.stationary_tolerance * porosity
    }

    /// Whether each controlled normal stress is within tolerance of its target.
    fn stress_within(&self, eq: &Equilibrium) -> bool {
        let Some(target) = self.control.target() else {
            return true;
        };
        let diag = self.stress.net_diagonal();
        (0..3).all(|k| {
            let tol = (eq.stress_relative * target[k].abs()).max(eq.stress_absolute);
            (diag[k] - target[k]).abs() <= tol
        })
    }

    /// Set the cell control used by [`Simulation::step`].
    pub fn set_control(&mut self, control: Control) {
        self.control = control;
    }

    /// The current cell control.
    pub fn control(&self) -> Control {
        self.control
    }

    /// Stress tensors of the last evaluated interactions.
    pub fn stress(&self) -> StressReport {
        self.stress
    }

    /// Unbalanced-force ratio: mean resultant force on spheres over mean interaction
    /// force (pairs carrying contact or capillary force); infinite when none does.
    pub fn unbalanced_force_ratio(&self) -> f64 {
        let n = self.state.len() as f64;
        let resultant = self.state.force.iter().map(|f| f.length()).sum::<f64>() / n;
        let (count, total) = self
            .buf
            .load
            .iter()
            .map(|l| l.force)
            .filter(|f| *f != DVec3::ZERO)
            .fold((0usize, 0.0), |(c, t), f| (c + 1, t + f.length()));
        if count == 0 || total == 0.0 {
            return f64::INFINITY;
        }
        resultant / (total / count as f64)
    }

    /// Touching pairs of the last evaluated interactions.
    pub fn contacts(&self) -> Vec<ContactRecord> {
        (0..self.pairs.len())
            .filter_map(|p| {
                let (i, j) = (self.pairs.i[p], self.pairs.j[p]);
                let (ri, rj) = (self.state.radius[i as usize], self.state.radius[j as usize]);
                let d = self.buf.dist[p];
                contact::touching(ri, rj, d).then(|| ContactRecord {
                    i,
                    j,
                    normal: self.buf.normal[p],
                    overlap: ri + rj - d,
                    force: self.buf.load[p].force,
                })
            })
            .collect()
    }

    /// Coordination number 2·(touching pairs)/(spheres).
    pub fn coordination_number(&self) -> f64 {
        2.0 * self.contact_sums.count as f64 / self.state.len() as f64
    }

    /// Cell volume (m³).
    pub fn cell_volume(&self) -> f64 {
        self.cell.volume()
    }

    /// Solid volume Σ 4/3 π r³ (m³).
    pub fn solid_volume(&self) -> f64 {
        self.state.solid_volume()
    }

    /// Void volume: cell volume − solid volume (m³).
    pub fn void_volume(&self) -> f64 {
        self.cell_volume() - self.solid_volume()
    }

    /// Porosity: void volume / cell volume.
    pub fn porosity(&self) -> f64 {
        self.void_volume() / self.cell_volume()
    }

    /// The periodic cell.
    pub fn cell(&self) -> &Cell {
        &self.cell
    }

    /// Sphere centres (m); they may lie slightly outside the cell between rebuilds.
    pub fn positions(&self) -> &[DVec3] {
        &self.state.pos
    }

    /// Sphere radii (m).
    pub fn radii(&self) -> &[f64] {
        &self.state.radius
    }

    /// The full per-sphere state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Number of spheres.
    pub fn len(&self) -> usize {
        self.state.len()
    }

    /// True when there is no sphere (never, for a constructed simulation).
    pub fn is_empty(&self) -> bool {
        self.state.is_empty()
    }

    /// Set a sphere's translational velocity (m/s, fluctuation about the cell field).
    pub fn set_velocity(&mut self, i: usize, v: DVec3) {
        self.state.vel[i] = v;
    }

    /// Fix a sphere (it keeps its velocity and ignores forces) or free it.
    pub fn set_fixed(&mut self, i: usize, fixed: bool) {
        self.state.set_fixed(i, fixed);
    }

    /// Current packing, centres wrapped into the cell.
    pub fn packing(&self) -> Packing {
        Packing {
            positions: self
                .state
                .pos
                .iter()
                .map(|&x| self.cell.wrap(x).0)
                .collect(),
            radii: self.state.radius.clone(),
            cell: self.cell.size,
            clump: self.clump.clone(),
        }
    }

    /// The material.
    pub fn material(&self) -> &Material {
        &self.material
    }

    /// Change the material (e.g. the friction after compaction); the time step is
    /// recomputed when the stiffness or density changes.
    pub fn set_material(&mut self, material: Material) -> Result<(), SimError> {
        check_material(&material)?;
        if material.density != self.material.density {
            let pos = std::mem::take(&mut self.state.pos);
            let mut state = State::new(
                &pos,
                &self.state.radius,
                material.density,
                self.params.density_scaling,
            );
            state.vel = std::mem::take(&mut self.state.vel);
            state.angvel = std::mem::take(&mut self.state.angvel);
            self.state = state;
        }
        self.material = material;
        self.law = ContactLaw::new(&material);
        self.dt = self.critical_time_step() * self.params.dt_safety;
        Ok(())
    }

    /// The simulation parameters.
    pub fn params(&self) -> &SimParams {
        &self.params
    }

    /// Time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Steps run since construction.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Per-stage timers.
    pub fn timers(&self) -> &Timers {
        &self.timers
    }

    /// Zero the per-stage timers.
    pub fn reset_timers(&mut self) {
        self.timers.reset();
    }

    /// Number of listed pairs (within cutoff, not only touching).
    pub fn pair_count(&self) -> usize {
        self.pairs.len()
    }

    /// Neighbour-list builds so far.
    pub fn rebuilds(&self) -> u64 {
        self.neighbours.rebuilds()
    }

    /// Extra interaction range beyond contact (m).
    pub fn interaction_range(&self) -> f64 {
        self.neighbours.range()
    }

    /// Set the extra interaction range (m), e.g. the largest rupture gap of the
    /// capillary stage; the pair list is rebuilt at the next step.
    pub fn set_interaction_range(&mut self, range: f64) {
        self.neighbours.set_range(range.max(0.0));
    }

    /// Switch the capillary interaction on (or update its settings, keeping the bridges)
    /// or off (all bridges removed). The interaction range is set to cover the largest
    /// rupture gap at the current suction.
    pub fn set_capillary(&mut self, settings: Option<CapillarySettings>) {
        match settings {
            Some(s) => {
                match &mut self.capillary {
                    Some(cap) => cap.set_settings(s),
                    None => self.capillary = Some(Capillary::new(s)),
                }
                self.update_capillary_range();
            }
            None => {
                self.capillary = None;
                self.pairs.bridge.fill(false);
                self.set_interaction_range(0.0);
            }
        }
    }

    /// The capillary settings, when the interaction is on.
    pub fn capillary(&self) -> Option<&CapillarySettings> {
        self.capillary.as_ref().map(Capillary::settings)
    }

    /// Set the suction (Pa, clamped to ≥ 0); bridges beyond the new rupture gaps break
    /// at the next evaluation. No effect while the capillary interaction is off.
    pub fn set_suction(&mut self, suction: f64) {
        if let Some(cap) = &mut self.capillary {
            cap.set_suction(suction.max(0.0));
            self.update_capillary_range();
        }
    }

    /// Whether bridges form at every pair within its rupture gap (true for the first
    /// state of a drying path) or only at contact.
    pub fn set_form_within_rupture(&mut self, on: bool) {
        if let Some(cap) = &mut self.capillary {
            cap.set_form_within_rupture(on);
        }
    }

    /// The liquid bridges of the last evaluated interactions.
    pub fn bridges(&self) -> Vec<BridgeRecord> {
        self.capillary.as_ref().map_or_else(Vec::new, |cap| {
            cap.records(&self.state, &self.pairs, &self.buf)
        })
    }

    fn update_capillary_range(&mut self) {
        if let Some(cap) = &self.capillary {
            let r = &self.state.radius;
            let r_min = r.iter().copied().fold(f64::INFINITY, f64::min);
            let r_max = r.iter().copied().fold(0.0, f64::max);
            let range = cap.interaction_range(r_min, r_max);
            self.set_interaction_range(range);
        }
    }
}
