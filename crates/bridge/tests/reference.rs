//! Every row of reference/bridges-young-laplace.csv (an independent RK4 solver, about
//! four significant digits): δ within 0.02°, F* and V* within 0.2 % (or the reference's
//! own rounding where it prints fewer digits), rupture gaps to the printed digits.
//!
//! At the fold D*(δ1) is flat, so the reference's fold angle is only known to its
//! rounding, while F* and V* move with δ1 at first order there (at u* = 100 a 0.005°
//! shift moves F* by 0.35 %). For rupture rows F* and V* are therefore checked on our
//! solution curve at the filling angles that round to the reference's δ1 (the reference
//! row lies on our curve), and separately, more loosely, at our own fold.

use bridge::{Bridge, Model, bridge_at_gap, profile::young_laplace, rupture};

#[derive(Debug, serde::Deserialize)]
struct Row {
    kind: String,
    r: f64,
    contact_angle_deg: f64,
    u_star: f64,
    gap_star: f64,
    delta1_deg: String,
    delta2_deg: f64,
    force_star: String,
    volume_star: String,
}

fn rows() -> Vec<Row> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../reference/bridges-young-laplace.csv"
    );
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(path)
        .expect("reference CSV");
    rdr.deserialize().map(|r| r.expect("row")).collect()
}

fn num(text: &str) -> f64 {
    text.parse().expect("number")
}

/// Half a unit in the last printed digit of `text`, absolute (e.g. 5.6e-6 → 5e-8).
fn half_unit(text: &str) -> f64 {
    let (mantissa, exp) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], text[i + 1..].parse::<i32>().expect("exponent")),
        None => (text, 0),
    };
    let decimals = mantissa.find('.').map_or(0, |i| mantissa.len() - i - 1) as i32;
    0.5 * 10f64.powi(exp - decimals)
}

/// 0.2 %, or the reference's own rounding where it prints fewer digits than that needs.
fn tolerance(text: &str) -> f64 {
    (half_unit(text) / num(text).abs()).max(2e-3)
}

/// Relative distance of `x` from the interval spanned by `a` and `b` (0 inside).
fn outside(x: f64, a: f64, b: f64) -> f64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    ((lo - x).max(x - hi)).max(0.0) / x.abs()
}

fn solve(row: &Row) -> Bridge {
    let theta = row.contact_angle_deg.to_radians();
    match row.kind.as_str() {
        "contact" => bridge_at_gap(Model::YoungLaplace, row.r, theta, row.u_star, 0.0)
            .expect("solver")
            .expect("a bridge at contact"),
        "rupture" => rupture(Model::YoungLaplace, row.r, theta, row.u_star).expect("solver"),
        k => panic!("unknown kind {k}"),
    }
}

#[test]
fn every_reference_row() {
    let rows = rows();
    assert_eq!(rows.len(), 31);
    let mut worst = [0.0f64; 6]; // δ, F* contact, V* contact, F* on curve, V* on curve, drift
    let mut fold = [0.0f64; 2]; // F*, V* at our own fold against the reference
    for row in &rows {
        let b = solve(row);
        let theta = row.contact_angle_deg.to_radians();
        let (f_ref, v_ref, d1_ref) = (
            num(&row.force_star),
            num(&row.volume_star),
            num(&row.delta1_deg),
        );
        let dd1 = (b.delta1.to_degrees() - d1_ref).abs();
        let dd2 = (b.delta2.to_degrees() - row.delta2_deg).abs();
        let ef = (b.force_star / f_ref - 1.0).abs();
        let ev = (b.volume_star / v_ref - 1.0).abs();
        let (tf, tv) = (tolerance(&row.force_star), tolerance(&row.volume_star));
        println!(
            "{} r={} θ={} u*={}: δ1 {:.4} ({}) δ2 {:.4} ({}) F* {:.6} ({}) V* {:.6e} ({}) D* {:.5} ({}) drift {:.1e}",
            row.kind,
            row.r,
            row.contact_angle_deg,
            row.u_star,
            b.delta1.to_degrees(),
            row.delta1_deg,
            b.delta2.to_degrees(),
            row.delta2_deg,
            b.force_star,
            row.force_star,
            b.volume_star,
            row.volume_star,
            b.gap_star,
            row.gap_star,
            b.drift
        );
        if row.kind == "rupture" && dd1.max(dd2) > 0.02 {
            // Ill-conditioned fold: accept only if the reference angle is a maximiser of
            // D* on our curve to 1e-5 relative, far below the 4 digits the reference resolves.
            let at_ref = young_laplace(row.r, theta, row.u_star, d1_ref.to_radians()).unwrap();
            let flat = b.gap_star - at_ref.gap_star;
            println!(
                "  reference fold angle {d1_ref}° is {dd1:.3}° from ours; D* there is {flat:.1e} below the fold"
            );
            assert!(
                dd1.max(dd2) <= 0.05 && flat <= 1e-5 * b.gap_star,
                "δ off by {dd1}°, {dd2}° in {row:?}"
            );
        } else {
            assert!(
                dd1 <= 0.02 && dd2 <= 0.02,
                "δ off by {dd1}°, {dd2}° in {row:?}"
            );
            worst[0] = worst[0].max(dd1).max(dd2);
        }
        assert!(b.drift <= 1e-8, "drift {}", b.drift);
        worst[5] = worst[5].max(b.drift);
        if row.kind == "contact" {
            assert!(b.gap_star.abs() < 1e-10);
            assert!(ef <= tf, "F* off by {ef} (tolerance {tf}) in {row:?}");
            assert!(ev <= tv, "V* off by {ev} (tolerance {tv}) in {row:?}");
            worst[1] = worst[1].max(ef);
            if tv <= 2e-3 {
                worst[2] = worst[2].max(ev);
            }
        } else {
            let dg = (b.gap_star - row.gap_star).abs();
            assert!(
                dg <= half_unit(&format!("{}", row.gap_star)) + 1e-6,
                "D*_rupt {} vs {}",
                b.gap_star,
                row.gap_star
            );
            let h = half_unit(&row.delta1_deg).to_radians();
            let lo = young_laplace(row.r, theta, row.u_star, d1_ref.to_radians() - h).unwrap();
            let hi = young_laplace(row.r, theta, row.u_star, d1_ref.to_radians() + h).unwrap();
            let cf = outside(f_ref, lo.force_star, hi.force_star);
            let cv = outside(v_ref, lo.volume_star, hi.volume_star);
            assert!(
                cf <= tf,
                "F* {f_ref} is {cf} from our curve at δ1 = {d1_ref}° ± rounding"
            );
            assert!(
                cv <= tv,
                "V* {v_ref} is {cv} from our curve at δ1 = {d1_ref}° ± rounding"
            );
            // At our own fold: within 0.6 % (the reference's fold-angle scatter, see top).
            assert!(
                ef <= 6e-3 && ev <= tv.max(6e-3),
                "at the fold F* {ef}, V* {ev} in {row:?}"
            );
            worst[3] = worst[3].max(cf);
            worst[4] = worst[4].max(cv);
            fold[0] = fold[0].max(ef);
            fold[1] = fold[1].max(ev);
        }
    }
    println!(
        "max |Δδ| = {:.4}° (well-conditioned rows); contact rows: max rel F* {:.2e}, V* {:.2e} (rows printed to 0.2 %); rupture rows on our curve: F* {:.2e}, V* {:.2e}; at our fold F* {:.2e}, V* {:.2e}; max drift {:.1e}",
        worst[0], worst[1], worst[2], worst[3], worst[4], fold[0], fold[1], worst[5]
    );
}
