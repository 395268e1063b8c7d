//! `sscc pack` and `sscc bench` end to end: outputs, and exit code 2 on bad input.

use std::path::Path;

mod support;
use support::{fails_with_2, json, sscc};

fn pack(dir: &Path, extra: &[&str]) -> (std::path::PathBuf, serde_json::Value) {
    let file = dir.join("packing.txt");
    let mut args = vec![
        "pack",
        "--particles",
        "300",
        "--stress",
        "50kPa",
        "--seed",
        "4",
        "--out",
        file.to_str().unwrap(),
        "--json",
    ];
    args.extend_from_slice(extra);
    let v = json(&sscc(&args));
    (file, v)
}

#[test]
fn pack_then_bench() {
    let dir = tempfile::tempdir().unwrap();
    let (file, v) = pack(dir.path(), &["--diameter-range", "0.8,1.2mm"]);
    assert_eq!(v["particles"], 300);
    assert_eq!(v["converged"], true);
    let p = v["mean_stress_kpa"].as_f64().unwrap();
    assert!((p - 50.0).abs() < 0.5, "{p}");
    assert!(v["unbalanced_force"].as_f64().unwrap() <= 1e-3);
    let n = v["porosity"].as_f64().unwrap();
    assert!((0.3..0.45).contains(&n), "{n}");
    assert!(v["coordination_number"].as_f64().unwrap() > 4.0);
    // A compaction rebuilds its list: the pair searches are a part of the neighbour stage.
    assert!(v["rebuilds"].as_u64().unwrap() >= 1, "{v}");
    let search = v["neighbour_search_seconds"].as_f64().unwrap();
    let neighbours = v["stage_seconds"]["neighbours"].as_f64().unwrap();
    assert!(search > 0.0 && search <= neighbours, "{v}");
    let text = std::fs::read_to_string(&file).unwrap();
    let packing = dem::Packing::read_yade_text(&text).unwrap();
    assert_eq!(packing.len(), 300);
    let cell = v["cell_m"].as_array().unwrap();
    assert_eq!(packing.cell.x, cell[0].as_f64().unwrap());
    assert!(packing.radii.iter().all(|r| (0.4e-3..=0.6e-3).contains(r)));

    let b = json(&sscc(&[
        "bench",
        "--packing",
        file.to_str().unwrap(),
        "--steps",
        "50",
        "--threads",
        "2",
        "--json",
    ]));
    assert_eq!(b["particles"], 300);
    assert_eq!(b["steps"], 50);
    assert_eq!(b["threads"], 2);
    assert!(b["particle_steps_per_second"].as_f64().unwrap() > 0.0);
    // The bench starts from the packed state at rest: its contacts are the packing's,
    // counted independently by `pack` (coordination number = 2 × contacts per sphere).
    let z = v["coordination_number"].as_f64().unwrap();
    let contacts = b["contacts_per_particle"].as_f64().unwrap();
    assert!(
        (2.0 * contacts - z).abs() < 0.05 * z,
        "{contacts} vs Z = {z}"
    );
    // A dry bench has no bridges: the capillary stage does no work, so it takes a
    // negligible share of the step (a misattributed timer would show here).
    let capillary = b["stages"]["capillary"]["fraction"].as_f64().unwrap();
    let contact = b["stages"]["contact"]["fraction"].as_f64().unwrap();
    assert!(capillary < 0.02 && contact > 0.1, "{:?}", b["stages"]);
}

#[test]
fn pack_with_a_beta_psd_file() {
    let dir = tempfile::tempdir().unwrap();
    let psd = dir.path().join("psd.toml");
    std::fs::write(
        &psd,
        "kind = \"beta\"\nd_min = \"0.6mm\"\nd_max = \"1.2mm\"\na = 2.0\nb = 2.0\n",
    )
    .unwrap();
    let (_, v) = pack(dir.path(), &["--psd", psd.to_str().unwrap()]);
    assert_eq!(v["converged"], true);
    let curve = v["psd"].as_array().unwrap();
    assert!(curve.len() > 5);
    for p in curve {
        let (t, a) = (
            p["target"].as_f64().unwrap(),
            p["achieved"].as_f64().unwrap(),
        );
        assert!((t - a).abs() < 0.15, "{p}");
    }
}

#[test]
fn bad_input_exits_with_code_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.txt");
    let out = out.to_str().unwrap();
    let base = ["pack", "--out", out, "--diameter-range", "0.8,1.2mm"];
    let with = |extra: &[&'static str]| -> Vec<&str> {
        let mut v: Vec<&str> = base.to_vec();
        v.extend_from_slice(extra);
        v
    };
    fails_with_2(&with(&["--particles", "0"]), "at least 1");
    fails_with_2(
        &[
            "pack",
            "--out",
            out,
            "--particles",
            "10",
            "--diameter-range",
            "0,1mm",
        ],
        "d_min",
    );
    fails_with_2(
        &with(&["--particles", "1000", "--cell", "5mm"]),
        "solid volume",
    );
    fails_with_2(&with(&["--particles", "10", "--stress=-5kPa"]), "--stress");
    let bad = dir.path().join("bad.txt");
    std::fs::write(
        &bad,
        "##PERIODIC:: 1 1 1\n0.1 0.1 0.1 0.01\n0.2 0.2 zero 0.01\n",
    )
    .unwrap();
    fails_with_2(&["bench", "--packing", bad.to_str().unwrap()], "line 3");
    fails_with_2(
        &["bench", "--packing", "/nonexistent/packing.txt"],
        "cannot read",
    );
}
