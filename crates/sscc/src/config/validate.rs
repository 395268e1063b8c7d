//! Checks of a configuration that a parser cannot make: ranges, exclusive choices and
//! the bridge tables' domain, each naming the key, the value and what is expected.

use dem::psd::Psd;

use super::{
    Config, LatticeKind, MAX_SUCTION_STAR, PathControl, PsdCfg, WaterCfg, WaterReference, physical,
};
use crate::limits::{self, MAX_STATES, MAX_THREADS};
use crate::protocol::LOOSE_FRACTION;

impl Config {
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
        if self.uses_net_stress() && s.net_stress.0 == 0.0 {
            return Err(
                "sample.net_stress = 0 kPa: expected a pressure > 0 (the sample is compressed to it and held at it; at zero nothing holds the spheres together and the preparation cannot reach equilibrium)"
                    .into(),
            );
        }
        if let Some(psd) = &s.psd {
            check_psd_lists(psd)?;
            Psd::from(psd)
                .validate()
                .map_err(|e| format!("sample.psd: {e}"))?;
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
        if let (Some(psd), Some(n)) = (&s.psd, s.particles) {
            let need = physical::cell_need(&Psd::from(psd), LOOSE_FRACTION);
            if (n as f64) < need.spheres {
                return Err(format!(
                    "sample.particles = {n}: too few for sample.psd: {}; raise sample.particles to at least {:.0}, or narrow the PSD (raise its smallest diameter or lower its largest)",
                    need.describe(),
                    need.spheres
                ));
            }
        }
        if let Some(n) = self.planned_spheres() {
            limits::check_memory(
                &format!("[sample] with {n:.4e} spheres"),
                n * limits::BYTES_PER_SPHERE,
            )?;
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
            // A triaxial matrix prepares its samples without a path when it has no
            // wet test; `Experiment::prepare` refuses a run without one.
            (None, None) if self.triaxial.is_some() => {}
            (None, None) => return Err("[path] needs `suctions` (a list) or `log_range`".into()),
            (Some(list), None) => {
                if list.is_empty() {
                    return Err("path.suctions is empty: expected at least one suction".into());
                }
                limits::check_count("path.suctions (length)", list.len(), MAX_STATES)?;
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
                limits::check_count("path.log_range.points", r.points, MAX_STATES)?;
            }
        }
        if let Some(ms) = p.m_sat
            && !(ms >= 0.0 && ms.is_finite())
        {
            return Err(format!("path.m_sat = {ms}: expected a value ≥ 0"));
        }
        if p.m_sat.is_some() && self.water != WaterCfg::default() {
            return Err(
                "path.m_sat (deprecated) and [water] both given: use [water] reference only".into(),
            );
        }
        if let WaterReference::Value(v) = self.water.reference
            && !(v >= 0.0 && v.is_finite())
        {
            return Err(format!("water.reference = {v}: expected a value ≥ 0"));
        }
        if self.water.wet_end == dem::capillary::wet_end::WetEnd::Terzaghi
            && self.bridge.fusion != dem::capillary::fusion::FusionRule::Binary
        {
            return Err(format!(
                "water.wet_end = \"terzaghi\" with bridge.fusion = \"{}\": expected bridge.fusion = \"binary\" (a fused bridge belongs to a liquid cluster and carries no meniscus force, docs/physics.md §4.6)",
                format!("{:?}", self.bridge.fusion).to_lowercase()
            ));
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
        for (key, v) in [
            ("unbalanced_force", e.unbalanced_force),
            ("compaction_unbalanced_force", e.compaction_unbalanced_force),
            ("stress_tolerance", e.stress_tolerance),
            ("stationary_tolerance", e.stationary_tolerance),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!(
                    "equilibrium.{key} = {v}: expected a positive tolerance"
                ));
            }
        }
        for (key, v) in [
            ("max_steps", e.max_steps),
            ("prepare_max_steps", e.prepare_max_steps),
        ] {
            if v == 0 {
                return Err(format!(
                    "equilibrium.{key} = 0: expected at least 1 step (the step cap of {})",
                    if key == "max_steps" {
                        "each suction state"
                    } else {
                        "the sample preparation"
                    }
                ));
            }
        }
        if self.uses_net_stress() {
            physical::check_stiffness("sample.net_stress", s.net_stress.0, m.young.0, &mut |_| {})?;
        }
        if let Some(t) = &self.triaxial {
            t.validate()?;
        }
        limits::check_count("output.threads", self.output.threads, MAX_THREADS)?;
        Ok(())
    }

    /// Warnings about a valid configuration, for `sscc validate` and before a run: a
    /// stress far from the rigid-grain regime, suctions given twice (one state each),
    /// a lognormal PSD without `basis`, more threads than cores.
    pub fn warnings(&self) -> Vec<String> {
        let mut out = Vec::new();
        if self.uses_net_stress() {
            let _ = physical::check_stiffness(
                "sample.net_stress",
                self.sample.net_stress.0,
                self.material.young.0,
                &mut |w| out.push(w),
            );
        }
        if let Some(list) = &self.path.suctions {
            let mut seen: Vec<f64> = Vec::new();
            for (k, v) in list.iter().enumerate() {
                if seen.contains(&v.0) {
                    out.push(format!(
                        "path.suctions[{k}] = {} kPa is given twice: the path has one state per suction, the repeat is dropped",
                        crate::units::short(v.0 / 1e3)
                    ));
                }
                seen.push(v.0);
            }
        }
        if let Some(PsdCfg::Lognormal { basis: None, .. }) = &self.sample.psd {
            out.push(
                "sample.psd: lognormal without `basis`: d50 is read as the median by number (half the spheres finer), not the sieve d50 by mass; write basis = \"number\" to keep this, or basis = \"mass\""
                    .into(),
            );
        }
        if let Some(w) = limits::threads_warning("output.threads", self.output.threads) {
            out.push(w);
        }
        out
    }

    /// Whether the net stress acts: a random packing or a packing file is compressed
    /// to it (unless frozen), and a net-stress path holds it.
    pub fn uses_net_stress(&self) -> bool {
        let s = &self.sample;
        let compressed =
            s.psd.is_some() || (s.packing.is_some() && self.path.control != PathControl::Frozen);
        compressed || self.path.control == PathControl::NetStress
    }

    /// Spheres the sample will have, as a float so that a huge lattice cannot overflow;
    /// `None` for a packing file (known once it is read).
    pub fn planned_spheres(&self) -> Option<f64> {
        let s = &self.sample;
        if let Some(l) = &s.lattice {
            let per_cell = match l.kind {
                LatticeKind::SimpleCubic => 1.0,
                LatticeKind::Fcc => 4.0,
            };
            return Some(per_cell * (l.cells as f64).powi(3));
        }
        s.particles.map(|n| n as f64)
    }

    /// Largest sphere radius the sample can hold (m); for a packing file, 0 until loaded.
    pub fn largest_radius(&self) -> f64 {
        let s = &self.sample;
        if let Some(l) = &s.lattice {
            return l.radius.0;
        }
        match &s.psd {
            Some(PsdCfg::Sieve { diameters, .. }) => {
                diameters.iter().map(|d| d.0).fold(0.0, f64::max) / 2.0
            }
            Some(psd) => Psd::from(psd).range().1 / 2.0,
            None => 0.0,
        }
    }
}

/// The lists of a PSD agree: one percent passing per sieve diameter; a lognormal
/// without both clips is not wider than [`dem::psd::MAX_UNCLIPPED_SIGMA`].
fn check_psd_lists(psd: &PsdCfg) -> Result<(), String> {
    match psd {
        PsdCfg::Sieve {
            diameters,
            passing_percent,
        } if diameters.len() != passing_percent.len() => Err(format!(
            "sample.psd: {} diameters and {} passing_percent values: expected one percent passing per sieve diameter",
            diameters.len(),
            passing_percent.len()
        )),
        PsdCfg::Lognormal {
            sigma,
            d_min,
            d_max,
            ..
        } if d_min.is_none() || d_max.is_none() => Psd::Lognormal {
            median: 1.0,
            sigma: *sigma,
            d_min: None,
            d_max: None,
        }
        .validate()
        .map_err(|e| format!("sample.psd: {e}")),
        _ => Ok(()),
    }
}
