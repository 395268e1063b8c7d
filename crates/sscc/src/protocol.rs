//! The vocabulary of a suction path that the configuration and the experiment share:
//! the branch a state lies on, the direction of a path, how the sample is held, where
//! bridges form at its start (docs/physics.md §2.11, §7.2), and the loose placement's
//! solid fraction. It imports nothing of the
//! crate, so both [`crate::config`] and [`crate::experiment`] stand above it.

use serde::{Deserialize, Serialize};

/// The branch of the SWCC a state lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Branch {
    /// Suction rising (from a wet start).
    Drying,
    /// Suction falling.
    Wetting,
}

impl Branch {
    /// Lower-case name, as in `states.csv`.
    pub fn name(self) -> &'static str {
        match self {
            Branch::Drying => "drying",
            Branch::Wetting => "wetting",
        }
    }
}

/// Where bridges may form at the first state of a drying path (docs/physics.md §2.11).
/// Afterwards, and on a wetting start, bridges form at contacts only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Formation {
    /// At contacts only: Ke equals the coordination number, the paper's "Ke ≈ 5.5,
    /// almost constant" (default).
    #[default]
    Contacts,
    /// At every pair within its rupture gap: a wet start, as Yade's
    /// `createDistantMeniscii`.
    WithinRupture,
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

/// Solid fraction of the random loose placement before compression in `sscc run`: what
/// the sample recipe uses and the checks of a configuration assume.
pub const LOOSE_FRACTION: f64 = 0.25;
