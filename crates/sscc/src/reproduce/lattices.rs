//! Figs. 2–3: SWCC and SSCC of the simple-cubic and fcc lattices of touching spheres,
//! d = 0.02 mm, on frozen geometry (docs/physics.md §10.6–10.9), with both bridge models
//! and both readings of fusion: the paper's Eq. 2, F/(1+m), and its text's "fusing
//! together and eliminating the liquid bridge force", the binary rule.

use std::path::Path;

use anyhow::Result;
use dem::capillary::fusion::FusionRule;
use serde::Serialize;

use super::samples::rise_ratio;
use super::{Claim, Item, ItemReport, Kind, Verdict, relative, sig};
use crate::config::LatticeKind;
use crate::experiment::{StateMeasurement, execute};
use crate::lattice_drying::LatticeStudy;
use crate::plot::{Figure, Series, Style};

/// Sphere radius of the paper's lattices (m): d = 0.02 mm.
const RADIUS: f64 = 0.01e-3;
/// The toroidal solutions of docs/physics.md §10.6–10.7 with the torus volume
/// (pendular branch), for the SWCC figure only; the claims use [`fisher`].
const ANALYTIC: &str = include_str!("../../../../reference/regular-packings-toroidal.csv");
/// Suctions per decade of the lattice paths.
const PER_DECADE: usize = 12;
/// "All the pores instantly fill with water": S_r at least this on the wet side of the
/// jump.
const FULL: f64 = 0.95;
/// Largest relative difference between the DEM's toroidal σs on the pendular branch
/// and the closed form: the bridge table's interpolation error (docs/physics.md §2.8,
/// below 0.5 % for the force) doubled.
const ANALYTIC_TOLERANCE: f64 = 0.01;

/// One row of `fig2.csv` / `fig3.csv`.
#[derive(Serialize)]
struct Row<'a> {
    model: &'a str,
    fusion: &'a str,
    suction_kpa: f64,
    saturation: f64,
    pendular_saturation: f64,
    suction_stress_kpa: f64,
    bridges_per_particle: f64,
    mean_fusion_number: f64,
}

/// A run of one bridge model with one fusion rule.
struct Run {
    model: bridge::Model,
    rule: FusionRule,
    states: Vec<StateMeasurement>,
}

fn model_name(m: bridge::Model) -> &'static str {
    match m {
        bridge::Model::YoungLaplace => "young-laplace",
        bridge::Model::Toroidal => "toroidal",
    }
}

fn rule_name(r: FusionRule) -> &'static str {
    match r {
        FusionRule::Linear => "F/(1+m)",
        FusionRule::Binary => "binary",
        FusionRule::None => "none",
    }
}

/// The suction (Pa) at which the toroidal bridge between touching equal spheres of
/// radius [`RADIUS`] reaches filling angle `delta` (rad), θ = 0 (docs/physics.md
/// Eq. 10.9).
pub(super) fn critical_suction(delta: f64, gamma: f64) -> f64 {
    let c = delta.cos();
    let a = (1.0 - c) / c;
    let rho = (delta.sin() + c - 1.0) / c;
    (1.0 / a - 1.0 / rho) * gamma / RADIUS
}

/// Fisher's (1926) closed form of the toroidal bridge between touching equal spheres
/// (θ = 0, gorge method) on a lattice of radius [`RADIUS`]: at filling angle `delta`
/// (rad), the suction Su (Pa) and σ_s (Pa) of the simple-cubic (σ_s = F/(4R²)) or fcc
/// (σ_s = F/(√2 R²)) lattice. In units of R: a* = (1 − cos δ)/cos δ (meridian
/// radius), ρ* = (sin δ + cos δ − 1)/cos δ (neck radius), u* = 1/a* − 1/ρ*,
/// F* = ρ* + u*ρ*²/2, F = 2πγR·F*, Su = u*γ/R (docs/physics.md Eqs. 10.3, 10.6, 10.9).
pub(super) fn fisher(kind: LatticeKind, delta: f64, gamma: f64) -> (f64, f64) {
    let c = delta.cos();
    let a = (1.0 - c) / c;
    let rho = (delta.sin() + c - 1.0) / c;
    let u = 1.0 / a - 1.0 / rho;
    let force = 2.0 * std::f64::consts::PI * gamma * RADIUS * (rho + u * rho * rho / 2.0);
    let area = match kind {
        LatticeKind::SimpleCubic => 4.0 * RADIUS * RADIUS,
        LatticeKind::Fcc => std::f64::consts::SQRT_2 * RADIUS * RADIUS,
    };
    (u * gamma / RADIUS, force / area)
}

/// Fisher's σ_s (Pa) at suction `su` (Pa): the filling angle found by bisection (u*
/// falls as δ grows) between 0.1° and 89°; NaN outside.
fn fisher_at(kind: LatticeKind, su: f64, gamma: f64) -> f64 {
    let (mut lo, mut hi) = (0.1f64.to_radians(), 89f64.to_radians());
    if su > fisher(kind, lo, gamma).0 || su < fisher(kind, hi, gamma).0 {
        return f64::NAN;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if fisher(kind, mid, gamma).0 > su {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    fisher(kind, 0.5 * (lo + hi), gamma).1
}

/// The suction (Pa) at which the Young–Laplace bridge between touching equal spheres of
/// radius [`RADIUS`] reaches filling angle `delta` (rad), θ = 0: bisection in ln u* on
/// the stable bridge at contact (docs/physics.md §10.9).
fn young_laplace_critical_suction(delta: f64, gamma: f64) -> Result<f64> {
    let delta_at = |ln_u: f64| -> Result<f64> {
        let b = bridge::bridge_at_gap(bridge::Model::YoungLaplace, 1.0, 0.0, ln_u.exp(), 0.0)?
            .ok_or_else(|| anyhow::anyhow!("no Young–Laplace bridge at contact"))?;
        Ok(b.delta1)
    };
    let (mut lo, mut hi) = (1e-2f64.ln(), 1e3f64.ln());
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if delta_at(mid)? > delta {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((0.5 * (lo + hi)).exp() * gamma / RADIUS)
}

/// The analytic (suction kPa, S_r, σ_s kPa) of the packing `name` of the reference file.
fn analytic(name: &str) -> Vec<(f64, f64, f64)> {
    let mut rows: Vec<(f64, f64, f64)> = ANALYTIC
        .lines()
        .filter(|l| l.starts_with(name))
        .filter_map(|l| {
            let f: Vec<f64> = l
                .split(',')
                .skip(1)
                .filter_map(|v| v.parse().ok())
                .collect();
            (f.len() == 5).then(|| (f[1], f[2], f[4]))
        })
        .collect();
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    rows
}

/// The states between which Me leaves 0 on drying: (wet side, dry side).
fn jump(states: &[StateMeasurement]) -> Option<(&StateMeasurement, &StateMeasurement)> {
    states
        .windows(2)
        .rev()
        .find(|w| w[0].mean_fusion_number > 0.0 && w[1].mean_fusion_number == 0.0)
        .map(|w| (&w[0], &w[1]))
}

/// Run Fig. 2 (simple cubic) or Fig. 3 (fcc) into `out`.
/// Also returns the steepness of the Young–Laplace, F/(1+m) run's SSCC rise
/// (`rise_ratio`), for the "more moderate" claim of the dispersive samples.
pub(super) fn item(
    out: &Path,
    kind: LatticeKind,
    log: &mut dyn FnMut(&str),
) -> Result<(ItemReport, f64)> {
    let (item, id, name, reference, angle) = match kind {
        LatticeKind::SimpleCubic => (Item::Fig2, "fig2", "cubic", "simple_cubic", 45.0),
        LatticeKind::Fcc => (Item::Fig3, "fig3", "tetrahedral (fcc)", "fcc", 30.0),
    };
    let gamma = bridge::WATER_SURFACE_TENSION;
    // Su = 0 (the wet end), then 0.5–2000 kPa at 12 per decade.
    let decades = (2000.0f64 / 0.5).log10();
    let n = (decades * PER_DECADE as f64).round() as usize;
    let suctions: Vec<f64> = std::iter::once(0.0)
        .chain((0..=n).map(|k| 500.0 * 10f64.powf(k as f64 / PER_DECADE as f64)))
        .collect();
    let mut runs = Vec::new();
    for model in [bridge::Model::YoungLaplace, bridge::Model::Toroidal] {
        for rule in [FusionRule::Linear, FusionRule::Binary] {
            let study = LatticeStudy {
                kind,
                radius: RADIUS,
                suctions: suctions.clone(),
                model,
                fusion: rule,
                cells: 2,
                surface_tension: gamma,
                contact_angle: 0.0,
            };
            let mut cfg = study.config()?;
            cfg.output.vtk = false;
            cfg.output.plots = false;
            cfg.output.checkpoint = false;
            let dir = out.join(id).join(format!(
                "{}-{}",
                model_name(model),
                rule_name(rule).replace('/', "")
            ));
            let outcome = execute(
                &cfg,
                &dir,
                &format!("sscc reproduce {id}"),
                &mut super::Logged(log),
            )?;
            runs.push(Run {
                model,
                rule,
                states: outcome.states,
            });
        }
    }
    let csv_path = out.join(format!("{id}.csv"));
    let mut csv = csv::Writer::from_path(&csv_path)?;
    for r in &runs {
        for s in &r.states {
            csv.serialize(Row {
                model: model_name(r.model),
                fusion: rule_name(r.rule),
                suction_kpa: s.suction_kpa,
                saturation: s.saturation,
                pendular_saturation: s.pendular_saturation,
                suction_stress_kpa: s.suction_stress_kpa,
                bridges_per_particle: s.bridges_per_particle,
                mean_fusion_number: s.mean_fusion_number,
            })?;
        }
    }
    csv.flush()?;

    let exact = analytic(reference);
    let su = "Suction Su (kPa)";
    let mut swcc = Figure::new(
        format!("Fig. {}(a): SWCC, {name} packing, d = 0.02 mm", &id[3..]),
        su,
        "Degree of saturation Sr (-)",
    )
    .log_x();
    let mut sscc = Figure::new(
        format!("Fig. {}(b): SSCC, {name} packing, d = 0.02 mm", &id[3..]),
        su,
        "Suction stress σs (kPa)",
    )
    .log_x();
    for r in &runs {
        let label = format!("{}, {}", model_name(r.model), rule_name(r.rule));
        let pts = |f: fn(&StateMeasurement) -> f64| -> Vec<(f64, f64)> {
            r.states.iter().map(|s| (s.suction_kpa, f(s))).collect()
        };
        if r.rule == FusionRule::Linear {
            // S_r does not depend on the force rule: one curve per model.
            swcc.series.push(Series::new(
                model_name(r.model),
                pts(|s| s.saturation),
                Style::LinePoints,
            ));
        }
        sscc.series.push(Series::new(
            label,
            pts(|s| s.suction_stress_kpa),
            Style::LinePoints,
        ));
    }
    let analytic_label = "analytic, toroidal (pendular)";
    swcc.series.push(Series::new(
        analytic_label,
        exact.iter().map(|r| (r.0, r.1)).collect(),
        Style::Line,
    ));
    let delta_c = f64::to_radians(angle);
    sscc.series.push(Series::new(
        "Fisher (1926) closed form, toroidal (pendular)",
        (0..=200)
            .map(|k| {
                let d = delta_c * (0.02 + 0.98 * k as f64 / 200.0);
                let (su, st) = fisher(kind, d, gamma);
                (su * 1e-3, st * 1e-3)
            })
            .filter(|p| p.0 <= 2000.0)
            .collect(),
        Style::Line,
    ));
    let (fa, fb) = (out.join(format!("{id}a")), out.join(format!("{id}b")));
    swcc.save(&fa)?;
    sscc.save(&fb)?;

    let find = |model, rule| {
        runs.iter()
            .find(|r| r.model == model && r.rule == rule)
            .map(|r| r.states.as_slice())
            .unwrap_or_default()
    };
    let su_c = critical_suction(f64::to_radians(angle), gamma) * 1e-3;
    let mut claims = Vec::new();
    let mut table = String::from(
        "| model | fusion | Me jump between (kPa) | Sr dry → wet side | σs dry side (kPa) | σs at Su = 0 (kPa) |\n|---|---|---|---|---|---|\n",
    );
    for r in &runs {
        let wet = r.states.first();
        if let (Some((w, d)), Some(wet)) = (jump(&r.states), wet) {
            table += &format!(
                "| {} | {} | {} – {} | {} → {} | {} | {} |\n",
                model_name(r.model),
                rule_name(r.rule),
                sig(w.suction_kpa),
                sig(d.suction_kpa),
                sig(d.saturation),
                sig(w.saturation),
                sig(d.suction_stress_kpa),
                sig(wet.suction_stress_kpa)
            );
        }
    }
    let tor = find(bridge::Model::Toroidal, FusionRule::Linear);
    let yl = find(bridge::Model::YoungLaplace, FusionRule::Linear);
    let su_yl = young_laplace_critical_suction(delta_c, gamma)? * 1e-3;
    if let (Some((w, d)), Some((yw, yd))) = (jump(tor), jump(yl)) {
        claims.push(Claim {
            id: format!("{id}-jump"),
            kind: Kind::Validation,
            statement: format!(
                "All the pores instantly fill with water when the critical filling angle is reached, {angle}° for {name} packing."
            ),
            paper: format!("δ = {angle}°: Su = {} kPa for Young–Laplace bridges (the paper's DEM), {} kPa for the torus", sig(su_yl), sig(su_c)),
            paper_curve: None,
            sscc: format!(
                "Young–Laplace: Me leaves 0 between {} and {} kPa, Sr {} → {} in that step; toroidal (beside): between {} and {} kPa, Sr {} → {}",
                sig(yw.suction_kpa),
                sig(yd.suction_kpa),
                sig(yd.saturation),
                sig(yw.saturation),
                sig(w.suction_kpa),
                sig(d.suction_kpa),
                sig(d.saturation),
                sig(w.saturation)
            ),
            definition: format!(
                "frozen periodic lattice, Young–Laplace bridges, {PER_DECADE} suctions per decade: the two consecutive states between which Me becomes > 0; holds when they bracket the suction at which the exact touching bridge reaches δ = {angle}° and the wet side is fully saturated, Sr ≥ {FULL}"
            ),
            tolerance: format!("the path's resolution (one step of 1/{PER_DECADE} decade brackets the suction); \"fill\": Sr ≥ {FULL}"),
            verdict: Verdict::of(yw.suction_kpa <= su_yl && su_yl <= yd.suction_kpa && yw.saturation >= FULL),
        });
        // The force once fused, under both readings: the paper contradicts itself.
        let binary = find(bridge::Model::Toroidal, FusionRule::Binary);
        if let (Some(b0), Some(l0)) = (binary.first(), tor.first()) {
            let pendular = d.suction_stress_kpa;
            claims.push(Claim {
                id: format!("{id}-eliminated"),
                kind: Kind::PaperInternal,
                statement: "… with all the liquid bridges fusing together and eliminating the liquid bridge force (text) — against Eq. 2, F' = F/(1 + m).".into(),
                paper: "text: σs = 0 once every bridge is fused; Eq. 2: F/(1 + m)".into(),
                paper_curve: None,
                sscc: format!(
                    "σs(Su = 0) = {} kPa with the binary rule (the text), {} kPa = {}·σs on the dry side of the jump ({} kPa) with F/(1+m) (Eq. 2); Me = {}",
                    sig(b0.suction_stress_kpa),
                    sig(l0.suction_stress_kpa),
                    sig(l0.suction_stress_kpa / pendular),
                    sig(pendular),
                    sig(l0.mean_fusion_number)
                ),
                definition: "toroidal bridges, frozen lattice, both force readings; both shown, no verdict".into(),
                tolerance: "none: the paper contradicts itself".into(),
                verdict: Verdict::Shown,
            });
        }
        // The pendular branch against Fisher's closed form.
        let worst = tor
            .iter()
            .filter(|s| s.mean_fusion_number == 0.0)
            .filter_map(|s| {
                let a = fisher_at(kind, s.suction_kpa * 1e3, gamma) * 1e-3;
                a.is_finite().then(|| (s.suction_stress_kpa - a).abs() / a)
            })
            .fold(0.0, f64::max);
        claims.push(Claim {
            id: format!("{id}-analytic"),
            kind: Kind::Validation,
            statement: "All of the above phenomenological and quantitative behaviors agree well with the analytical solutions (Wang & Li, 2015a).".into(),
            paper: "agreement with the toroidal analytic solution".into(),
            paper_curve: None,
            sscc: format!("largest relative difference of σs on the pendular branch: {:.2} %", 100.0 * worst),
            definition: format!("toroidal DEM against Fisher's (1926) closed form for touching equal spheres (docs/physics.md Eqs. 10.3, 10.6, 10.9, implemented in this module), every state with Me = 0; holds below {} %", 100.0 * ANALYTIC_TOLERANCE),
            tolerance: "the bridge table's interpolation error (docs/physics.md §2.8) doubled: 1 %".into(),
            verdict: Verdict::of(worst < ANALYTIC_TOLERANCE),
        });
    }
    let rise = rise_ratio(
        &yl.iter()
            .map(|s| (s.suction_kpa, s.suction_stress_kpa))
            .filter(|p| p.0 > 0.0)
            .collect::<Vec<_>>(),
    );
    let notes = vec![format!(
        "Both fusion readings are drawn: the paper's Eq. 2 reduces a fused bridge to F/(1+m) (F/9 at m = 8 on the lattice, so σs keeps a residual once flooded), while its text says fusion eliminates the force (the binary rule of Yade). S_r is the same under both: it depends on Me, not on the forces. With the default reference (a probe at Su = 0), MaxMe is the lattice's Me at Su = 0."
    )];
    Ok((ItemReport {
        item,
        title: format!("Fig. {}: SWCC and SSCC of {name} packing", &id[3..]),
        caption: format!(
            "Fig. {}. SWCC (a) and SSCC (b) of {name} granular packing with a diameter of 0.02 mm, where Sr is saturation and Su is suction.",
            &id[3..]
        ),
        statements: vec![
            "For high suction (low water content), the liquid bridges separate from each other. Rising water content reduces suction. The suction stress decreases also.".into(),
            "All the pores instantly fill with water until the critical filling angle is reached, 45° for cubic packing and 30° for tetrahedral packing, with all the liquid bridges fusing together and eliminating the liquid bridge force.".into(),
        ],
        figures: vec![relative(out, &fa), relative(out, &fb)],
        data: vec![relative(out, &csv_path)],
        table,
        claims,
        notes,
        summary: String::new(),
        seconds: 0.0,
        run_seconds: 0.0,
    }, rise))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn critical_suctions_of_the_lattices() {
        // docs/physics.md Eqs. 10.5 and §10.7: 5.148 kPa at 45°, 29.83 kPa at 30°.
        let g = bridge::WATER_SURFACE_TENSION;
        assert!((critical_suction(45f64.to_radians(), g) - 5148.0).abs() < 1.0);
        assert!((critical_suction(30f64.to_radians(), g) - 29830.0).abs() < 10.0);
    }

    #[test]
    fn fisher_closed_form_at_the_critical_angles() {
        // Fisher (1926), docs/physics.md Eqs. 10.5 and §10.7: simple cubic at 45°:
        // Su = γ/(√2 R) = 5.148 kPa, σs = 8.086 kPa; fcc at 30°: 29.83 kPa, 25.51 kPa.
        let g = bridge::WATER_SURFACE_TENSION;
        let (su, st) = fisher(LatticeKind::SimpleCubic, 45f64.to_radians(), g);
        assert!((su - g / (std::f64::consts::SQRT_2 * RADIUS)).abs() < 1e-9 * su);
        assert!((st - 8086.0).abs() < 1.0, "{st}");
        let (su, st) = fisher(LatticeKind::Fcc, 30f64.to_radians(), g);
        assert!((su - 29830.0).abs() < 10.0, "{su}");
        assert!((st - 25510.0).abs() < 10.0, "{st}");
        // High suction: F* → 1, σs → πγ/(2R) = 11.435 kPa (Eq. 10.8).
        let st = fisher_at(LatticeKind::SimpleCubic, 1e9, g);
        assert!(
            (st / (std::f64::consts::PI * g / (2.0 * RADIUS)) - 1.0).abs() < 0.01,
            "{st}"
        );
    }

    #[test]
    fn analytic_curves_load() {
        for name in ["simple_cubic", "fcc"] {
            let rows = analytic(name);
            assert!(rows.len() > 20, "{name}: {}", rows.len());
        }
    }
}
