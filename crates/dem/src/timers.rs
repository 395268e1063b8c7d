//! Per-stage wall-clock timers of the step pipeline.

use std::time::{Duration, Instant};

use serde::Serialize;

/// The named stages of one step, in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// Neighbour-list check and rebuild.
    Neighbours,
    /// Branch vectors, normals and distances, the contact law and, in a wet step, the
    /// liquid bridges (formed, kept or broken, and their forces; one pass).
    Contact,
    /// Fusion numbers of the bridges (a recount, or those a new bridge changes), and the
    /// bridge forces of a step that recounts them first.
    Capillary,
    /// Stress tensors and cell servo.
    Cell,
    /// Force gather, damping, leapfrog, affine deformation.
    Integration,
}

impl Stage {
    /// All stages in pipeline order.
    pub const ALL: [Stage; 5] = [
        Stage::Neighbours,
        Stage::Contact,
        Stage::Capillary,
        Stage::Cell,
        Stage::Integration,
    ];

    /// Lower-case name, as in JSON output.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Neighbours => "neighbours",
            Stage::Contact => "contact",
            Stage::Capillary => "capillary",
            Stage::Cell => "cell",
            Stage::Integration => "integration",
        }
    }
}

/// Accumulated time per stage, steps and neighbour-list rebuilds since the last reset.
/// Switched off, `lap` reads no clock and the times stay zero (counts still advance).
#[derive(Debug, Clone, PartialEq)]
pub struct Timers {
    time: [Duration; 5],
    /// The pair searches' part of the neighbour stage.
    search: Duration,
    enabled: bool,
    /// Steps run.
    pub steps: u64,
    /// Neighbour-list rebuilds.
    pub rebuilds: u64,
}

impl Default for Timers {
    fn default() -> Self {
        Timers {
            time: [Duration::ZERO; 5],
            search: Duration::ZERO,
            enabled: true,
            steps: 0,
            rebuilds: 0,
        }
    }
}

impl Timers {
    /// Add the time since `since` to `stage` and return now (to chain stages cheaply).
    #[inline]
    pub fn lap(&mut self, stage: Stage, since: Instant) -> Instant {
        if !self.enabled {
            return since;
        }
        let now = Instant::now();
        self.time[stage as usize] += now - since;
        now
    }

    /// Total time of one stage.
    pub fn get(&self, stage: Stage) -> Duration {
        self.time[stage as usize]
    }

    /// The part of the neighbour stage spent searching pairs (shared over the ranks of a
    /// shared sample; the rest of a rebuild runs on every rank on the whole sample).
    pub fn search(&self) -> Duration {
        self.search
    }

    /// Add a pair search's time (part of the neighbour stage's).
    pub(crate) fn add_search(&mut self, time: Duration) {
        if self.enabled {
            self.search += time;
        }
    }

    /// Total over all stages.
    pub fn total(&self) -> Duration {
        self.time.iter().sum()
    }

    /// Whether stage times are measured.
    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// Switch the stage clocks on or off.
    pub fn set_enabled(&mut self, on: bool) {
        self.enabled = on;
    }

    /// Zero the times and counts (the on/off switch is kept).
    pub fn reset(&mut self) {
        *self = Timers {
            enabled: self.enabled,
            ..Timers::default()
        };
    }
}
