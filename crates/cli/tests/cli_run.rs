//! `sscc run` and `sscc lattice`: bad input is rejected before any work starts (most
//! cases are fixture files, `tests/fixtures.rs`); a run's folder reproduces the run and
//! holds only what the run wrote.

use std::process::Command;

mod support;
use support::{fails_with_2, lattice};

#[test]
fn a_missing_config_file_exits_2() {
    let o = Command::new(env!("CARGO_BIN_EXE_sscc"))
        .args(["run", "/nonexistent/x.toml"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/x.toml"));
}

#[test]
fn lattice_rejects_bad_flags_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    for (flag, value, needle) in [
        ("--suctions", "1,-2kPa", "≥ 0"),
        ("--suctions", "1,2,parsec", "--suctions"),
        ("--radius", "-1mm", "radius"),
    ] {
        let mut args = lattice("simple-cubic", "1,10kPa", dir.path());
        let k = args.iter().position(|a| *a == flag).unwrap();
        args[k + 1] = value;
        fails_with_2(&args, needle);
    }
}

#[test]
fn the_default_experiment_runs_and_reports_its_fit() {
    // `cargo run --release` with no arguments: the README's first command.
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_sscc"))
        .current_dir(dir.path())
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.contains("results in sscc-out/"), "{out}");
    assert!(
        out.contains("hyperbolic SSCC σs = Su/(a + b·Su): a = "),
        "{out}"
    );
    let states = std::fs::read_to_string(dir.path().join("sscc-out/states.csv")).unwrap();
    assert_eq!(states.lines().count(), 11, "header and 10 states");
    for f in [
        "config.toml",
        "summary.json",
        "sscc.png",
        "swcc.svg",
        "micro.png",
        "particles.pvd",
    ] {
        assert!(dir.path().join("sscc-out").join(f).exists(), "{f} missing");
    }
    // At the dry end every bridge sits at a contact, unfused (Me = 0). Summing F·|l| over
    // the N·Ke/2 bridges of N spheres, |l| = 2R and V = N·(4/3)πR³/(1 − n) give
    // σs = Ke·(1 − n)·F*·γ/(2R), F* = F/(2πγR) of touching equal spheres at u* = Su·R/γ
    // (docs/physics.md §6.3; on the simple-cubic lattice it is §10.8's πγ/(2R)·F*). Ke and n
    // come from the same state, F* from the bridge solver. Tolerance 10 %: the ±10 % size
    // spread (< 1 % on ⟨R²⟩⟨R⟩/⟨R³⟩), contacts that opened within the rupture gap (weaker
    // bridges) and the ±1 % stress tolerance of the state.
    let header: Vec<&str> = states.lines().next().unwrap().split(',').collect();
    let col = |row: &str, name: &str| -> f64 {
        let k = header.iter().position(|h| *h == name).unwrap();
        row.split(',').nth(k).unwrap().parse().unwrap()
    };
    let rows: Vec<&str> = states.lines().skip(1).collect();
    let (wet, dry) = (rows[0], rows[rows.len() - 1]);
    let (gamma, radius) = (bridge::WATER_SURFACE_TENSION, 0.025e-3);
    let su = col(dry, "suction_kpa") * 1e3;
    let f_star = bridge::bridge_at_gap(
        bridge::Model::YoungLaplace,
        1.0,
        0.0,
        su * radius / gamma,
        0.0,
    )
    .unwrap()
    .unwrap()
    .force_star;
    let estimate = col(dry, "bridges_per_particle") * (1.0 - col(dry, "porosity")) * f_star * gamma
        / (2.0 * radius)
        * 1e-3;
    let sigma = col(dry, "suction_stress_kpa");
    assert_eq!(col(dry, "mean_fusion_number"), 0.0, "{dry}");
    assert!(
        (sigma / estimate - 1.0).abs() < 0.10,
        "σs = {sigma} kPa against the pendular estimate {estimate} kPa"
    );
    // The paper's protocol: bridges at contacts, so Ke is the coordination number at the
    // wet end (the paper's "Ke ≈ Z"), within the few bridges a state can gain on contacts
    // that close while it equilibrates.
    let (ke, z) = (
        col(wet, "bridges_per_particle"),
        col(wet, "coordination_number"),
    );
    assert!((ke / z - 1.0).abs() < 0.05, "Ke = {ke}, Z = {z}");
    // The wet end is fused and the F/(1+m) residual small against the plateau.
    assert!(col(wet, "suction_stress_kpa") < 0.3 * sigma, "{wet}");
    // Where the stepping time went: every state's steps and the preparation's, the
    // pair searches a part of the neighbour stage, the stages within the wall time.
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("sscc-out/summary.json")).unwrap(),
    )
    .unwrap();
    let stages = &summary["stages"];
    let seconds = |k: &str| stages[k].as_f64().unwrap();
    let state_steps: f64 = rows.iter().map(|r| col(r, "steps")).sum();
    let steps = stages["steps"].as_u64().unwrap() as f64;
    assert!(
        steps > state_steps,
        "{stages} against {state_steps} state steps"
    );
    assert!(stages["rebuilds"].as_u64().unwrap() >= 1, "{stages}");
    let search = seconds("neighbour_search_seconds");
    assert!(
        search > 0.0 && search <= seconds("neighbours_seconds"),
        "{stages}"
    );
    let total: f64 = ["neighbours", "contact", "capillary", "cell", "integration"]
        .iter()
        .map(|k| seconds(&format!("{k}_seconds")))
        .sum();
    assert!(
        total > 0.0 && total <= summary["wall_seconds"].as_f64().unwrap(),
        "{stages}"
    );
    assert!(out.contains(" neighbour builds, "), "{out}");
}

/// A frozen lattice experiment: fast, deterministic, every output switchable.
/// A small frozen-lattice run with `vtk`, `plots` and `checkpoint` all set to `outputs`.
fn lattice_config(outputs: bool) -> String {
    format!(
        "[sample]\nlattice = {{ kind = \"simple-cubic\", radius = \"0.01 mm\", cells = 2 }}\n[path]\nsuctions = [\"2 kPa\", \"10 kPa\", \"100 kPa\"]\ncontrol = \"frozen\"\n[output]\nvtk = {outputs}\nplots = {outputs}\ncheckpoint = {outputs}\nthreads = 1\n"
    )
}

fn run_into(cfg: &std::path::Path, out: &std::path::Path) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_sscc"))
        .args(["run", cfg.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// `states.csv` without its last column (`wall_seconds`).
fn states_without_time(out: &std::path::Path) -> Vec<String> {
    std::fs::read_to_string(out.join("states.csv"))
        .unwrap()
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string())
        .collect()
}

#[test]
fn the_resolved_config_of_a_run_runs_again_with_the_same_states() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("lattice.toml");
    std::fs::write(&cfg, lattice_config(false)).unwrap();
    let first = dir.path().join("first");
    run_into(&cfg, &first);
    let again = dir.path().join("again");
    run_into(&first.join("config.toml"), &again);
    assert_eq!(states_without_time(&first), states_without_time(&again));
}

#[test]
fn a_reused_folder_holds_only_the_new_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let cfg = dir.path().join("lattice.toml");
    std::fs::write(&cfg, lattice_config(true)).unwrap();
    run_into(&cfg, &out);
    for made in ["vtk/particles_0002.vtp", "sscc.png", "checkpoint.cbor"] {
        assert!(out.join(made).exists(), "{made} not written");
    }
    // What `sscc chi` wrote goes stale with the run and is removed.
    std::fs::write(
        out.join("chi.csv"),
        "suction_kpa,saturation,suction_stress_kpa,chi_dem,chi_theory1,chi_theory2\n",
    )
    .unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    std::fs::write(&cfg, lattice_config(false)).unwrap();
    let stdout = run_into(&cfg, &out);
    for gone in [
        "vtk",
        "particles.pvd",
        "sscc.png",
        "swcc.svg",
        "chi.csv",
        "checkpoint.cbor",
    ] {
        assert!(!out.join(gone).exists(), "{gone} left from the earlier run");
    }
    assert!(
        out.join("notes.txt").exists(),
        "a file the run does not own was removed"
    );
    assert!(
        !stdout.contains(".pvd") && !stdout.contains(".png") && !stdout.contains(".cbor"),
        "{stdout}"
    );
}

#[test]
fn every_shipped_example_validates_without_running() {
    let dir = tempfile::tempdir().unwrap();
    let examples = ["quick", "sample-a", "lattice", "triaxial", "sand"];
    for example in examples {
        let o = Command::new(env!("CARGO_BIN_EXE_sscc"))
            .args(["init", example])
            .output()
            .unwrap();
        assert!(o.status.success());
        let cfg = dir.path().join(format!("{example}.toml"));
        std::fs::write(&cfg, &o.stdout).unwrap();
        let v = Command::new(env!("CARGO_BIN_EXE_sscc"))
            .args(["validate", cfg.to_str().unwrap()])
            .current_dir(dir.path())
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&v.stdout);
        assert!(
            v.status.success(),
            "{example}: {}",
            String::from_utf8_lossy(&v.stderr)
        );
        assert!(stdout.contains("# planned states: "), "{stdout}");
    }
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        examples.len(),
        "validate wrote files"
    );
}

#[test]
fn version_names_the_commit_and_completions_print() {
    let o = Command::new(env!("CARGO_BIN_EXE_sscc"))
        .arg("--version")
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&o.stdout).contains("(commit "));
    let c = Command::new(env!("CARGO_BIN_EXE_sscc"))
        .args(["completions", "bash"])
        .output()
        .unwrap();
    assert!(c.status.success() && String::from_utf8_lossy(&c.stdout).contains("sscc"));
}

/// Defect 7: a preparation that stops at its step cap is an error (exit 1, naming the
/// cap and the way out), and runs with `--allow-unconverged`.
#[test]
fn an_unconverged_preparation_fails_unless_allowed() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("short.toml");
    std::fs::write(
        &cfg,
        "[sample]\nparticles = 50\npsd = { kind = \"uniform\", d_min = \"0.045 mm\", d_max = \"0.055 mm\" }\nnet_stress = \"20 kPa\"\n[path]\nsuctions = [\"10 kPa\"]\ncontrol = \"frozen\"\n[equilibrium]\nprepare_max_steps = 100\n[output]\nvtk = false\nplots = false\nthreads = 1\n",
    )
    .unwrap();
    let run = |extra: &[&str]| {
        let out = dir.path().join("out");
        Command::new(env!("CARGO_BIN_EXE_sscc"))
            .args(["run", cfg.to_str().unwrap(), "--out", out.to_str().unwrap()])
            .args(extra)
            .output()
            .unwrap()
    };
    let o = run(&[]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("did not reach equilibrium in ") && stderr.contains("--allow-unconverged"),
        "{stderr}"
    );
    let o = run(&["--allow-unconverged", "-q"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dir.path().join("out/states.csv").exists());
}
