//! Suction paths on small random packings: drying/wetting hysteresis, an interrupted
//! run that keeps its finished states, and its resume.

use sscc::config::Config;
use sscc::experiment::{Branch, Silent, execute};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn small(direction: &str, control: &str, suctions: &str, particles: usize) -> String {
    format!(
        r#"
        [sample]
        particles = {particles}
        psd = {{ kind = "uniform", d_min = "0.045 mm", d_max = "0.055 mm" }}
        net_stress = "20 kPa"
        seed = 3
        [path]
        suctions = [{suctions}]
        direction = "{direction}"
        control = "{control}"
        [output]
        vtk = false
        plots = false
        "#
    )
}

#[test]
fn drying_and_wetting_differ_at_the_same_suction() {
    let dir = tempfile::tempdir().unwrap();
    let text = small(
        "drying-wetting",
        "frozen",
        r#""1 kPa", "10 kPa", "100 kPa""#,
        250,
    );
    let mut cfg = Config::parse(&text, "test").unwrap();
    cfg.bridge.formation = sscc::config::Formation::WithinRupture;
    let s = execute(&cfg, dir.path(), "test", &mut Silent)
        .unwrap()
        .states;
    assert_eq!(s.len(), 5);
    let (dry, wet) = (&s[0], &s[4]);
    assert_eq!(
        (dry.direction, wet.direction),
        (Branch::Drying, Branch::Wetting)
    );
    assert!((dry.suction_kpa - wet.suction_kpa).abs() < 1e-12);
    // A wet start (`within-rupture`) bridges every pair within its rupture gap; after drying to 100 kPa
    // bridges re-form only at contact, so the wetting branch holds fewer bridges and less
    // water at the same suction.
    assert!(
        dry.bridges_per_particle > wet.bridges_per_particle + 0.5,
        "Ke drying {} vs wetting {}",
        dry.bridges_per_particle,
        wet.bridges_per_particle
    );
    assert!(
        dry.saturation > wet.saturation,
        "Sr drying {} vs wetting {}",
        dry.saturation,
        wet.saturation
    );
    // Bridges at contact never break on frozen geometry: Ke on wetting ≥ the contacts'.
    assert!(wet.bridges_per_particle >= wet.coordination_number - 1e-9);
    // Suction stress grows with suction on the drying branch of this pendular range.
    assert!(
        s[1].suction_stress_kpa > 0.0 && s[2].suction_stress_kpa > s[1].suction_stress_kpa * 0.5
    );
}

#[test]
fn constant_volume_holds_the_cell_and_net_stress_holds_the_stress() {
    let suctions = r#""2 kPa", "50 kPa""#;
    let run = |control: &str| {
        let dir = tempfile::tempdir().unwrap();
        let cfg = Config::parse(&small("drying", control, suctions, 200), "test").unwrap();
        execute(&cfg, dir.path(), "test", &mut Silent)
            .unwrap()
            .states
    };
    let cv = run("constant-volume");
    assert!(
        cv.iter().all(|s| s.converged),
        "constant volume did not converge"
    );
    // The cell does not move: the porosity is the prepared one at every state.
    assert!(
        (cv[0].porosity - cv[1].porosity).abs() < 1e-12,
        "{} vs {}",
        cv[0].porosity,
        cv[1].porosity
    );
    let ns = run("net-stress");
    for s in &ns {
        // The servo holds the net stress (contact − capillary) at 20 kPa within 1 %, so
        // the skeleton carries σ' = net + σ_s.
        assert!(
            (s.net_stress_kpa / 20.0 - 1.0).abs() < 0.01,
            "net {} kPa",
            s.net_stress_kpa
        );
        let sigma_eff = s.net_stress_kpa + s.suction_stress_kpa;
        assert!((s.effective_stress_kpa - sigma_eff).abs() < 1e-6 * sigma_eff.max(1.0));
    }
    assert!(ns[1].suction_stress_kpa > ns[0].suction_stress_kpa);
}

#[test]
fn an_interrupted_run_keeps_its_finished_states() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("run.toml");
    let suctions = (1..=12)
        .map(|k| format!("\"{k} kPa\""))
        .collect::<Vec<_>>()
        .join(", ");
    std::fs::write(&cfg, small("drying", "net-stress", &suctions, 300)).unwrap();
    let out = dir.path().join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_sscc"))
        .args(["run", cfg.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let csv = out.join("states.csv");
    let start = Instant::now();
    let rows = loop {
        let n = std::fs::read_to_string(&csv)
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if n >= 3 || start.elapsed() > Duration::from_secs(300) {
            break n;
        }
        if let Ok(Some(status)) = child.try_wait() {
            panic!("run ended early with {status}");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    // Ctrl-C: the run finishes writing, says how far it got and exits with 130.
    let stderr = interrupt(child);
    assert!(stderr.contains("interrupted after state "), "{stderr}");
    assert!(rows >= 3, "no states after 300 s");
    // Every finished state is a complete row, and the summary is valid JSON that counts them.
    let mut reader = csv::Reader::from_path(&csv).unwrap();
    let headers = reader.headers().unwrap().clone();
    assert_eq!(&headers[0], "state");
    let records: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert!(
        records.len() >= 2 && records.len() < 12,
        "{} rows",
        records.len()
    );
    for r in &records {
        assert_eq!(r.len(), headers.len());
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(summary["states_done"].as_u64().unwrap() >= records.len() as u64 - 1);
    // One process without MPI: one rank.
    assert_eq!(summary["run"]["ranks"], 1);
    assert!(out.join("config.toml").exists());
}

/// Ctrl-C to the running `child`: it must exit with 130; its stderr.
fn interrupt(child: std::process::Child) -> String {
    let sigint = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sigint.success());
    let done = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&done.stderr).into_owned();
    assert_eq!(done.status.code(), Some(130), "{stderr}");
    stderr
}

/// `states.csv` of `dir` without its `wall_seconds` column (a clock reading).
fn results(dir: &std::path::Path) -> String {
    let mut reader = csv::Reader::from_path(dir.join("states.csv")).unwrap();
    let header = reader.headers().unwrap().clone();
    let wall = header.iter().position(|c| c == "wall_seconds").unwrap();
    let keep = |r: &csv::StringRecord| {
        let cols: Vec<&str> = (0..r.len()).filter(|&k| k != wall).map(|k| &r[k]).collect();
        cols.join(",") + "\n"
    };
    let mut text = keep(&header);
    for r in reader.records() {
        text += &keep(&r.unwrap());
    }
    text
}

#[test]
fn ctrl_c_then_resume_gives_the_uninterrupted_states() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("run.toml");
    // Eight states, so the run is still going when Ctrl-C follows its first.
    let suctions = r#""1 kPa", "2 kPa", "3 kPa", "5 kPa", "10 kPa", "20 kPa", "50 kPa", "100 kPa""#;
    std::fs::write(&cfg, small("drying", "net-stress", suctions, 200)).unwrap();
    let sscc = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_sscc"))
            .args(args)
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (cfg, whole, parts) = (
        cfg.to_str().unwrap(),
        dir.path().join("whole"),
        dir.path().join("parts"),
    );
    let (code, stderr) = sscc(&["run", cfg, "--out", whole.to_str().unwrap(), "-q"]);
    assert_eq!(code, Some(0), "{stderr}");

    let child = Command::new(env!("CARGO_BIN_EXE_sscc"))
        .args(["run", cfg, "--out", parts.to_str().unwrap(), "-q"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let csv = parts.join("states.csv");
    let start = Instant::now();
    while std::fs::read_to_string(&csv).map_or(0, |t| t.lines().count()) < 2 {
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no state after 300 s"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    interrupt(child);
    assert_ne!(results(&parts), results(&whole), "nothing left to resume");

    let parts = parts.to_str().unwrap();
    let (code, stderr) = sscc(&["run", cfg, "--resume", parts]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stderr.contains("resumed after state "), "{stderr}");
    assert_eq!(results(std::path::Path::new(parts)), results(&whole));

    // --resume with --out, and a resume with another seed (another configuration).
    let (code, stderr) = sscc(&["run", cfg, "--resume", parts, "--out", "x"]);
    assert_eq!(code, Some(2), "{stderr}");
    let (code, stderr) = sscc(&["run", cfg, "--resume", parts, "--seed", "9"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stderr.contains("seed"), "{stderr}");
    // The complete run, resumed with the run's own config.toml (the resolved
    // configuration, which a checkpoint compares): nothing to compute, exit 0.
    let own = format!("{parts}/config.toml");
    let (code, stderr) = sscc(&["run", &own, "--resume", parts]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        stderr.contains("already complete (8 of 8 states)"),
        "{stderr}"
    );
}
