//! Rows of Yade's capillary files `M(r=X)` (read by `Law2_ScGeom_CapillaryPhys_Capillarity`).
//!
//! Layout matched (from Yade's `examples/capillaryLaplaceYoung/writesCapFile.m`, the
//! generator, and the reader `Tableau`/`TableauD` in
//! `pkg/dem/Law2_ScGeom_CapillaryPhys_Capillarity.cpp`):
//!
//! - line 1: the radius ratio r; line 2: the number of gap blocks (80);
//! - one block per gap value D*, linearly spaced from 0 to the u* = 0 rupture gap, in
//!   increasing D*; a block starts with a line `n 0 0 0 0 0 0 0` (the reader takes the
//!   integer n and skips the rest of the line) followed by n rows;
//! - a row is `D* u* V* F* δ1 δ2 nn11* nn33*`, tab-separated, angles in DEGREES, in
//!   increasing u*, cut at rupture (only suctions whose rupture gap reaches D*);
//! - the suction list is u* = 0, then 349 values geometric from 0.002 to u*_max, where
//!   u*_max is the suction at which the touching bridge's mean filling angle
//!   (δ1 + δ2)/2 falls to 0.7° (Yade's generator searches it by ×1.2 steps and floors it
//!   to an integer; here it is solved for, then floored).
//!
//! Yade's generator samples δ1 on a 0.3° grid and interpolates the rows linearly in D*;
//! here every row is a direct solve at its own (D*, u*). Building is pure computation;
//! the caller writes [`CapillaryFile::to_text`] to the file named
//! [`CapillaryFile::file_name`].

use std::f64::consts::PI;
use std::fmt::Write as _;

use rayon::prelude::*;

use crate::rupture::{extrapolate, fold, solve_near, stable_at_gap};
use crate::solver::scalar::brent_root;
use crate::{Bridge, BridgeError, Model, validate};

/// The radius ratios Yade's capillary law loads (`M(r=1)` … `M(r=10)`).
pub const YADE_RADIUS_RATIOS: [f64; 10] = [1.0, 1.1, 1.25, 1.5, 1.75, 2.0, 3.0, 4.0, 5.0, 10.0];

/// What to put in one capillary file; [`CapillaryFileSpec::new`] gives Yade's defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapillaryFileSpec {
    /// Bridge model of the rows.
    pub model: Model,
    /// Radius ratio r = R2/R1 ≥ 1.
    pub r: f64,
    /// Contact angle θ (rad).
    pub theta: f64,
    /// Number of gap blocks (80 in Yade).
    pub n_gaps: usize,
    /// Number of suctions, u* = 0 included (350 in Yade).
    pub n_suctions: usize,
    /// Smallest positive suction u* (0.002 in Yade).
    pub first_suction: f64,
    /// Mean filling angle (rad) of the touching bridge that sets the largest suction
    /// (0.7° in Yade).
    pub min_contact_filling_angle: f64,
}

impl CapillaryFileSpec {
    /// Yade's layout for ratio `r` and contact angle `theta` (rad), exact solver.
    pub fn new(r: f64, theta: f64) -> CapillaryFileSpec {
        CapillaryFileSpec {
            model: Model::YoungLaplace,
            r,
            theta,
            n_gaps: 80,
            n_suctions: 350,
            first_suction: 0.002,
            min_contact_filling_angle: 0.7 * PI / 180.0,
        }
    }
}

/// One row: `D* u* V* F* δ1 δ2 nn11* nn33*` with the angles in degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct YadeRow {
    /// Gap D* of the block.
    pub gap_star: f64,
    /// Suction u*.
    pub u_star: f64,
    /// Volume V*.
    pub volume_star: f64,
    /// Force F*.
    pub force_star: f64,
    /// δ1 (degrees), small sphere.
    pub delta1_deg: f64,
    /// δ2 (degrees), large sphere.
    pub delta2_deg: f64,
    /// nn11* = π∫ρ cos²ψ dℓ.
    pub nn11_star: f64,
    /// nn33* = 2π∫ρ sin²ψ dℓ.
    pub nn33_star: f64,
}

impl YadeRow {
    fn new(gap_star: f64, u_star: f64, b: &Bridge) -> YadeRow {
        YadeRow {
            gap_star,
            u_star,
            volume_star: b.volume_star,
            force_star: b.force_star,
            delta1_deg: b.delta1.to_degrees(),
            delta2_deg: b.delta2.to_degrees(),
            nn11_star: b.nn11_star,
            nn33_star: b.nn33_star,
        }
    }
}

/// The content of one capillary file.
#[derive(Debug, Clone, PartialEq)]
pub struct CapillaryFile {
    /// Radius ratio r.
    pub r: f64,
    /// Largest suction u* in the file.
    pub u_star_max: f64,
    /// Suction list, increasing, starting at 0.
    pub suctions: Vec<f64>,
    /// One block of rows per gap, in increasing gap.
    pub blocks: Vec<Vec<YadeRow>>,
}

/// u* at which the touching bridge's mean filling angle equals `angle` (rad).
fn suction_for_contact_angle(
    model: Model,
    r: f64,
    theta: f64,
    angle: f64,
) -> Result<f64, BridgeError> {
    let excess = |ln_u: f64| -> Result<f64, BridgeError> {
        let u = ln_u.exp();
        let profile = |d| model.at_filling_angle(r, theta, u, d);
        let rupt = fold(&profile, u)?;
        let b = stable_at_gap(&profile, &rupt, 0.0)?
            .ok_or_else(|| BridgeError::Solver("no bridge at contact".into()))?;
        Ok(0.5 * (b.delta1 + b.delta2) - angle)
    };
    let (mut lo, mut hi) = (100f64.ln(), 1000f64.ln());
    let (mut flo, mut fhi) = (excess(lo)?, excess(hi)?);
    while flo < 0.0 {
        hi = lo;
        fhi = flo;
        lo -= 4f64.ln();
        flo = excess(lo)?;
    }
    while fhi > 0.0 {
        lo = hi;
        flo = fhi;
        hi += 4f64.ln();
        fhi = excess(hi)?;
        if hi > 40.0 {
            return Err(BridgeError::Solver(
                "no suction reaches the smallest filling angle".into(),
            ));
        }
    }
    Ok(brent_root(excess, lo, hi, flo, fhi, 1e-7, 100)?.exp())
}

impl CapillaryFile {
    /// Solves every row (in parallel over suctions).
    pub fn build(spec: &CapillaryFileSpec) -> Result<CapillaryFile, BridgeError> {
        validate(spec.r, spec.theta, 0.0)?;
        if spec.n_gaps < 2
            || spec.n_suctions < 3
            || !(spec.first_suction.is_finite() && spec.first_suction > 0.0)
        {
            return Err(BridgeError::Solver(
                "capillary file needs at least 2 gaps, 3 suctions and a positive first suction"
                    .into(),
            ));
        }
        let (model, r, theta) = (spec.model, spec.r, spec.theta);
        let d_max = fold(&|d| model.at_filling_angle(r, theta, 0.0, d), 0.0)?.gap_star;
        let gaps: Vec<f64> = (0..spec.n_gaps)
            .map(|i| {
                if i + 1 == spec.n_gaps {
                    d_max
                } else {
                    d_max * i as f64 / (spec.n_gaps - 1) as f64
                }
            })
            .collect();
        let u_max = suction_for_contact_angle(model, r, theta, spec.min_contact_filling_angle)?
            .floor()
            .max(spec.first_suction);
        let n_pos = spec.n_suctions - 1;
        let step = (u_max / spec.first_suction).log10() / (n_pos - 1) as f64;
        let suctions: Vec<f64> = std::iter::once(0.0)
            .chain((0..n_pos).map(|k| {
                if k + 1 == n_pos {
                    u_max
                } else {
                    spec.first_suction * 10f64.powf(k as f64 * step)
                }
            }))
            .collect();
        // Per suction: the bridge at every gap up to its rupture gap.
        let columns: Vec<Vec<Option<Bridge>>> = suctions
            .par_iter()
            .map(|&u| {
                let profile = |d| model.at_filling_angle(r, theta, u, d);
                let rupt = fold(&profile, u)?;
                let contact = stable_at_gap(&profile, &rupt, 0.0)?
                    .ok_or_else(|| BridgeError::Solver("no bridge at contact".into()))?;
                let mut col = vec![None; gaps.len()];
                let mut prev = (rupt.delta1, rupt.gap_star);
                // (√(D*_rupt − D*), δ1) of the solutions so far, from rupture down.
                let mut history = vec![(0.0, rupt.delta1)];
                for (i, &g) in gaps.iter().enumerate().rev() {
                    if g > rupt.gap_star {
                        continue;
                    }
                    let q = (rupt.gap_star - g).sqrt();
                    let b = if g == rupt.gap_star {
                        rupt
                    } else if g == 0.0 {
                        contact
                    } else {
                        let guess = extrapolate(&history, q);
                        solve_near(&profile, prev, (contact.delta1, contact.gap_star), g, guess)?
                    };
                    prev = (b.delta1, b.gap_star);
                    if g < rupt.gap_star {
                        history.push((q, b.delta1));
                    }
                    col[i] = Some(b);
                }
                Ok(col)
            })
            .collect::<Result<_, BridgeError>>()?;
        let blocks = gaps
            .iter()
            .enumerate()
            .map(|(i, &g)| {
                suctions
                    .iter()
                    .zip(&columns)
                    .filter_map(|(&u, col)| col[i].as_ref().map(|b| YadeRow::new(g, u, b)))
                    .collect()
            })
            .collect();
        Ok(CapillaryFile {
            r,
            u_star_max: u_max,
            suctions,
            blocks,
        })
    }

    /// Yade's file name for this ratio, e.g. `M(r=1.25)`.
    pub fn file_name(&self) -> String {
        format!("M(r={})", self.r)
    }

    /// The file's text (see the module docs for the layout).
    pub fn to_text(&self) -> String {
        let rows: usize = self.blocks.iter().map(Vec::len).sum();
        let mut out = String::with_capacity(16 + 120 * (rows + self.blocks.len()));
        let _ = writeln!(out, "{}\n{}", self.r, self.blocks.len());
        for block in &self.blocks {
            let _ = writeln!(out, "{}\t0\t0\t0\t0\t0\t0\t0", block.len());
            for w in block {
                let _ = writeln!(
                    out,
                    "{:.7e}\t{:.7e}\t{:.7e}\t{:.7e}\t{:.7e}\t{:.7e}\t{:.7e}\t{:.7e}",
                    w.gap_star,
                    w.u_star,
                    w.volume_star,
                    w.force_star,
                    w.delta1_deg,
                    w.delta2_deg,
                    w.nn11_star,
                    w.nn33_star
                );
            }
        }
        out
    }
}
