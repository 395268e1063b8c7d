//! Tables 2–3 and Figs. 14, 17–18: the paper's hyperbolic SSCC and its strength formula
//! for the real soils of the literature, from the paper's fitted parameters (the
//! laboratory points it fitted are not in the repository and are not reproduced).

use std::path::Path;

use anyhow::Result;
use models::{SuctionStressModel, find_soil};

use super::{Claim, Item, ItemReport, Kind, Verdict, relative, sig};
use crate::plot::Figure;
use crate::soil_figures::{
    FIG17_SOILS, FIG18_SOILS, fig14, strength_figure, strength_gain, table2_soils,
};

/// χ = σs/Su at which the hyperbola counts as departed from Terzaghi's χ = 1.
const TERZAGHI_CHI: f64 = 0.9;
/// The suction range of Fig. 14 (kPa), against which "a very narrow range" is judged.
const FIG14_RANGE_KPA: f64 = 1000.0;
/// The suction (kPa) up to which Fig. 18's "drastic and nonlinear" variation is stated.
const STRENGTH_SU_KPA: f64 = 500.0;
/// Net stress of the strength curves (kPa): the strength gain of Eq. 8 does not depend
/// on it.
const NET_STRESS_KPA: f64 = 0.0;

/// The note every item of this module carries.
const NO_LAB_DATA: &str = "The laboratory points the paper fitted (Blight 1967, Escario & Sáez 1986, Cui & Delage 1993, Khalili & Khabbaz 1998, Gan et al. 1988, Escario 1989) are not in the repository: the curves are the paper's tables evaluated, and the paper's agreement with experiment is not checked here.";

/// Save `fig` as `stem` (PNG, SVG) and its series as `stem.csv` (series, x, y).
fn save(out: &Path, stem: &str, fig: &Figure) -> Result<String> {
    let p = out.join(stem);
    fig.save(&p)?;
    let mut csv = csv::Writer::from_path(out.join(format!("{stem}.csv")))?;
    csv.write_record(["series", &fig.x_label, &fig.y_label])?;
    for s in &fig.series {
        for (x, y) in &s.points {
            csv.write_record([s.name.clone(), x.to_string(), y.to_string()])?;
        }
    }
    csv.flush()?;
    Ok(relative(out, &p))
}

/// Table 2 and Fig. 14: the four real soils' hyperbolas against Terzaghi's σs = Su.
pub(super) fn table2(out: &Path) -> Result<ItemReport> {
    let figures = vec![save(out, "fig14", &fig14())?];
    let mut table = String::from(
        "| soil | source | a | b (10⁻³/kPa) | 1/b (kPa) | σs within 10 % of Su up to (kPa) |\n|---|---|---|---|---|---|\n",
    );
    let mut ranges = Vec::new();
    for s in table2_soils() {
        // χ = 1/(a + b·Su) = TERZAGHI_CHI at Su = (1/χ − a)/b.
        let su = (1.0 / TERZAGHI_CHI - s.sscc.a) / s.sscc.b_per_kpa;
        table += &format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            s.label,
            s.reference,
            s.sscc.a,
            sig(s.sscc.b_per_kpa * 1e3),
            sig(s.sscc.asymptote_kpa()),
            sig(su)
        );
        ranges.push((s.label, su));
    }
    let claims = vec![Claim {
        id: "table2-terzaghi-narrow".into(),
        statement: "The proposed SSCC model coincides with Terzaghi's classical effective stress theory in a very narrow range close to saturation at low suction.".into(),
        paper: "a very narrow range near Su = 0".into(),
        sscc: ranges
            .iter()
            .map(|(n, su)| format!("{n} {} kPa", sig(*su)))
            .collect::<Vec<_>>()
            .join(", "),
        definition: format!(
            "largest Su at which the paper's hyperbola (Table 2) keeps σs/Su ≥ {TERZAGHI_CHI}; holds when it is below 10 % of Fig. 14's 0–{FIG14_RANGE_KPA} kPa for every soil"
        ),
        kind: Kind::Validation,
        paper_curve: None,
        tolerance: format!("ours: \"very narrow\" has no number; a tenth of Fig. 14's range, and χ ≥ {TERZAGHI_CHI} as \"coincides\""),
        verdict: Verdict::of(ranges.iter().all(|(_, su)| *su < 0.1 * FIG14_RANGE_KPA)),
    }];
    Ok(ItemReport {
        item: Item::Table2,
        title: "Table 2 and Fig. 14: the SSCC model of four real soils".into(),
        caption: "Table 2. SSCC model data for four real soils from the literature. Fig. 14. SSCC model predictions for four real soils and Terzaghi's effective stress.".into(),
        statements: vec![
            "For limited data in a limited suction range, the predictions of the proposed SSCC model agree well with experiment.".into(),
            "The proposed SSCC model coincides with Terzaghi's classical effective stress theory in a very narrow range close to saturation at low suction.".into(),
        ],
        figures,
        data: vec!["fig14.csv".into()],
        table,
        claims,
        notes: vec![
            NO_LAB_DATA.into(),
            "With a = 1 every curve starts on Terzaghi's line (slope 1/a = 1); how far it stays there is set by b alone.".into(),
        ],
        summary: String::new(),
        seconds: 0.0,
        run_seconds: 0.0,
    })
}

/// Table 3 and Figs. 17–18: Eq. 8 with the paper's SSCCs against Eq. 7 with a
/// constant φ^b, for compacted glacial till, red silt and Madrid clay.
pub(super) fn table3(out: &Path) -> Result<ItemReport> {
    let net = NET_STRESS_KPA;
    let figures = vec![
        save(
            out,
            "fig17",
            &strength_figure("Fig. 17: compacted glacial till", &FIG17_SOILS, net),
        )?,
        save(
            out,
            "fig18",
            &strength_figure("Fig. 18: red silt and Madrid clay", &FIG18_SOILS, net),
        )?,
    ];
    let su = STRENGTH_SU_KPA;
    let mut table = format!(
        "| soil | source | c' (kPa) | φ' (°) | a | b (10⁻³/kPa) | τ at Su = 0 (kPa) | τ at {su} kPa, Eq. 8 | Eq. 7, constant φb | Eq. 7 − Eq. 8 |\n|---|---|---|---|---|---|---|---|---|---|\n"
    );
    let mut gains = Vec::new();
    let mut excess = Vec::new();
    for name in FIG17_SOILS.iter().chain(&FIG18_SOILS) {
        let s = find_soil(name).expect("built-in soil");
        let mc = s.strength.expect("Table 3 soil has strength parameters");
        let tan_phi_b0 = mc.tan_phi() / s.sscc.a;
        let tau0 = mc.tau_sscc(net, 0.0);
        let tau8 = mc.tau_sscc(net, s.sscc.suction_stress(su));
        let tau7 = mc.tau_extended(net, su, tan_phi_b0);
        table += &format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            s.label,
            s.reference,
            mc.c_prime_kpa,
            mc.phi_prime_deg,
            s.sscc.a,
            sig(s.sscc.b_per_kpa * 1e3),
            sig(tau0),
            sig(tau8),
            sig(tau7),
            sig(tau7 - tau8)
        );
        gains.push((s.label, strength_gain(name, su)));
        excess.push((s.label, (tau7 - tau8) / (tau8 - tau0)));
    }
    let text = |v: &[(&str, f64)], unit: &str| {
        v.iter()
            .map(|(n, x)| format!("{n} {}{unit}", sig(*x)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let till = gains[0].1;
    let claims = vec![
        Claim {
            id: "table3-till-moderate".into(),
            statement: "The variation of strength versus suction for compact glacial till in Fig. 17 is moderate. In contrast, the variation for red silt and Madrid clay in Fig. 18 is drastic and nonlinear for suction between 0 and 500 kPa.".into(),
            paper: "till moderate; red silt, Madrid clay drastic".into(),
            sscc: format!("τ(500 kPa) − τ(0) by Eq. 8: {}", text(&gains, " kPa")),
            definition: "strength gain σs(500 kPa)·tan φ' of Eq. 8 with Table 3; holds when the till's is the smallest".into(),
            kind: Kind::Validation,
            paper_curve: None,
            tolerance: "none needed: an order between values".into(),
            verdict: Verdict::of(gains[1..].iter().all(|(_, g)| *g > till)),
        },
        Claim {
            id: "table3-beyond-extended-mc".into(),
            statement: "This is beyond the capability of extended Mohr–Coulomb theory.".into(),
            paper: "Eq. 7 cannot follow".into(),
            sscc: format!(
                "Eq. 7 with the constant φb = arctan(tan φ'/a) overshoots Eq. 8's gain at 500 kPa by {}",
                text(&excess, "×")
            ),
            definition: "(τ_Eq7 − τ_Eq8)/(τ_Eq8 − τ(0)) at 500 kPa, φb from the SSCC's initial slope; holds when above 0.2 for every soil".into(),
            kind: Kind::Validation,
            paper_curve: None,
            tolerance: "ours: \"beyond the capability\" has no number; an overshoot of a fifth of Eq. 8's gain".into(),
            verdict: Verdict::of(excess.iter().all(|(_, e)| *e > 0.2)),
        },
    ];
    Ok(ItemReport {
        item: Item::Table3,
        title: "Table 3 and Figs. 17–18: strength of three real soils by Eq. 8".into(),
        caption: "Table 3. Strength model data for three real soils from the literature. Fig. 17. Strength of compact glacial till predicted by SSCC-based theory. Fig. 18. Strength of red silt and Madrid clay predicted by SSCC-based theory.".into(),
        statements: vec![
            "The strength-versus-suction curves in Figs. 17 and 18 agree well with experiment.".into(),
            "The variation of strength versus suction for compact glacial till in Fig. 17 is moderate. In contrast, the variation for red silt and Madrid clay in Fig. 18 is drastic and nonlinear for suction between 0 and 500 kPa. This is beyond the capability of extended Mohr–Coulomb theory.".into(),
        ],
        figures,
        data: vec!["fig17.csv".into(), "fig18.csv".into()],
        table,
        claims,
        notes: vec![
            NO_LAB_DATA.into(),
            format!("Net stress {NET_STRESS_KPA} kPa (the paper does not give the tests' net stress; Eq. 8's gain with suction does not depend on it)."),
        ],
        summary: String::new(),
        seconds: 0.0,
        run_seconds: 0.0,
    })
}
