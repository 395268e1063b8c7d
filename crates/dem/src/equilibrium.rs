//! The equilibrium loop: run a simulation under a cell control until the unbalanced
//! force and the controlled stresses meet their criterion (docs/physics.md §8), or its
//! state is stationary, or a step cap or the caller stops it.

use std::collections::VecDeque;
use std::ops::ControlFlow;

use serde::{Deserialize, Serialize};

use crate::servo::Control;
use crate::simulation::Simulation;
use crate::stress::StressReport;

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
/// cap was reached (or the run was interrupted) first.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EquilibriumReport {
    /// Whether the unbalanced-force criterion was met (with the stress on target).
    pub converged: bool,
    /// Whether the run stopped on a stationary state instead (see
    /// [`Equilibrium::stationary_window`]); false when `converged`.
    pub stationary: bool,
    /// Whether the progress callback stopped the run.
    pub interrupted: bool,
    /// Steps run.
    pub steps: u64,
    /// Final unbalanced-force ratio.
    pub unbalanced: f64,
    /// Final stresses.
    pub stress: StressReport,
}

impl Simulation {
    /// Run under `control` until [`Equilibrium`] holds (checked every
    /// `check_interval` steps) or `max_steps` have run; `on_progress` is called at
    /// each check and stops the run when it returns `ControlFlow::Break` (e.g. on
    /// Ctrl-C). The control stays set afterwards; every array is whole on return
    /// ([`Simulation::complete`]).
    pub fn run_to_equilibrium(
        &mut self,
        control: &Control,
        eq: &Equilibrium,
        max_steps: u64,
        mut on_progress: impl FnMut(&Progress) -> ControlFlow<()>,
    ) -> EquilibriumReport {
        self.set_control(*control);
        let interval = eq.check_interval.max(1);
        let mut steps = 0;
        let mut converged = false;
        let mut stationary = false;
        let mut interrupted = false;
        let window = eq.stationary_window as usize;
        let mut history: VecDeque<(f64, f64)> = VecDeque::new();
        while steps < max_steps {
            let n = interval.min(max_steps - steps);
            // The checks read only what is whole after `advance`.
            self.advance(n);
            steps += n;
            let unbalanced = self.unbalanced_force_ratio();
            let flow = on_progress(&Progress {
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
            if flow.is_break() {
                interrupted = true;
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
        self.complete();
        EquilibriumReport {
            converged,
            stationary,
            interrupted,
            steps,
            unbalanced: self.unbalanced_force_ratio(),
            stress: self.stress,
        }
    }

    /// Whether the suction stress and porosity of the last checks spread by less than
    /// the stationary tolerance.
    fn is_stationary(&self, history: &VecDeque<(f64, f64)>, eq: &Equilibrium) -> bool {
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
}
