//! The model commands through the `sscc` binary: fit, strength, soils, chi, plot-soils.

use serde_json::Value;
use std::path::Path;

mod support;
use support::{json, sscc};

/// A states.csv-like table (extra text and boolean columns included) of sample B's
/// hyperbola a = 3.3, b = 0.022/kPa and a van Genuchten SWCC α = 0.1/kPa, n = 1.8, with a
/// deterministic ±1.5 % relative perturbation 0.015·sin(1.7i + 0.3).
fn write_states(path: &Path) {
    let mut text =
        String::from("state,direction,suction_kpa,saturation,suction_stress_kpa,chi,converged\n");
    for i in 0..25 {
        let su = 0.5 * 4000f64.powf(i as f64 / 24.0);
        let e = 0.015 * (1.7 * i as f64 + 0.3).sin();
        let ss = su / (3.3 + 0.022 * su) * (1.0 + e);
        let sr = (1.0 + (0.1 * su).powf(1.8)).powf(-(1.0 - 1.0 / 1.8)) * (1.0 - e);
        text += &format!("{i},drying,{su},{sr},{ss},{},true\n", ss / su);
    }
    std::fs::write(path, text).unwrap();
}

fn check_param(v: &Value, name: &str, truth: f64, rel_tol: f64) {
    let p = v["parameters"][name].as_f64().unwrap();
    let se = v["std_errors"][name].as_f64().unwrap();
    assert!(
        (p - truth).abs() < 4.0 * se,
        "{name}: {p} ± {se} vs {truth}"
    );
    assert!(
        ((p - truth) / truth).abs() < rel_tol,
        "{name}: {p} vs {truth}"
    );
}

#[test]
fn fit_json_recovers_the_hyperbola_and_the_swcc() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("states.csv");
    write_states(&data);
    let d = data.to_str().unwrap();
    let plot = dir.path().join("plots/fit.png");
    let v = json(&sscc(&[
        "fit",
        d,
        "--model",
        "hyperbolic",
        "--json",
        "--plot",
        plot.to_str().unwrap(),
    ]));
    assert_eq!(v["model"], "hyperbolic");
    assert_eq!(v["n_points"], 25);
    check_param(&v, "a", 3.3, 0.03);
    check_param(&v, "b_per_kpa", 0.022, 0.03);
    assert!(v["r2"].as_f64().unwrap() > 0.999);
    assert_eq!(v["warnings"].as_array().unwrap().len(), 0);
    assert!(plot.exists() && plot.with_extension("svg").exists());

    let v = json(&sscc(&["fit", d, "--model", "van-genuchten", "--json"]));
    assert_eq!(v["y_column"], "saturation");
    check_param(&v, "alpha_per_kpa", 0.1, 0.03);
    check_param(&v, "n", 1.8, 0.03);

    // The same SWCC with the residual fitted: it must come out near 0 with the same α, n.
    let v = json(&sscc(&[
        "fit",
        d,
        "--model",
        "van-genuchten",
        "--fit-residual",
        "--filter",
        "direction=drying",
        "--json",
    ]));
    check_param(&v, "alpha_per_kpa", 0.1, 0.05);
    check_param(&v, "n", 1.8, 0.05);
    assert!(v["parameters"]["s_res"].as_f64().unwrap() < 0.01, "{v}");
}

#[test]
fn weights_column_is_used() {
    // y = Su/(1 + 0.01·Su) exactly, plus one wild point with weight 0: the fit must be
    // exact (a = 1, b = 0.01 within 1e-6) and count 8 points.
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("w.csv");
    let mut text = String::from("suction_kpa,suction_stress_kpa,w\n");
    for i in 0..8 {
        let su = 2f64.powi(i) * 10.0;
        text += &format!("{su},{},1\n", su / (1.0 + 0.01 * su));
    }
    text += "50,500,0\n";
    std::fs::write(&data, text).unwrap();
    let v = json(&sscc(&[
        "fit",
        data.to_str().unwrap(),
        "--model",
        "hyperbolic",
        "--weights",
        "w",
        "--json",
    ]));
    assert_eq!(v["n_points"], 8);
    assert!(
        (v["parameters"]["a"].as_f64().unwrap() - 1.0).abs() < 1e-6,
        "{v}"
    );
    assert!(
        (v["parameters"]["b_per_kpa"].as_f64().unwrap() - 0.01).abs() < 1e-8,
        "{v}"
    );
}

#[test]
fn bad_cell_and_short_file_exit_2_naming_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.csv");
    std::fs::write(
        &bad,
        "suction_kpa,suction_stress_kpa\n1,0.3\n2,0.5\n3,abc\n4,1.0\n",
    )
    .unwrap();
    let out = sscc(&["fit", bad.to_str().unwrap(), "--model", "hyperbolic"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("line 4") && err.contains("abc"), "{err}");

    let short = dir.path().join("short.csv");
    std::fs::write(&short, "suction_kpa,suction_stress_kpa\n1,0.3\n2,0.5\n").unwrap();
    let out = sscc(&["fit", short.to_str().unwrap(), "--model", "hyperbolic"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("at least 3"));

    let out = sscc(&["strength", "--soil", "kaolin", "--suction", "100kPa"]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "kaolin has no c', φ' in the paper"
    );
}

#[test]
fn strength_of_glacial_till_at_500_kpa() {
    // σ_s = 500/(1 + 1.67e-3·500) = 272.48 kPa; τ = 10 + 272.48·tan 25.5° = 139.97 kPa.
    let v = json(&sscc(&[
        "strength",
        "--soil",
        "glacial-till",
        "--suction",
        "500kPa",
        "--json",
    ]));
    assert!((v["suction_stress_kpa"].as_f64().unwrap() - 272.48).abs() < 0.005);
    assert!((v["tau_kpa"].as_f64().unwrap() - 139.97).abs() < 0.005);
    assert!((v["tau_extended_mc_kpa"].as_f64().unwrap() - 139.97).abs() < 0.005);
    let tan_b = v["tan_phi_b"].as_f64().unwrap();
    assert!((tan_b - 25.5f64.to_radians().tan() / 1.835).abs() < 1e-9);

    // The same soil from explicit parameters, a list of suctions with one unit.
    let v = json(&sscc(&[
        "strength",
        "--c-prime",
        "10kPa",
        "--phi-prime",
        "25.5deg",
        "--b",
        "1.67e-3",
        "--suction",
        "0,500kPa",
        "--json",
    ]));
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert!((rows[0]["tau_kpa"].as_f64().unwrap() - 10.0).abs() < 1e-12);
    assert!((rows[1]["tau_kpa"].as_f64().unwrap() - 139.97).abs() < 0.005);
}

#[test]
fn soils_lists_the_three_tables() {
    let v = json(&sscc(&["soils", "--json"]));
    let sets = v.as_array().unwrap();
    assert_eq!(sets.len(), 13);
    let madrid = sets.iter().find(|s| s["name"] == "madrid-clay").unwrap();
    assert_eq!(madrid["strength"]["phi_prime_deg"], 38.4);
    assert_eq!(madrid["sscc"]["b_per_kpa"], 1.92e-3);
}

#[test]
fn chi_table_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("states.csv");
    write_states(&data);
    let out = sscc(&["chi", data.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(dir.path().join("chi.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "suction_kpa,saturation,suction_stress_kpa,chi_dem,chi_theory1,chi_theory2"
    );
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        assert!((v[3] - v[2] / v[0]).abs() < 1e-12 * v[3].abs().max(1.0));
        let sr = v[1].clamp(0.0, 1.0);
        assert!((v[4] - sr).abs() < 1e-12 && (v[5] - sr.powi(3)).abs() < 1e-12);
    }
    assert!(dir.path().join("chi.png").exists() && dir.path().join("chi.svg").exists());
}

#[test]
fn plot_soils_writes_the_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = sscc(&["plot-soils", "--out", dir.path().to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for stem in [
        "fig12_13_dem_sscc",
        "fig14_sscc_real_soils",
        "fig17_glacial_till_strength",
        "fig18_red_silt_madrid_clay_strength",
    ] {
        for ext in ["png", "svg"] {
            let p = dir.path().join(format!("{stem}.{ext}"));
            assert!(
                std::fs::metadata(&p).unwrap().len() > 1000,
                "{}",
                p.display()
            );
        }
    }
}

#[test]
fn drying_and_wetting_rows_fitted_together_are_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("states.csv");
    write_states(&data);
    // The last five rows become a wetting branch.
    let text = std::fs::read_to_string(&data).unwrap();
    let n = text.lines().count();
    let mixed: String = text
        .lines()
        .enumerate()
        .map(|(k, l)| {
            if k + 5 >= n {
                l.replace(",drying,", ",wetting,")
            } else {
                l.to_string()
            }
        })
        .map(|l| l + "\n")
        .collect();
    std::fs::write(&data, mixed).unwrap();
    let d = data.to_str().unwrap();
    let v = json(&sscc(&["fit", d, "--model", "hyperbolic", "--json"]));
    let warned = v["warnings"].as_array().unwrap().iter().any(|w| {
        w.as_str()
            .unwrap()
            .contains("drying and wetting branches are fitted together")
    });
    assert!(warned, "{v}");
    // Filtered to one branch: no such warning, and only the drying rows are fitted.
    let v = json(&sscc(&[
        "fit",
        d,
        "--model",
        "hyperbolic",
        "--filter",
        "direction=drying",
        "--json",
    ]));
    assert_eq!(v["n_points"], 20);
    assert!(
        !v["warnings"].to_string().contains("fitted together"),
        "{v}"
    );
}
