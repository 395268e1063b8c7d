//! A simulation's dynamic state as data, for checkpoints: everything a step reads that
//! is not recomputed before it is read, so a restored simulation continues bit for bit
//! as the original would have (same thread count or not: the step is deterministic).
//!
//! Stored: positions, velocities, angular velocities, last resultant forces, radii and
//! (scaled) masses in storage order with the input id of each stored sphere (the
//! current Morton permutation); the cell (size, strain rate); material, parameters,
//! time step, step counter (which fixes the phase of the fusion recounts), control and
//! standing servo increment; the pair list with its history (tangential springs,
//! bridge flags) and its reduction chunks; the neighbour bookkeeping (skin, range,
//! reference positions and size of the last build, largest displacement since, rebuild
//! counter, which fixes the next Morton re-sort, whether the list is trimmed); and the
//! capillary settings with the fusion numbers and force factors.
//!
//! Left out, as each is recomputed before it is read: the pair buffers (geometry and
//! loads) and the pair and stress sums (by the next step or `update_interactions`), the
//! neighbour adjacency (a function of the pair list), the per-pair capillary table
//! caches (refilled with the same values), the contact law (a function of the
//! material), the timers and the fusion recount's list of bridges (scratch). The bridge
//! table is not stored either: the caller gives it back to [`Simulation::restore`].

use std::sync::Arc;

use glam::DVec3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::capillary::{Capillary, CapillaryHistory};
use crate::cell::Cell;
use crate::contact::{ContactLaw, PairBuffers};
use crate::material::Material;
use crate::neighbours::{Neighbours, Pairs};
use crate::order;
use crate::par;
use crate::servo::Control;
use crate::simulation::{SimParams, Simulation, check_material};
use crate::state::State;
use crate::stress::{PairSums, StressReport};
use crate::timers::Timers;

/// The dynamic state of a [`Simulation`] (see the module documentation for what it
/// holds and why the rest is not needed).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Snapshot {
    state: State,
    cell: Cell,
    material: Material,
    params: SimParams,
    clump: Option<Vec<i64>>,
    ids: Vec<u32>,
    pairs: Pairs,
    neighbours: Neighbours,
    dt: f64,
    control: Control,
    servo_integral: DVec3,
    steps: u64,
    capillary: Option<CapillaryHistory>,
}

/// Why a snapshot cannot be restored.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SnapshotError {
    /// Its parts do not fit together (a damaged or foreign file).
    #[error("inconsistent simulation snapshot: {0}")]
    Inconsistent(String),
    /// It holds liquid bridges but no bridge table was given.
    #[error("the simulation snapshot has liquid bridges but no bridge table was given")]
    MissingTable,
}

impl Snapshot {
    /// Number of spheres.
    pub fn len(&self) -> usize {
        self.state.len()
    }

    /// True for a snapshot without spheres (never, for one taken from a simulation).
    pub fn is_empty(&self) -> bool {
        self.state.is_empty()
    }

    /// Sphere radii (m) by input id, e.g. to rebuild the bridge table it needs.
    pub fn radii(&self) -> Vec<f64> {
        order::unpermute(&self.state.radius, &self.ids)
    }

    /// Whether it holds a capillary interaction (and so needs a bridge table).
    pub fn has_capillary(&self) -> bool {
        self.capillary.is_some()
    }

    /// The first inconsistency between its parts, if any.
    fn inconsistency(&self) -> Option<String> {
        let s = &self.state;
        let n = s.len();
        let lengths = [
            ("velocities", s.vel.len()),
            ("angular velocities", s.angvel.len()),
            ("forces", s.force.len()),
            ("radii", s.radius.len()),
            ("masses", s.mass.len()),
            ("ids", self.ids.len()),
        ];
        if let Some((what, len)) = lengths.iter().find(|(_, len)| *len != n) {
            return Some(format!("{len} {what} for {n} spheres"));
        }
        if !(s.fixed.windows(2).all(|w| w[0] < w[1]) && s.fixed.iter().all(|&k| (k as usize) < n)) {
            return Some(format!("fixed sphere indices not ascending below {n}"));
        }
        let mut seen = vec![false; n];
        for &id in &self.ids {
            match seen.get_mut(id as usize) {
                Some(s) if !*s => *s = true,
                _ => return Some(format!("sphere id {id} out of range or repeated")),
            }
        }
        if let Some(c) = &self.clump
            && c.len() != n
        {
            return Some(format!("{} clump ids for {n} spheres", c.len()));
        }
        let p = &self.pairs;
        let m = p.len();
        // A dry list has no bridge flags (older checkpoints have all-false ones).
        let flags_fit = p.bridge.len() == m || (p.bridge.is_empty() && self.capillary.is_none());
        if [p.j.len(), p.shift.len(), p.shear.len()]
            .iter()
            .any(|&l| l != m)
            || !flags_fit
        {
            return Some("pair list columns of different lengths".into());
        }
        if !(p.chunk_start.is_empty() || p.chunks_are_consistent()) {
            return Some("pair list chunks do not cover the list".into());
        }
        if p.i
            .iter()
            .zip(&p.j)
            .any(|(&i, &j)| i >= j || j as usize >= n)
        {
            return Some(format!("a pair is not (i < j < {n})"));
        }
        let refs = self.neighbours.reference().0.len();
        if refs != 0 && refs != n {
            return Some(format!("{refs} reference positions for {n} spheres"));
        }
        if let Some(h) = &self.capillary
            && !h.is_consistent()
        {
            return Some("capillary history columns of different lengths".into());
        }
        None
    }
}

impl Simulation {
    /// The dynamic state, to continue from later with [`Simulation::restore`] (on a
    /// sample shared over ranks a collective call: the springs are gathered).
    pub fn snapshot(&self) -> Snapshot {
        self.assert_whole();
        Snapshot {
            state: self.state.clone(),
            cell: self.cell,
            material: self.material,
            params: self.params,
            clump: self.clump.clone(),
            ids: self.ids.clone(),
            pairs: self.whole_pairs(),
            neighbours: self.whole_neighbours(),
            dt: self.dt,
            control: self.control,
            servo_integral: self.servo_integral,
            steps: self.steps,
            capillary: (self.capillary.as_ref().zip(self.whole_fusion()))
                .map(|(c, (m, f))| c.history((&m, &f))),
        }
    }

    /// The simulation `snapshot` was taken of, with the bridge table `table` it used
    /// (required when it has a capillary interaction). Its steps continue exactly as the
    /// original's would have; the stresses, pair loads and unbalanced force read zero
    /// until the next step or [`Simulation::update_interactions`].
    pub fn restore(
        snapshot: Snapshot,
        table: Option<Arc<bridge::Table>>,
    ) -> Result<Simulation, SnapshotError> {
        if let Some(why) = snapshot.inconsistency() {
            return Err(SnapshotError::Inconsistent(why));
        }
        check_material(&snapshot.material)
            .map_err(|e| SnapshotError::Inconsistent(e.to_string()))?;
        let capillary = match (snapshot.capillary, table) {
            (Some(h), Some(t)) => Some(Capillary::from_history(h, t)),
            (Some(_), None) => return Err(SnapshotError::MissingTable),
            (None, _) => None,
        };
        let mut pairs = snapshot.pairs;
        if capillary.is_none() {
            pairs.bridge = Vec::new();
        }
        if pairs.chunk_start.is_empty() {
            // Written before the list recorded its chunks (or before any build): an
            // untrimmed list in fixed chunks.
            pairs.chunk_start = par::fixed_bounds(pairs.len());
        }
        let mut neighbours = snapshot.neighbours;
        neighbours.restore_adjacency(snapshot.state.len(), &pairs);
        Ok(Simulation {
            state: snapshot.state,
            cell: snapshot.cell,
            material: snapshot.material,
            law: ContactLaw::new(&snapshot.material),
            params: snapshot.params,
            clump: snapshot.clump,
            ids: snapshot.ids,
            pairs,
            buf: PairBuffers::default(),
            neighbours,
            dt: snapshot.dt,
            control: snapshot.control,
            servo_integral: snapshot.servo_integral,
            timers: Timers::default(),
            contact_sums: PairSums::default(),
            capillary_sums: PairSums::default(),
            stress: StressReport::default(),
            steps: snapshot.steps,
            capillary,
            owner: None,
            pending: false,
            unbalanced: f64::INFINITY,
        })
    }
}
