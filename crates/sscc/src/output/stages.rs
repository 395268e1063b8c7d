//! Where a command's stepping time went: the wall time of each stage of the DEM step
//! (`dem::Stage`) and of the neighbour stage's pair searches, for `summary.json`.

use dem::{Stage, Timers};
use serde::{Deserialize, Serialize};

/// The steps, neighbour builds and per-stage wall times (s) of a simulation's timers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StageTimes {
    /// Steps timed.
    pub steps: u64,
    /// Neighbour-list builds among them.
    pub rebuilds: u64,
    /// Neighbour-list checks and builds (s), the pair searches included.
    pub neighbours_seconds: f64,
    /// Of which the pair searches (s): what the ranks of a shared sample divide; the rest
    /// of a build runs on every rank.
    pub neighbour_search_seconds: f64,
    /// Contact pass (s), with the bridges formed, kept or broken.
    pub contact_seconds: f64,
    /// Fusion numbers and the bridge forces of a recount (s).
    pub capillary_seconds: f64,
    /// Stresses and servo (s).
    pub cell_seconds: f64,
    /// Integration (s).
    pub integration_seconds: f64,
}

impl StageTimes {
    /// The times `timers` holds.
    pub fn of(timers: &Timers) -> StageTimes {
        let s = |stage: Stage| timers.get(stage).as_secs_f64();
        StageTimes {
            steps: timers.steps,
            rebuilds: timers.rebuilds,
            neighbours_seconds: s(Stage::Neighbours),
            neighbour_search_seconds: timers.search().as_secs_f64(),
            contact_seconds: s(Stage::Contact),
            capillary_seconds: s(Stage::Capillary),
            cell_seconds: s(Stage::Cell),
            integration_seconds: s(Stage::Integration),
        }
    }

    /// Total stepping time (s): the stages' sum.
    pub fn total_seconds(&self) -> f64 {
        self.neighbours_seconds
            + self.contact_seconds
            + self.capillary_seconds
            + self.cell_seconds
            + self.integration_seconds
    }

    /// One line for a person: the steps, builds, stepping time and each stage's share of
    /// it, e.g. `7000 steps, 57 neighbour builds, 0.8 s of stepping: neighbours 9 % (pair
    /// search 6 %), contact 64 %, …`.
    pub fn line(&self) -> String {
        let total = self.total_seconds();
        let pc = |t: f64| 100.0 * t / total.max(1e-12);
        format!(
            "{} steps, {} neighbour builds, {total:.1} s of stepping: neighbours {:.0} % (pair search {:.0} %), contact {:.0} %, capillary {:.0} %, cell {:.0} %, integration {:.0} %",
            self.steps,
            self.rebuilds,
            pc(self.neighbours_seconds),
            pc(self.neighbour_search_seconds),
            pc(self.contact_seconds),
            pc(self.capillary_seconds),
            pc(self.cell_seconds),
            pc(self.integration_seconds)
        )
    }
}
