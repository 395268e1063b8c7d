//! `sscc bridge` and `sscc capillary-files` through the built binary: JSON output against
//! the reference values, SI units, and exit code 2 with one line for bad input.

mod support;
use support::{json_of, sscc};

fn num(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing in {v}"))
}

#[test]
fn json_at_contact_matches_the_reference() {
    // Reference row: r = 2, θ = 0, u* = 10, D* = 0: δ1 34.32°, δ2 17.73°, F* 0.5563, V* 0.010693.
    let v = json_of(&[
        "bridge",
        "--radius-ratio",
        "2",
        "--contact-angle",
        "0",
        "--suction-star",
        "10",
        "--gap-star",
        "0",
        "--json",
    ]);
    assert_eq!(v["exists"], true);
    assert_eq!(v["model"], "young-laplace");
    assert!((num(&v, "delta1_deg") - 34.32).abs() < 0.02);
    assert!((num(&v, "delta2_deg") - 17.73).abs() < 0.02);
    assert!((num(&v, "force_star") / 0.5563 - 1.0).abs() < 2e-3);
    assert!((num(&v, "volume_star") / 0.010693 - 1.0).abs() < 2e-3);
    // Reference rupture gap at r = 2, u* = 10: 0.0798.
    assert!((num(&v, "rupture_gap_star") - 0.0798).abs() < 5e-5);
    assert!(num(&v, "drift") <= 1e-8);
    let area = num(&v, "area_star");
    assert!((area - 2.0 * num(&v, "nn11_star") - num(&v, "nn33_star")).abs() < 1e-12 * area);
    assert!(num(&v, "neck_radius_star") > 0.0);
    assert_eq!(num(&v, "gap_star"), 0.0);
}

#[test]
fn json_beyond_rupture_has_no_bridge() {
    let v = json_of(&[
        "bridge",
        "--radius-ratio",
        "1",
        "--suction-star",
        "1",
        "--gap-star",
        "0.3",
        "--json",
    ]);
    assert_eq!(v["exists"], false);
    assert!(v["force_star"].is_null());
    // Reference: D*_rupt(r = 1, u* = 1) = 0.2811.
    assert!((num(&v, "rupture_gap_star") - 0.2811).abs() < 5e-5);
}

#[test]
fn si_form_scales_by_the_larger_radius() {
    // R1 = 0.01 mm, R2 = 0.02 mm, Su = 3.64 kPa → u* = Su·R2/γ = 1; D = 0 → reference
    // r = 2, u* = 1: F* 0.4741, V* 0.08228.
    let v = json_of(&[
        "bridge",
        "--radius1",
        "0.02mm",
        "--radius2",
        "0.01mm",
        "--suction",
        "3.64kPa",
        "--gap",
        "-0.001mm",
        "--json",
    ]);
    assert!((num(&v, "radius_ratio") - 2.0).abs() < 1e-12);
    assert!((num(&v, "suction_star") - 1.0).abs() < 1e-12);
    let (f, vol) = (num(&v, "force_star"), num(&v, "volume_star"));
    assert!((f / 0.4741 - 1.0).abs() < 2e-3 && (vol / 0.08228 - 1.0).abs() < 2e-3);
    let r2 = 0.02e-3;
    assert!(
        (num(&v, "force_n") / (f * 2.0 * std::f64::consts::PI * 0.0728 * r2) - 1.0).abs() < 1e-12
    );
    assert!((num(&v, "volume_m3") / (vol * r2 * r2 * r2) - 1.0).abs() < 1e-12);
}

#[test]
fn toroidal_model_and_readable_table() {
    let v = json_of(&[
        "bridge",
        "--model",
        "toroidal",
        "--radius-ratio",
        "1",
        "--suction-star",
        "0.7071067811865476",
        "--gap-star",
        "0",
        "--json",
    ]);
    assert!((num(&v, "delta1_deg") - 45.0).abs() < 1e-6);
    let out = sscc(&[
        "bridge",
        "--radius-ratio",
        "1",
        "--suction-star",
        "1",
        "--gap-star",
        "0.1",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("force F*") && text.contains("°"), "{text}");
}

/// Bad input: exit code 2 and one line on stderr that names the argument.
fn rejects(args: &[&str], flag: &str) {
    let out = sscc(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains(flag), "{err} should name {flag}");
}

#[test]
fn bad_input_exits_with_code_2() {
    let base = [
        "bridge",
        "--radius-ratio",
        "1",
        "--suction-star",
        "1",
        "--gap-star",
        "0",
    ];
    let with = |i: usize, v: &'static str| {
        let mut a = base.to_vec();
        a[i] = v;
        a
    };
    rejects(&with(2, "0.5"), "--radius-ratio");
    rejects(&with(4, "-1"), "--suction-star");
    rejects(&with(4, "inf"), "--suction-star");
    rejects(&with(6, "abc"), "--gap-star");
    rejects(
        &[&base[..], &["--contact-angle", "80"]].concat(),
        "--contact-angle",
    );
    rejects(&[&base[..], &["--model", "circle"]].concat(), "--model");
    rejects(&base[..5], "--gap-star");
    // The SI form: a bad unit, a negative suction, a missing radius.
    let si = |suction: &'static str, r2: bool| {
        let mut a = vec!["bridge", "--radius1", "0.01mm"];
        if r2 {
            a.extend(["--radius2", "0.01mm"]);
        }
        a.extend(["--suction", suction, "--gap", "0"]);
        a
    };
    rejects(&si("10kPz", true), "--suction");
    rejects(&si("-1kPa", true), "--suction");
    rejects(&si("1kPa", false), "--radius2");
    rejects(&["capillary-files"], "--out");
    rejects(
        &["capillary-files", "--out", "x", "--radius-ratios", "1,0.9"],
        "--radius-ratios",
    );
    rejects(
        &["capillary-files", "--out", "x", "--contact-angle", "95"],
        "--contact-angle",
    );
}

#[test]
fn capillary_files_small_set() {
    let dir = tempfile::tempdir().unwrap();
    let out = sscc(&[
        "capillary-files",
        "--out",
        dir.path().to_str().unwrap(),
        "--contact-angle",
        "20",
        "--radius-ratios",
        "1,1.5",
        "--gaps",
        "10",
        "--suctions",
        "30",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for name in ["M(r=1)", "M(r=1.5)"] {
        let text = std::fs::read_to_string(dir.path().join(name)).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some(&name[4..name.len() - 1]));
        assert_eq!(lines.next(), Some("10"));
        let head: Vec<&str> = lines.next().unwrap().split('\t').collect();
        assert_eq!(head[0], "30");
        let row: Vec<f64> = lines
            .next()
            .unwrap()
            .split('\t')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(row.len(), 8);
        assert_eq!((row[0], row[1]), (0.0, 0.0));
        if name == "M(r=1)" {
            // Touching equal spheres at θ = 20°, u* = 0: δ1 = δ2 in degrees.
            assert!((row[4] - row[5]).abs() < 1e-9 && row[4] > 20.0 && row[4] < 60.0);
        }
    }
}
