//! What [`Simulation`] offers apart from its step pipeline: the accessors of its state,
//! cell, pairs and bridges, and the settings that change between steps (control,
//! material, interaction range, the capillary interaction and its suction).

use super::*;

impl Simulation {
    /// Set the cell control used by [`Simulation::step`] (a new control starts with no
    /// standing servo rate).
    pub fn set_control(&mut self, control: Control) {
        if control != self.control {
            self.servo_integral = DVec3::ZERO;
        }
        self.control = control;
    }

    /// The current cell control.
    pub fn control(&self) -> Control {
        self.control
    }

    /// The periodic cell.
    pub fn cell(&self) -> &Cell {
        &self.cell
    }

    /// Sphere centres (m) by input id; they may lie slightly outside the cell between
    /// rebuilds.
    pub fn positions(&self) -> Vec<DVec3> {
        self.assert_whole();
        order::unpermute(&self.state.pos, &self.ids)
    }

    /// Sphere radii (m) by input id.
    pub fn radii(&self) -> Vec<f64> {
        order::unpermute(&self.state.radius, &self.ids)
    }

    /// The full per-sphere state, in storage (spatial) order: sphere k has input id
    /// `ids()[k]`.
    pub fn state(&self) -> &State {
        self.assert_whole();
        &self.state
    }

    /// Input id of each stored sphere.
    pub fn ids(&self) -> &[u32] {
        &self.ids
    }

    /// Check (in debug builds) that no other rank's sphere or pair is out of date here:
    /// per-sphere and per-pair arrays are read after [`Simulation::complete`] only.
    pub(crate) fn assert_whole(&self) {
        debug_assert!(
            !self.pending,
            "a shared sample read after `advance`: call `complete` first"
        );
    }

    /// Storage index of the sphere with input id `id` (a linear search: for set-up).
    fn index_of(&self, id: usize) -> usize {
        self.ids
            .iter()
            .position(|&k| k as usize == id)
            .expect("sphere id out of range")
    }

    /// Number of spheres.
    pub fn len(&self) -> usize {
        self.state.len()
    }

    /// True when there is no sphere (never, for a constructed simulation).
    pub fn is_empty(&self) -> bool {
        self.state.is_empty()
    }

    /// Set the translational velocity (m/s, fluctuation about the cell field) of the
    /// sphere with input id `i`.
    pub fn set_velocity(&mut self, i: usize, v: DVec3) {
        self.complete();
        let k = self.index_of(i);
        self.state.vel[k] = v;
    }

    /// Fix the sphere with input id `i` (it keeps its velocity and ignores forces) or
    /// free it.
    pub fn set_fixed(&mut self, i: usize, fixed: bool) {
        self.complete();
        let k = self.index_of(i);
        self.state.set_fixed(k, fixed);
    }

    /// Current packing by input id, centres wrapped into the cell.
    pub fn packing(&self) -> Packing {
        self.assert_whole();
        Packing {
            positions: self
                .positions()
                .into_iter()
                .map(|x| self.cell.wrap(x).0)
                .collect(),
            radii: self.radii(),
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
            let mut state = State::new(
                std::mem::take(&mut self.state.pos),
                std::mem::take(&mut self.state.radius),
                material.density,
                self.params.density_scaling,
            );
            state.vel = std::mem::take(&mut self.state.vel);
            state.angvel = std::mem::take(&mut self.state.angvel);
            state.fixed = std::mem::take(&mut self.state.fixed);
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

    /// Switch the per-stage clocks on (default) or off.
    pub fn set_timing(&mut self, on: bool) {
        self.timers.set_enabled(on);
    }

    /// Zero the per-stage timers.
    pub fn reset_timers(&mut self) {
        self.timers.reset();
    }

    /// Number of listed pairs (within cutoff, not only touching; see
    /// [`SimParams::trim_unbridged`]).
    pub fn pair_count(&self) -> usize {
        self.pairs.len()
    }

    /// Neighbour-list builds so far.
    pub fn rebuilds(&self) -> u64 {
        self.neighbours.rebuilds()
    }

    /// Set the Verlet skin as a fraction of the mean radius (a numerical choice: it
    /// trades neighbour-list rebuilds against listed pairs, the physics is unchanged);
    /// the pair list is rebuilt at the next step.
    pub fn set_skin_factor(&mut self, factor: f64) {
        let r = &self.state.radius;
        let r_mean = r.iter().sum::<f64>() / r.len() as f64;
        self.params.skin_factor = factor;
        self.neighbours.set_skin(factor * r_mean);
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

    /// Switch the capillary interaction on, or update its settings (suction, formation
    /// rule, …: the one way to change them; the bridges are kept, their per-pair caches
    /// dropped when the suction or table change), or switch it off (all bridges
    /// removed). The interaction range is set to cover the largest rupture gap at the
    /// new suction.
    pub fn set_capillary(&mut self, settings: Option<CapillarySettings>) {
        self.complete();
        match settings {
            Some(s) => {
                match &mut self.capillary {
                    Some(cap) => cap.set_settings(s),
                    None => self.capillary = Some(Capillary::new(s)),
                }
                // A dry list has no bridge flags: every pair starts unbridged.
                self.pairs.bridge.resize(self.pairs.len(), false);
                self.update_capillary_range();
            }
            None => {
                self.capillary = None;
                self.pairs.bridge = Vec::new();
                self.set_interaction_range(0.0);
            }
        }
    }

    /// Set the suction Su (Pa, ≥ 0) of the capillary interaction and whether its bridges
    /// form within their rupture gap (a drying path's first state) or at contact only:
    /// the per-state entry of the suction into the step, every other setting kept (as
    /// [`Simulation::set_capillary`] with the current settings and this suction).
    pub fn set_suction(&mut self, suction: f64, form_within_rupture: bool) -> Result<(), SimError> {
        let Some(current) = self.capillary() else {
            return Err(SimError::Dry);
        };
        let settings = CapillarySettings {
            suction,
            form_within_rupture,
            ..current.clone()
        };
        self.set_capillary(Some(settings));
        Ok(())
    }

    /// The capillary settings, when the interaction is on.
    pub fn capillary(&self) -> Option<&CapillarySettings> {
        self.capillary.as_ref().map(Capillary::settings)
    }

    /// The liquid bridges of the last evaluated interactions, by input ids (i < j),
    /// sorted (a collective call on a sample shared over ranks: their normals and
    /// distances are gathered).
    pub fn bridges(&self) -> Vec<BridgeRecord> {
        self.assert_whole();
        let Some(cap) = &self.capillary else {
            return Vec::new();
        };
        let (normal, dist) = self.whole_geometry();
        let fusion = self.whole_fusion().map(|(m, _)| m).unwrap_or_default();
        let mut out = cap.records(&self.state, &self.pairs, (&normal, &dist, &fusion));
        for b in &mut out {
            let (i, j) = (self.ids[b.i as usize], self.ids[b.j as usize]);
            if i < j {
                (b.i, b.j) = (i, j);
            } else {
                (b.i, b.j) = (j, i);
                b.normal = -b.normal;
                (b.delta_i, b.delta_j) = (b.delta_j, b.delta_i);
            }
        }
        out.sort_by_key(|b| (b.i, b.j));
        out
    }

    /// Number of liquid bridges of the last evaluated interactions: `bridges().len()`
    /// without building the records (a few hundred bytes per bridge).
    pub fn bridge_count(&self) -> usize {
        self.capillary
            .as_ref()
            .map_or(0, |cap| cap.count(&self.pairs))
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
