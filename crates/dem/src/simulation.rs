//! The simulation: state, cell, pair list and the step pipeline with its stages; its
//! accessors and settings are in `simulation/access.rs`, what a sample shared over
//! ranks adds in `simulation/shared.rs`.

mod access;
mod shared;

use std::time::Instant;

use glam::DVec3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::capillary::{
    BridgeRecord, Capillary, CapillarySettings, CarryFusion, ChunkStage, SharedCount,
};
use crate::cell::Cell;
use crate::contact::{self, ContactLaw, Dry, Geometry, PairBuffers, Slots};
use crate::dist;
use crate::integrator::{self, StepInput};
use crate::material::Material;
use crate::neighbours::{Neighbours, Pairs, SharedSearch};
use crate::order;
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
    /// by `update_interactions`, and a new bridge's and its neighbours' when it forms).
    pub fusion_interval: u64,
    /// Neighbour-list builds between spatial (Morton) re-sorts of the spheres, the
    /// first build included (0: keep the input order); outputs keep the input ids.
    pub sort_interval: u64,
    /// With bridges forming at contact only, list unbridged pairs only within
    /// contact + skin (the same forces with fewer listed pairs; `false` lists every
    /// pair within the rupture gap, for checks; `neighbours` module documentation).
    #[serde(default = "yes")]
    pub trim_unbridged: bool,
}

/// The default of [`SimParams::trim_unbridged`] for checkpoints written before it.
fn yes() -> bool {
    true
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
            sort_interval: 10,
            trim_unbridged: true,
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
    /// A suction was set on a simulation without a capillary interaction.
    #[error(
        "the simulation is dry: switch the capillary interaction on (set_capillary) before setting a suction"
    )]
    Dry,
    /// A material constant is out of range.
    #[error("invalid material: {0}")]
    BadMaterial(String),
}

/// A DEM simulation of spheres in a periodic cell.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub(crate) state: State,
    pub(crate) cell: Cell,
    pub(crate) material: Material,
    pub(crate) law: ContactLaw,
    pub(crate) params: SimParams,
    pub(crate) clump: Option<Vec<i64>>,
    /// Input id of each sphere (the spheres are stored in spatial order).
    pub(crate) ids: Vec<u32>,
    pub(crate) pairs: Pairs,
    pub(crate) buf: PairBuffers,
    pub(crate) neighbours: Neighbours,
    pub(crate) dt: f64,
    pub(crate) control: Control,
    /// Standing lateral strain increment of a triaxial control (`servo::strain_rate`).
    pub(crate) servo_integral: DVec3,
    pub(crate) timers: Timers,
    pub(crate) contact_sums: PairSums,
    pub(crate) capillary_sums: PairSums,
    pub(crate) stress: StressReport,
    pub(crate) steps: u64,
    pub(crate) capillary: Option<Capillary>,
    /// Which spheres this rank advances in a sample shared over ranks (`dist`).
    pub(crate) owner: Option<dist::Ownership>,
    /// A sample shared over ranks after [`Simulation::advance`]: the other ranks'
    /// spheres and pairs are current here only where this rank reads them, until
    /// [`Simulation::complete`].
    pub(crate) pending: bool,
    /// The unbalanced-force ratio of a shared sample, computed by every rank together
    /// at [`Simulation::complete`] (so that any rank may read it alone).
    pub(crate) unbalanced: f64,
}

pub(crate) fn check_material(m: &Material) -> Result<(), SimError> {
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
    if !(0.0..90f64.to_radians()).contains(&m.friction) {
        return Err(SimError::BadMaterial(format!(
            "friction angle {}° must be in [0, 90)",
            m.friction.to_degrees()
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
        let n = packing.radii.len();
        let state = State::new(
            packing.positions,
            packing.radii,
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
            ids: (0..n as u32).collect(),
            pairs: Pairs::default(),
            buf: PairBuffers::default(),
            neighbours: Neighbours::new(
                params.skin_factor * r_mean,
                params.interaction_range,
                r_max,
            ),
            dt: 0.0,
            control: Control::FixedCell,
            servo_integral: DVec3::ZERO,
            timers: Timers::default(),
            contact_sums: PairSums::default(),
            capillary_sums: PairSums::default(),
            stress: StressReport::default(),
            steps: 0,
            capillary: None,
            owner: None,
            pending: false,
            unbalanced: f64::INFINITY,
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

    /// One step: neighbours → contact (geometry, contact law and bridge forces) →
    /// capillary (fusion counts) → cell → integration.
    pub fn step(&mut self) {
        self.run(1);
    }

    /// Run `n` steps.
    pub fn run(&mut self, n: u64) {
        self.advance(n);
        self.complete();
    }

    /// Run `n` steps; a sample shared over ranks is left with each rank's own spheres
    /// and pairs current and the others' only where its next step reads them: the
    /// stresses, the cell, the bridge flags and [`Simulation::unbalanced_force_ratio`]
    /// are whole, every other per-sphere or per-pair array only after
    /// [`Simulation::complete`] (which [`Simulation::run`] calls). In one process the
    /// same as `run`.
    pub fn advance(&mut self, n: u64) {
        for _ in 0..n {
            self.step_shared();
        }
    }

    /// One step; a sample shared over ranks ends it with each rank's own spheres and
    /// pairs current, and the other ranks' where its next step reads them (the halo).
    fn step_shared(&mut self) {
        let recount = self
            .steps
            .is_multiple_of(self.params.fusion_interval.max(1));
        let t = self.interactions(self.dt, recount);
        let diag = self.stress.net_diagonal();
        let stiffness = self.contact_sums.stiffness / self.cell.volume();
        self.cell.strain_rate = servo::strain_rate(
            &self.control,
            diag,
            stiffness,
            self.dt,
            &self.params.servo,
            &mut self.servo_integral,
        );
        let t = self.timers.lap(Stage::Cell, t);
        let comm = dist::sample_comm();
        let (reference, reference_first, reference_size) = self.neighbours.reference();
        // A sample shared over ranks: each advances its own spheres from the loads it
        // keeps, then all exchange.
        let shared = comm.as_ref().zip(self.owner.as_ref());
        let owned = shared.map(|(c, o)| o.own_spheres(&**c));
        debug_assert_eq!(reference_first, owned.map_or(0, |(first, _)| first));
        let input = StepInput {
            dt: self.dt,
            damping: self.material.damping,
            adjacency: shared.map_or(self.neighbours.adjacency(), |(_, o)| o.adjacency()),
            first: reference_first,
            pair_load: &self.buf.load,
            reference,
            reference_size,
            owned,
        };
        let mut max2 = integrator::step(&mut self.state, &mut self.cell, &input);
        if let (Some(c), Some(o)) = (&comm, &mut self.owner) {
            // The next contact pass reads only the halo.
            let s = &mut self.state;
            let motion = [&mut s.pos[..], &mut s.vel[..], &mut s.angvel[..]];
            max2 = dist::share_halo(&**c, o, motion, max2);
        }
        self.neighbours.set_max_displacement2(max2);
        self.timers.lap(Stage::Integration, t);
        self.timers.steps += 1;
        self.steps += 1;
    }

    /// Neighbours, geometry, contact and capillary forces and the stress tensors, with
    /// the tangential springs advanced over `dt` and fusion numbers recounted when
    /// asked; returns the time stamp after them.
    ///
    /// A sample shared over ranks (`dist`) has every rank search the pairs of its share
    /// of the spheres at a neighbour rebuild (every rank's gathered: the whole list),
    /// evaluate its own chunks of pairs and then exchange what every later stage reads:
    /// the sums, the bridges formed and broken and the loads on each rank's own spheres
    /// every step; in a recount (`recount_fusion`) the normals and distances of the
    /// crossing pairs, each rank's part of every fusion number, then the capillary sums
    /// and the loads (each rank applies its own pairs' bridge forces); in a step that
    /// forms bridges the normals and distances of the crossing bridges near them and
    /// each rank's part of their fusion numbers; every sphere before a
    /// neighbour rebuild (each rank carries its own pairs' springs over, with those of
    /// pairs that change rank, `dist::carry_springs`); the rest at
    /// [`Simulation::complete`]. The
    /// capillary caches never travel: each rank keeps those of its own pairs and fills
    /// any other it reads.
    fn interactions(&mut self, dt: f64, recount_fusion: bool) -> Instant {
        let t = Instant::now();
        let comm = dist::sample_comm();
        self.pending |= comm.is_some();
        let geometry = match &self.capillary {
            None => Geometry::None,
            Some(cap) if cap.settings().form_within_rupture => Geometry::All,
            Some(_) => Geometry::Bridgeable,
        };
        let trim = geometry == Geometry::Bridgeable && self.params.trim_unbridged;
        if self.neighbours.needs_rebuild(&self.cell, trim) {
            // The rebuild reads every sphere: every rank needs all of them (each carries
            // the springs of its own pairs over itself).
            if let Some(c) = &comm
                && let Some(o) = self.owner.as_mut().filter(|o| o.partial())
            {
                let s = &mut self.state;
                let motion = vec![&mut s.pos[..], &mut s.vel[..], &mut s.angvel[..]];
                dist::share_motion(&**c, o, motion);
            }
            // The ownership is made anew for the new list: its memory is free for the
            // build (peak resident memory).
            self.owner = None;
            let sort = self.params.sort_interval > 0
                && self
                    .neighbours
                    .rebuilds()
                    .is_multiple_of(self.params.sort_interval);
            // The pair buffers are rewritten after a rebuild: released, the rebuild's
            // transient arrays use their memory (peak resident memory).
            self.buf = PairBuffers::default();
            let flags = self.capillary.is_some();
            let capillary = &mut self.capillary;
            // A sample shared over ranks: each searches its share of the spheres.
            let gather = comm.as_ref().map(|c| |mine| dist::share_search(&**c, mine));
            let springs = comm.as_ref().map(|c| {
                |old, origin: &[u32], bounds: &[u32]| dist::carry_springs(&**c, old, origin, bounds)
            });
            let shared = comm
                .as_ref()
                .zip(gather.as_ref().zip(springs.as_ref()))
                .map(|(c, (g, s))| SharedSearch {
                    rank: c.rank(),
                    size: c.size(),
                    gather: g,
                    springs: s,
                });
            let rebuilt = self.neighbours.rebuild(
                &mut self.state,
                &self.cell,
                &mut self.pairs,
                (sort, trim, flags),
                shared,
                |origin, pairs, state| {
                    if let Some(cap) = capillary {
                        let bounds = &pairs.chunk_start;
                        let window = dist::owned_pairs(comm.as_deref(), bounds);
                        // Shared: the fusion numbers travel to the ranks of their pairs.
                        let carry = comm.as_ref().map(|c| {
                            move |kept: (&[u32], &[f64], _)| {
                                dist::carry_fusion(&**c, kept, origin, bounds)
                            }
                        });
                        let carry = carry.as_ref().map(|f| f as &CarryFusion);
                        cap.remap(origin, (pairs, &state.radius), window, carry);
                    }
                },
            );
            self.timers.rebuilds += 1;
            self.timers.add_search(rebuilt.search);
            if let Some(perm) = &rebuilt.order {
                order::permute(&mut self.ids, perm);
            }
        }
        if let Some(c) = &comm {
            let list = (
                &self.pairs.i[..],
                &self.pairs.j[..],
                &self.pairs.chunk_start[..],
            );
            let spheres = (self.state.len(), self.neighbours.adjacency());
            let build = self.neighbours.rebuilds();
            let o = dist::Ownership::of(self.owner.take(), &**c, list, spheres, build);
            // A rank reads the reference positions of its own spheres only.
            let (first, end) = o.own_spheres(&**c);
            self.neighbours.keep_reference(first..end);
            self.owner = Some(o);
        }
        // A rank of a shared sample keeps the loads of the pairs on its spheres only.
        let layout = (self.owner.as_ref()).map_or((self.pairs.len(), 0), |o| o.load_layout());
        self.buf.resize(self.capillary.is_some(), layout);
        let owner = self.owner.as_ref();
        let t = self.timers.lap(Stage::Neighbours, t);
        let list = (
            &self.pairs.i[..],
            &self.pairs.j[..],
            &self.pairs.shift[..],
            &self.pairs.chunk_start[..],
        );
        let (law, state, cell) = (&self.law, &self.state, &self.cell);
        let buf = &mut self.buf;
        // A sample shared over ranks: each evaluates its chunks, then all exchange.
        let owned = match &comm {
            Some(c) => dist::owned_chunks(list.3, c.rank(), c.size()),
            None => 0..list.3.len().saturating_sub(1),
        };
        // The pairs this rank evaluates: their springs and loads are kept here.
        let window = dist::owned_pairs(comm.as_deref(), list.3);
        let springs = (self.pairs.springs_window.clone()).unwrap_or(0..self.pairs.len());
        assert!(
            springs.start <= window.start && window.end <= springs.end,
            "the springs of a sample shared over ranks, run alone: `detach` it first"
        );
        let shear = (&mut self.pairs.shear[..], &springs);
        let t = match &mut self.capillary {
            None => {
                let dry = (1..list.3.len()).map(|_| Dry).collect();
                let load = PairBuffers::window_of(&mut buf.load, buf.load_from, &window);
                let load = (load, &window);
                let (mut sums, _) =
                    contact::forces(law, state, cell, dt, list, shear, load, dry, owned);
                if let Some((c, o)) = comm.as_ref().zip(owner) {
                    let load = Some(&mut buf.load[..]);
                    dist::share_pass(&**c, (list.3, o), &mut sums, load, None);
                }
                self.contact_sums = PairSums::total(&sums);
                self.capillary_sums = PairSums::default();
                self.timers.lap(Stage::Contact, t)
            }
            Some(cap) => {
                // The bridges are formed, broken and (but in a recount step) their
                // forces applied inside the contact pass, pair by pair; the contact
                // timer holds both.
                let exact = cap.begin(list.0.len(), recount_fusion, window.clone());
                let from = buf.load_from;
                let stages = cap.chunk_stages(
                    &state.radius,
                    geometry,
                    exact,
                    &mut self.pairs.bridge,
                    list.3,
                    PairBuffers::window_of(&mut buf.normal, from, &window),
                    PairBuffers::window_of(&mut buf.dist, from, &window),
                );
                let (mut sums, stages) = contact::forces(
                    law,
                    state,
                    cell,
                    dt,
                    list,
                    shear,
                    (
                        PairBuffers::window_of(&mut buf.load, from, &window),
                        &window,
                    ),
                    stages,
                    owned.clone(),
                );
                let mut parts: Vec<_> = stages.into_iter().map(ChunkStage::done).collect();
                if let Some((c, o)) = comm.as_ref().zip(owner) {
                    let wet = dist::WetShare {
                        parts: &mut parts[..],
                        bridge: &mut self.pairs.bridge[..],
                    };
                    // A recount step applies the bridge forces after the count: the
                    // loads travel then.
                    let load = (!exact).then_some(&mut buf.load[..]);
                    dist::share_pass(&**c, (list.3, o), &mut sums, load, Some(wet));
                    // A recount reads the normals and distances of the bridges on a
                    // rank's spheres, a formation those near the new bridges: the
                    // crossing pairs' travel.
                    let g = (&mut buf.normal[..], &mut buf.dist[..]);
                    if exact {
                        dist::share_cross_geometry(&**c, o, None, g);
                    } else if parts.iter().any(|p| !p.formed().is_empty()) {
                        let formed: Vec<u32> = parts
                            .iter()
                            .flat_map(|p| p.formed().iter().copied())
                            .collect();
                        let adjacency = self.neighbours.adjacency();
                        let near = Capillary::near_spheres(&formed, &self.pairs, adjacency);
                        let pairs = &self.pairs;
                        let wanted = |p: u32| {
                            let (i, j) = (pairs.i[p as usize], pairs.j[p as usize]);
                            let is_near = |s: u32| near.binary_search(&s).is_ok();
                            pairs.bridge[p as usize] && (is_near(i) || is_near(j))
                        };
                        dist::share_cross_geometry(&**c, o, Some(&wanted), g);
                    }
                }
                self.contact_sums = PairSums::total(&sums);
                let t = self.timers.lap(Stage::Contact, t);
                let adjacency = self.neighbours.adjacency();
                // A sample shared over ranks: each counts the fusion on its own spheres.
                let sum = comm
                    .as_ref()
                    .map(|c| |counts: &mut [u32]| dist::sum_counts(&**c, counts));
                let shared = comm.as_ref().zip(self.owner.as_ref()).zip(sum.as_ref());
                let shared = shared.map(|((c, o), sum)| {
                    let (first, end) = o.own_spheres(&**c);
                    SharedCount {
                        spheres: first..end,
                        sum,
                    }
                });
                let shape = (adjacency, shared);
                let list = (&state.radius[..], &self.pairs);
                let slots =
                    (self.owner.as_ref()).map_or(Slots::whole(self.pairs.len()), |o| o.slots());
                let mut sums = cap.finish(exact, parts, list, (buf, slots), shape);
                if let Some((c, o)) = comm.as_ref().zip(self.owner.as_ref()).filter(|_| exact) {
                    // Each rank applied the forces of its own pairs' bridges.
                    dist::share_sums(&**c, &self.pairs.chunk_start, &mut sums, None);
                    dist::share_cross(&**c, o, &mut buf.load);
                }
                self.capillary_sums = PairSums::total(&sums);
                self.timers.lap(Stage::Capillary, t)
            }
        };
        self.stress =
            StressReport::new(&self.contact_sums, &self.capillary_sums, self.cell.volume());
        t
    }

    /// Recompute neighbours, geometry, contact and capillary forces and stresses
    /// without moving anything or advancing tangential springs (frozen geometry).
    pub fn update_interactions(&mut self) {
        self.interactions(0.0, true);
        self.complete();
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use bridge::{Model, Table, TableSpec};

    use super::*;
    use crate::capillary::fusion::FusionRule;
    use crate::generate::{cubic_cell, random_loose};

    fn sim() -> Simulation {
        let radii: Vec<f64> = (0..1000)
            .map(|k| 0.5e-3 * (0.8 + 0.4 * (k % 7) as f64 / 6.0))
            .collect();
        let packing = random_loose(&radii, cubic_cell(&radii, 0.3), 3).unwrap();
        let mut s = Simulation::new(packing, Material::default(), SimParams::default()).unwrap();
        s.set_control(Control::StrainRate(DVec3::splat(-100.0)));
        s
    }

    fn wet() -> CapillarySettings {
        let table = Table::build(&TableSpec::new(Model::Toroidal, 0.0, 1.5, 200.0)).unwrap();
        CapillarySettings {
            table: Arc::new(table),
            gamma: 0.0728,
            suction: 10e3,
            rule: FusionRule::Linear,
            form_within_rupture: false,
        }
    }

    fn bits(s: &Simulation) -> Vec<[u64; 3]> {
        s.positions()
            .iter()
            .map(|x| x.to_array().map(f64::to_bits))
            .collect()
    }

    #[test]
    fn a_dry_list_keeps_no_bridge_flags_and_a_wet_one_one_per_pair() {
        let mut s = sim();
        s.run(200);
        assert!(s.rebuilds() > 1 && s.pair_count() > 300);
        assert!(s.pairs.bridge.is_empty());
        let restored = Simulation::restore(s.snapshot(), None).unwrap();
        assert!(restored.pairs.bridge.is_empty());
        // Wetted between builds: flags for the current list at once, then every build.
        s.set_capillary(Some(wet()));
        assert_eq!(s.pairs.bridge.len(), s.pair_count());
        let rebuilds = s.rebuilds();
        s.run(300);
        assert!(s.rebuilds() > rebuilds + 1 && s.bridges().len() > 100);
        assert_eq!(s.bridge_count(), s.bridges().len());
        assert_eq!(s.pairs.bridge.len(), s.pair_count());
        s.set_capillary(None);
        assert!(s.pairs.bridge.is_empty());
        s.run(100);
        assert!(s.pairs.bridge.is_empty() && s.bridge_count() == 0);
    }

    #[test]
    fn wetting_after_a_dry_evaluation_is_wetting_from_the_start() {
        // The dry evaluation (frozen, as a preparation's first) builds a list without
        // flags; wetting rebuilds it (new range) with the same history: zero springs.
        let (mut dry_first, mut wet_first) = (sim(), sim());
        dry_first.update_interactions();
        dry_first.set_capillary(Some(wet()));
        wet_first.set_capillary(Some(wet()));
        dry_first.run(400);
        wet_first.run(400);
        assert!(wet_first.bridges().len() > 100);
        assert_eq!(bits(&dry_first), bits(&wet_first));
        assert_eq!(dry_first.bridges().len(), wet_first.bridges().len());
    }
}
