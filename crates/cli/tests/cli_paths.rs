//! Paths and outputs as a user means them: a packing beside its configuration, a
//! user's own files in the output folder left alone, a resume with any thread count,
//! warnings for what a configuration drops, resolved configurations with round values
//! and every default.

use std::path::Path;
use std::process::Output;

mod support;
use support::sscc_in;

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// A frozen experiment on the fixture packing of 8 simple-cubic spheres, named
/// relative to the configuration's folder.
const FROZEN: &str = "[sample]\npacking = \"pk.txt\"\n[path]\nsuctions = [\"2 kPa\", \"10 kPa\", \"10 kPa\"]\ncontrol = \"frozen\"\n[output]\nvtk = false\nplots = false\nthreads = 1\n";

fn frozen_setup(dir: &Path) -> std::path::PathBuf {
    let sub = dir.join("soil");
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::copy(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../tests/fixtures/packing/good/simple-cubic-8.txt"
        ),
        sub.join("pk.txt"),
    )
    .unwrap();
    let cfg = sub.join("frozen.toml");
    std::fs::write(&cfg, FROZEN).unwrap();
    cfg
}

#[test]
fn a_relative_packing_is_read_beside_its_config_and_the_run_repeats() {
    let dir = tempfile::tempdir().unwrap();
    frozen_setup(dir.path());
    // Run from the parent folder: "pk.txt" is soil/pk.txt, not ./pk.txt.
    let o = sscc_in(&["run", "soil/frozen.toml", "--out", "out"], dir.path());
    let (_, err) = text(&o);
    assert!(o.status.success(), "{err}");
    // The duplicate suction is dropped with a warning naming it.
    assert!(
        err.contains("path.suctions[2] = 10 kPa is given twice"),
        "{err}"
    );
    let states = std::fs::read_to_string(dir.path().join("out/states.csv")).unwrap();
    assert_eq!(states.lines().count(), 3, "header and 2 states");
    // The run's resolved configuration runs again from anywhere.
    let o = sscc_in(
        &["run", "out/config.toml", "--out", "again"],
        &dir.path().join("soil"),
    );
    assert!(!o.status.success(), "out/config.toml is not in soil/");
    let o = sscc_in(
        &["run", "../out/config.toml", "--out", "again"],
        &dir.path().join("soil"),
    );
    assert!(o.status.success(), "{}", text(&o).1);
    let again = std::fs::read_to_string(dir.path().join("soil/again/states.csv")).unwrap();
    let strip = |s: &str| -> Vec<String> {
        s.lines()
            .map(|l| l.rsplit_once(',').unwrap().0.to_string())
            .collect()
    };
    assert_eq!(strip(&states), strip(&again));
}

#[test]
fn a_users_files_in_the_output_folder_are_left_alone() {
    let dir = tempfile::tempdir().unwrap();
    frozen_setup(dir.path());
    // A folder holding a user's states.csv is refused before any work.
    let mine = dir.path().join("mine");
    std::fs::create_dir_all(&mine).unwrap();
    std::fs::write(mine.join("states.csv"), "my data\n").unwrap();
    let o = sscc_in(&["run", "soil/frozen.toml", "--out", "mine"], dir.path());
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("holds states.csv, which no sscc run wrote there"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(mine.join("states.csv")).unwrap(),
        "my data\n"
    );
    let o = sscc_in(
        &["validate", "soil/frozen.toml", "--out", "mine"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2), "validate makes the same check");
    // A user's chi.csv in an earlier run's folder stays, with a warning.
    assert!(
        sscc_in(&["run", "soil/frozen.toml", "--out", "out"], dir.path())
            .status
            .success()
    );
    std::fs::write(dir.path().join("out/chi.csv"), "my chi\n").unwrap();
    let o = sscc_in(&["run", "soil/frozen.toml", "--out", "out"], dir.path());
    let (_, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("chi.csv: kept (not written by `sscc chi`)"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("out/chi.csv")).unwrap(),
        "my chi\n"
    );
}

#[test]
fn a_run_resumes_with_another_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = frozen_setup(dir.path());
    let text_cfg = std::fs::read_to_string(&cfg)
        .unwrap()
        .replace("vtk = false", "vtk = false\ncheckpoint = true");
    std::fs::write(&cfg, text_cfg).unwrap();
    assert!(
        sscc_in(
            &["run", "soil/frozen.toml", "--out", "out", "--threads", "1"],
            dir.path()
        )
        .status
        .success()
    );
    let o = sscc_in(
        &[
            "run",
            "soil/frozen.toml",
            "--resume",
            "out",
            "--threads",
            "2",
        ],
        dir.path(),
    );
    let (_, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("the path was already complete"), "{err}");
}

#[test]
fn validate_shows_round_values_every_default_and_the_warnings() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("c.toml");
    std::fs::write(
        &cfg,
        "[sample]\nparticles = 50\npsd = { kind = \"uniform\", d_min = \"0.045 mm\", d_max = \"0.055 mm\" }\nnet_stress = \"1 MPa\"\n[material]\nfriction = \"30 deg\"\n[path]\nsuctions = [\"1 kPa\", \"1 kPa\"]\n[output]\nthreads = 1000\n",
    )
    .unwrap();
    let o = sscc_in(&["validate", "c.toml"], dir.path());
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    for line in [
        "friction = \"30 deg\"",
        "contact_angle = \"0 deg\"",
        "compaction_friction = \"5 deg\"",
        "net_stress = \"1000 kPa\"",
    ] {
        assert!(out.contains(line), "{line} missing:\n{out}");
    }
    for warning in [
        "expected mean overlap of 10.5 % of the radius",
        "path.suctions[1] = 1 kPa is given twice",
        "output.threads = 1000: this machine has",
    ] {
        assert!(err.contains(warning), "{warning} missing:\n{err}");
    }
}

#[test]
fn a_triaxial_matrix_of_dry_tests_needs_no_path() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("dry.toml");
    std::fs::write(
        &cfg,
        "[sample]\nparticles = 200\npsd = { kind = \"uniform\", d_min = \"0.045 mm\", d_max = \"0.055 mm\" }\n[triaxial]\nconfining = [\"50 kPa\"]\nsuctions = [\"0 kPa\"]\n",
    )
    .unwrap();
    let o = sscc_in(&["validate", "dry.toml"], dir.path());
    assert!(o.status.success(), "{}", text(&o).1);
    // `sscc run` needs a path, and says so before any work.
    let o = sscc_in(&["run", "dry.toml", "--out", "out"], dir.path());
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("a [triaxial] matrix of dry tests: `sscc triaxial`"),
        "{err}"
    );
    assert!(!dir.path().join("out/states.csv").exists());
}
