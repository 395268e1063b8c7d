//! `--json`, `--quiet` and `log.txt` of the commands that write an output folder, and
//! the ParaView series of a run (time = state index, the cell as a box).

use serde_json::Value;
use std::path::Path;

mod support;
use support::{column, json_of, lattice, sscc};

/// A frozen simple-cubic lattice of 2³ cells of spheres of radius 0.01 mm at 2, 10 and
/// 100 kPa: fast and deterministic.
fn lattice_config(dir: &Path, vtk: bool) -> String {
    let cfg = dir.join("lattice.toml");
    std::fs::write(
        &cfg,
        format!(
            "name = \"test lattice\"\n[sample]\nlattice = {{ kind = \"simple-cubic\", radius = \"0.01 mm\", cells = 2 }}\n[path]\nsuctions = [\"2 kPa\", \"10 kPa\", \"100 kPa\"]\ncontrol = \"frozen\"\n[output]\nvtk = {vtk}\nplots = true\nthreads = 1\n"
        ),
    )
    .unwrap();
    cfg.to_str().unwrap().to_string()
}

fn numbers(v: &Value, key: &str) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| r[key].as_f64().unwrap())
        .collect()
}

/// Every line of a log starts with an ISO 8601 UTC time stamp.
fn assert_stamped(log: &str) {
    for line in log.lines() {
        let stamp = line.split("  ").next().unwrap();
        let b = stamp.as_bytes();
        assert!(
            stamp.len() == 20 && b[4] == b'-' && b[10] == b'T' && b[19] == b'Z',
            "not time-stamped: {line}"
        );
    }
}

#[test]
fn run_json_reports_what_it_wrote_and_the_states_of_states_csv() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = lattice_config(dir.path(), false);
    let out = dir.path().join("out");
    let v = json_of(&["run", &cfg, "--out", out.to_str().unwrap(), "--json"]);
    assert_eq!(v["command"], "run");
    assert_eq!(v["name"], "test lattice");
    assert_eq!(v["states_done"], 3);
    assert_eq!(v["step_capped"], 0);
    assert_eq!(v["stationary"], 0);
    let files: Vec<&str> = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    for f in &files {
        assert!(out.join(f).exists(), "{f} listed but not written");
    }
    assert!(files.contains(&"sscc.png") && files.contains(&"log.txt"));
    assert!(!files.iter().any(|f| f.ends_with(".pvd")), "vtk = false");
    // The states are the rows of states.csv.
    let csv = out.join("states.csv");
    assert_eq!(numbers(&v["states"], "suction_kpa"), vec![2.0, 10.0, 100.0]);
    for key in ["suction_stress_kpa", "saturation", "bridges_per_particle"] {
        let (a, b) = (numbers(&v["states"], key), column(&csv, key));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() <= 1e-9 * y.abs(), "{key}: {a:?} vs {b:?}");
        }
    }
    // Ke on a frozen simple-cubic lattice: every sphere bridged to its 6 neighbours.
    assert_eq!(numbers(&v["states"], "bridges_per_particle"), vec![6.0; 3]);
    // The fit of summary.json.
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(v["fit_hyperbolic"], summary["fit_hyperbolic"]);
    assert!(v["fit_hyperbolic"]["a"].as_f64().unwrap() > 0.0);
    // log.txt: the command line, then the report the JSON replaced, time-stamped.
    let log = std::fs::read_to_string(out.join("log.txt")).unwrap();
    assert_stamped(&log);
    assert!(
        log.contains("--json") && log.contains("3 states in "),
        "{log}"
    );
}

#[test]
fn quiet_prints_nothing_on_success_and_logs_everything() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("lattice");
    let o = sscc(
        &[
            &lattice("fcc", "1,10,100kPa", &out)[..],
            &["--cells", "2", "--quiet"],
        ]
        .concat(),
    );
    assert!(o.status.success());
    assert!(
        o.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let log = std::fs::read_to_string(out.join("log.txt")).unwrap();
    assert_stamped(&log);
    for needle in [
        "lattice --packing fcc",
        "state  3/3",
        "3 states in ",
        "hyperbolic SSCC",
    ] {
        assert!(log.contains(needle), "{needle:?} not in log.txt:\n{log}");
    }
    // An error still reaches stderr (and the log of a folder that exists).
    let o = sscc(&[&lattice("fcc", "1,10", &out)[..], &["--quiet"]].concat());
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--suctions"));
}

#[test]
fn lattice_chi_json_follows_from_the_states() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sc");
    let v = json_of(
        &[
            &lattice("simple-cubic", "2,10,100kPa", &out)[..],
            &["--cells", "2", "--json"],
        ]
        .concat(),
    );
    assert_eq!(v["command"], "lattice");
    assert_eq!(v["states_done"], 3);
    let states = out.join("states.csv");
    let c = json_of(&["chi", states.to_str().unwrap(), "--json"]);
    assert_eq!(c["command"], "chi");
    assert_eq!(c["files"][0], "chi.csv");
    let (su, ss, sr) = (
        column(&states, "suction_kpa"),
        column(&states, "suction_stress_kpa"),
        column(&states, "saturation"),
    );
    let rows = &c["rows"];
    assert_eq!(rows.as_array().unwrap().len(), 3);
    let mut sq = (0.0, 0.0);
    for k in 0..3 {
        let row = &rows[k];
        let chi = row["chi_dem"].as_f64().unwrap();
        // χ = σs/Su; Theory 1 χ = Sr, Theory 2 χ = Sr³ (the paper's Figs. 15–16).
        assert!((chi - ss[k] / su[k]).abs() < 1e-12 * chi.abs().max(1.0));
        assert!((row["chi_theory1"].as_f64().unwrap() - sr[k]).abs() < 1e-12);
        assert!((row["chi_theory2"].as_f64().unwrap() - sr[k].powi(3)).abs() < 1e-12);
        sq.0 += (sr[k] - chi).powi(2);
        sq.1 += (sr[k].powi(3) - chi).powi(2);
    }
    let rms1 = (sq.0 / 3.0_f64).sqrt();
    assert!((c["rms_theory1"].as_f64().unwrap() - rms1).abs() < 1e-12);
    // chi appends to the lattice's log.txt.
    let log = std::fs::read_to_string(out.join("log.txt")).unwrap();
    assert!(log.contains("sscc lattice") || log.contains(" lattice --packing"));
    assert!(log.contains(" chi "), "{log}");
}

#[test]
fn capillary_files_and_plot_soils_json() {
    let dir = tempfile::tempdir().unwrap();
    let caps = dir.path().join("caps");
    let v = json_of(&[
        "capillary-files",
        "--out",
        caps.to_str().unwrap(),
        "--radius-ratios",
        "1,2",
        "--gaps",
        "3",
        "--suctions",
        "4",
        "--json",
    ]);
    assert_eq!(v["command"], "capillary-files");
    assert_eq!(v["contact_angle_deg"], 0.0);
    let files = v["files"].as_array().unwrap();
    assert_eq!(files.len(), 2);
    for (f, r) in files.iter().zip([1.0, 2.0]) {
        assert_eq!(f["radius_ratio"], r);
        let name = f["file"].as_str().unwrap();
        assert_eq!(name, format!("M(r={r})"));
        // The file's first line is the ratio, its second the number of gap blocks.
        let text = std::fs::read_to_string(caps.join(name)).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap().parse::<f64>().unwrap(), r);
        assert_eq!(
            lines.next().unwrap().parse::<u64>().unwrap(),
            f["gap_blocks"].as_u64().unwrap()
        );
    }

    let figs = dir.path().join("figs");
    let v = json_of(&[
        "plot-soils",
        "--out",
        figs.to_str().unwrap(),
        "--net-stress",
        "50kPa",
        "--json",
    ]);
    assert_eq!(v["command"], "plot-soils");
    assert_eq!(v["net_stress_kpa"], 50.0);
    let files = v["files"].as_array().unwrap();
    assert_eq!(files.len(), 9, "4 figures × (png, svg) and log.txt");
    for f in files {
        assert!(figs.join(f.as_str().unwrap()).is_file(), "{f}");
    }
}

/// The `timestep` attributes and files of a `.pvd` collection.
fn pvd(path: &Path) -> Vec<(f64, String)> {
    let text = std::fs::read_to_string(path).unwrap();
    let attr = |tag: &str, name: &str| -> String {
        let at = tag.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        tag[at..].split('"').next().unwrap().to_string()
    };
    text.split("<DataSet ")
        .skip(1)
        .map(|tag| (attr(tag, "timestep").parse().unwrap(), attr(tag, "file")))
        .collect()
}

#[test]
fn paraview_series_are_timed_by_state_and_show_the_cell() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = lattice_config(dir.path(), true);
    let out = dir.path().join("out");
    json_of(&["run", &cfg, "--out", out.to_str().unwrap(), "--json"]);
    for series in ["particles.pvd", "bridges.pvd", "cell.pvd"] {
        let steps = pvd(&out.join(series));
        assert_eq!(
            steps.iter().map(|s| s.0).collect::<Vec<_>>(),
            vec![0.0, 1.0, 2.0],
            "{series}: time = state index"
        );
        for (_, file) in &steps {
            assert!(out.join(file).is_file(), "{series} lists {file}");
        }
    }
    // The box: 8 corners of the 2×2×2 simple-cubic cell, L = 2 cells × 2R = 0.04 mm.
    let cell = std::fs::read_to_string(out.join(&pvd(&out.join("cell.pvd"))[1].1)).unwrap();
    assert!(cell.contains("NumberOfPoints=\"8\""), "{cell}");
    assert!(cell.contains("NumberOfLines=\"12\""), "{cell}");
    // The text of the Points array: after the tag's '>', up to the next '<'.
    let array = cell.split("Name=\"Points\"").nth(1).unwrap();
    let (from, to) = (array.find('>').unwrap() + 1, array.find('<').unwrap());
    let points: Vec<f64> = array[from..to]
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    assert_eq!(points.len(), 24);
    let max = points.iter().copied().fold(0.0, f64::max);
    assert!((max - 4e-5).abs() < 1e-12, "cell edge {max} m");
    assert!(points.iter().all(|&p| p == 0.0 || (p - max).abs() < 1e-12));
    // Each state's files carry its suction as field data.
    assert!(
        cell.contains("Name=\"suction_kpa\" NumberOfTuples=\"1\" format=\"ascii\">1e1<"),
        "{cell}"
    );
}

#[test]
fn library_warnings_follow_quiet_and_json_into_the_log() {
    let dir = tempfile::tempdir().unwrap();
    // A simple cubic packing of 8 spheres of radius 0.05 mm, one moved 0.01 mm towards
    // its neighbour: they overlap by 20 % of the radius (a warning: 5 % to 50 %).
    let packing = dir.path().join("overlap.txt");
    let mut text = String::from("##PERIODIC:: 2e-4 2e-4 2e-4\n");
    for z in [5e-5, 1.5e-4] {
        for (x, y) in [
            (5e-5, 5e-5),
            (5e-5, 1.5e-4),
            (1.5e-4, 5e-5),
            (1.5e-4, 1.5e-4),
        ] {
            // Sphere 5 (file order, from 1) sits 0.01 mm closer to sphere 1.
            let z = if z > 1e-4 && (x, y) == (5e-5, 5e-5) {
                1.4e-4
            } else {
                z
            };
            text += &format!("{x:e} {y:e} {z:e} 5e-5\n");
        }
    }
    std::fs::write(&packing, text).unwrap();
    let cfg = dir.path().join("run.toml");
    std::fs::write(
        &cfg,
        format!(
            "[sample]\npacking = {packing:?}\n[path]\nsuctions = [\"10 kPa\"]\ncontrol = \"frozen\"\n[output]\nvtk = false\nplots = false\nthreads = 1\n"
        ),
    )
    .unwrap();
    let (cfg, out) = (cfg.to_str().unwrap(), dir.path().join("out"));
    let warning = "spheres 1 and 5 (in file order, from 1) overlap by 20.0 % of the smaller radius";
    let o = sscc(&["run", cfg, "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let log = std::fs::read_to_string(out.join("log.txt")).unwrap();
    assert!(log.contains("warning: sample.packing = "), "{log}");
    assert!(log.contains(warning), "{log}");
    let v = json_of(&["run", cfg, "--out", out.to_str().unwrap(), "--json"]);
    let warnings: Vec<&str> = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert!(warnings.iter().any(|w| w.contains(warning)), "{warnings:?}");
}
