//! Rank-count identity (the `mpi` feature, docs/distributed.md): the same inputs on 1
//! to 4 MPI ranks (oversubscribed on a small machine) give the numbers of one process
//! without `mpirun`, bit for bit, in every column but the wall times, resumed runs
//! included; bad input is reported once and every rank exits; a rank that dies stops
//! the job, the finished states kept.
#![cfg(feature = "mpi")]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SSCC: &str = env!("CARGO_BIN_EXE_sscc");

/// The tests run one at a time: each already runs up to four ranks on the machine.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(|p| p.into_inner())
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fixtures/mpi")
        .join(name)
}

/// `sscc ARGS` in `dir`, on `ranks` MPI ranks (0: one process without `mpirun`).
fn sscc(ranks: usize, dir: &Path, args: &[&str]) -> Output {
    mpirun(ranks, &[], dir, args)
}

/// [`sscc`] with `mpirun`'s own options `options` too.
fn mpirun(ranks: usize, options: &[&str], dir: &Path, args: &[&str]) -> Output {
    command(ranks, options, dir, args)
        .output()
        .expect("mpirun (OpenMPI's openmpi-bin) must be installed to test the mpi feature")
}

/// The command [`mpirun`] runs.
fn command(ranks: usize, options: &[&str], dir: &Path, args: &[&str]) -> Command {
    let mut cmd = if ranks == 0 {
        Command::new(SSCC)
    } else {
        let mut c = Command::new("mpirun");
        // A hang fails the test instead of stopping CI.
        c.args(["--allow-run-as-root", "--oversubscribe", "--timeout", "400"])
            .args(["--mca", "mpi_yield_when_idle", "1"])
            .args(options)
            .args(["-n", &ranks.to_string(), SSCC]);
        c
    };
    cmd.args(args).current_dir(dir);
    cmd
}

/// The process of rank `rank` among the children of `mpirun` (process `parent`).
fn rank_process(parent: u32, rank: usize) -> Option<u32> {
    let children =
        std::fs::read_to_string(format!("/proc/{parent}/task/{parent}/children")).ok()?;
    children.split_whitespace().find_map(|pid| {
        let env = std::fs::read(format!("/proc/{pid}/environ")).ok()?;
        let want = format!("OMPI_COMM_WORLD_RANK={rank}");
        env.split(|&b| b == 0)
            .any(|v| v == want.as_bytes())
            .then(|| pid.parse().ok())?
    })
}

fn ok(out: Output, what: &str) -> Output {
    assert!(
        out.status.success(),
        "{what}: {:?}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The rows of a CSV file without its timing columns (`wall_seconds`,
/// `particle_steps_per_second` and every `*_seconds`).
fn table(path: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let keep: Vec<bool> = header
        .iter()
        .map(|h| !(h.ends_with("_seconds") || *h == "particle_steps_per_second"))
        .collect();
    std::iter::once(header.iter().map(|s| s.to_string()).collect::<Vec<_>>())
        .chain(lines.map(|l| l.split(',').map(str::to_string).collect()))
        .map(|row| {
            row.into_iter()
                .zip(&keep)
                .filter(|(_, k)| **k)
                .map(|(v, _)| v)
                .collect()
        })
        .collect()
}

/// Every CSV file under `dir`, relative path → its [`table`].
fn tables(dir: &Path) -> Vec<(PathBuf, Vec<Vec<String>>)> {
    let mut found = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for entry in std::fs::read_dir(&d).unwrap().flatten() {
            let p = entry.path();
            if p.is_dir() {
                todo.push(p);
            } else if p.extension().is_some_and(|e| e == "csv") {
                found.push((p.strip_prefix(dir).unwrap().to_path_buf(), table(&p)));
            }
        }
    }
    found.sort();
    found
}

/// The wet path's fixture, and the states of one process running it in `dir/alone`.
fn wet_alone(dir: &Path) -> (String, Vec<Vec<String>>) {
    let cfg = fixture("wet-3000.toml").to_str().unwrap().to_string();
    ok(
        sscc(0, dir, &["run", &cfg, "--out", "alone", "-q"]),
        "one process",
    );
    (cfg, table(&dir.join("alone/states.csv")))
}

/// Wait until the run `child` has written its first state into `csv`.
fn first_state(child: &mut std::process::Child, csv: &Path) {
    let start = std::time::Instant::now();
    while std::fs::read_to_string(csv).map_or(0, |t| t.lines().count()) < 2 {
        assert!(start.elapsed().as_secs() < 300, "no state after 300 s");
        if let Ok(Some(status)) = child.try_wait() {
            panic!("the run ended before its first state was written: {status}");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

#[test]
fn a_wet_path_gives_the_same_states_on_one_to_four_ranks_and_resumed_on_two() {
    let _one = serial();
    let tmp = tempfile::tempdir().unwrap();
    let (cfg, alone) = wet_alone(tmp.path());
    let cfg = cfg.as_str();
    assert_eq!(alone.len(), 6, "five states and the header");
    for ranks in 1..=4 {
        let out = format!("ranks-{ranks}");
        ok(
            sscc(ranks, tmp.path(), &["run", cfg, "--out", &out, "-q"]),
            &out,
        );
        assert_eq!(
            table(&tmp.path().join(&out).join("states.csv")),
            alone,
            "{ranks} ranks"
        );
        // The run record says how it ran.
        let summary = std::fs::read_to_string(tmp.path().join(&out).join("summary.json"));
        let summary: serde_json::Value = serde_json::from_str(&summary.unwrap()).unwrap();
        assert_eq!(summary["run"]["ranks"], ranks, "{out}/summary.json");
        // And what rank 0 exchanged (null in one process).
        let sent = summary["exchange"]["bytes_sent"].as_u64();
        assert_eq!(sent.is_some_and(|b| b > 0), ranks > 1, "{out}: {sent:?}");
        // With every rank's peak memory (Linux).
        if let Some(peaks) = summary["exchange"]["peak_memory_bytes"].as_array() {
            assert_eq!(peaks.len(), ranks, "{out}");
            assert!(
                peaks.iter().all(|p| p.as_u64().unwrap() > 1 << 20),
                "{peaks:?}"
            );
        }
    }
    // Ranks × threads: two ranks of two threads each (unbound: mpirun binds each rank to
    // one core by default).
    let args = ["run", cfg, "--out", "hybrid", "-q", "--threads", "2"];
    ok(
        mpirun(2, &["--bind-to", "none"], tmp.path(), &args),
        "2 × 2",
    );
    assert_eq!(table(&tmp.path().join("hybrid/states.csv")), alone, "2 × 2");
    let summary = std::fs::read_to_string(tmp.path().join("hybrid/summary.json"));
    let summary: serde_json::Value = serde_json::from_str(&summary.unwrap()).unwrap();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert_eq!(
        summary["run"]["threads"],
        cores.min(2),
        "threads of each rank"
    );
    // Interrupted after its first state (one process, Ctrl-C) and resumed on two ranks:
    // the uninterrupted states (rank 0 rewrites the folder once rank 1 has copied it).
    let mut child = Command::new(SSCC)
        .args(["run", cfg, "--out", "parts", "-q"])
        .current_dir(tmp.path())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let csv = tmp.path().join("parts/states.csv");
    first_state(&mut child, &csv);
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .unwrap()
            .success()
    );
    assert_eq!(child.wait().unwrap().code(), Some(130), "Ctrl-C");
    assert!(table(&csv).len() < alone.len(), "nothing left to resume");
    let resume = ["run", cfg, "--resume", "parts", "-q"];
    ok(sscc(2, tmp.path(), &resume), "resumed on 2 ranks");
    assert_eq!(table(&csv), alone, "resumed on 2 ranks");
}

#[test]
fn a_triaxial_matrix_and_a_packing_are_the_same_on_one_to_three_ranks() {
    let _one = serial();
    let tmp = tempfile::tempdir().unwrap();
    let cfg = fixture("triaxial-3000.toml");
    let cfg = cfg.to_str().unwrap();
    ok(
        sscc(0, tmp.path(), &["triaxial", cfg, "--out", "alone", "-q"]),
        "one process",
    );
    let alone = tables(&tmp.path().join("alone"));
    assert!(alone.iter().any(|(p, _)| p.ends_with("su-10kPa/curve.csv")));
    assert!(alone.iter().any(|(p, _)| p.ends_with("strength.csv")));
    let pack = [
        "pack",
        "--particles",
        "2000",
        "--diameter-range",
        "0.04mm,0.06mm",
        "--stress",
        "50kPa",
        "--seed",
        "2",
        "--threads",
        "1",
    ];
    let packed = |ranks: usize, file: &str| {
        let args: Vec<&str> = pack
            .iter()
            .copied()
            .chain(["--out", file, "--json"])
            .collect();
        let printed = String::from_utf8(ok(sscc(ranks, tmp.path(), &args), file).stdout).unwrap();
        // Rank 0 alone prints: one JSON object, naming the file it wrote.
        let objects: Vec<serde_json::Value> = serde_json::Deserializer::from_str(&printed)
            .into_iter()
            .collect::<Result<_, _>>()
            .unwrap();
        assert_eq!(objects.len(), 1, "{ranks} ranks printed {printed}");
        assert_eq!(objects[0]["out"], file);
        std::fs::read_to_string(tmp.path().join(file)).unwrap()
    };
    let packing = packed(0, "alone.txt");
    for ranks in 2..=3 {
        let out = format!("ranks-{ranks}");
        // Two shears: on two or three ranks, each runs on its own rank.
        ok(
            sscc(ranks, tmp.path(), &["triaxial", cfg, "--out", &out, "-q"]),
            &out,
        );
        assert_eq!(
            tables(&tmp.path().join(&out)),
            alone,
            "triaxial on {ranks} ranks"
        );
        assert_eq!(
            packed(ranks, &format!("{out}.txt")),
            packing,
            "pack on {ranks} ranks"
        );
    }
    // Its summary line too is printed by rank 0 alone (from what every rank computed:
    // rank 0 alone reads nothing the others must send).
    let args: Vec<&str> = pack.iter().copied().chain(["--out", "line.txt"]).collect();
    let printed = String::from_utf8(ok(sscc(2, tmp.path(), &args), "line").stdout).unwrap();
    assert_eq!(printed.matches("spheres, porosity").count(), 1, "{printed}");
    let line = std::fs::read_to_string(tmp.path().join("line.txt")).unwrap();
    assert_eq!(line, packing, "pack on 2 ranks, summary line");
    // A benchmark of it on 2 ranks reports every rank's peak memory and the exchange.
    let args = [
        "bench",
        "--packing",
        "line.txt",
        "--steps",
        "20",
        "--repeat",
        "1",
    ];
    let args: Vec<&str> = args
        .into_iter()
        .chain(["--warmup", "1", "--json"])
        .collect();
    let printed = ok(sscc(2, tmp.path(), &args), "bench").stdout;
    let bench: serde_json::Value = serde_json::from_slice(&printed).unwrap();
    assert_eq!(bench["ranks"], 2);
    let peaks = bench["resident_peak_bytes_ranks"].as_array().unwrap();
    assert_eq!(peaks.len(), 2, "{bench}");
    assert_eq!(peaks[0], bench["resident_peak_bytes"]);
    assert!(peaks.iter().all(|p| p.as_f64().unwrap() > 1e6), "{bench}");
    let exchange = &bench["exchange"];
    assert!(exchange["bytes_per_step"].as_f64().unwrap() > 0.0);
    // Each rank's time outside the exchanges, within the timed wall time; the exchange's
    // time split into its encoding, transfer and decoding.
    let wall = bench["wall_seconds"].as_f64().unwrap();
    let busy = exchange["busy_seconds_ranks"].as_array().unwrap();
    assert_eq!(busy.len(), 2, "{bench}");
    assert!(
        busy.iter()
            .all(|t| (0.0..=wall).contains(&t.as_f64().unwrap())),
        "{bench}"
    );
    let part = |k: &str| exchange[k].as_f64().unwrap();
    let parts = part("encode_seconds") + part("gather_seconds") + part("decode_seconds");
    assert!(
        (parts - part("seconds")).abs() <= 1e-6 * wall + 1e-9,
        "{bench}"
    );
    assert!(part("encode_seconds") > 0.0, "{bench}");
}

/// `claims.json` without its times (every key naming seconds).
fn claims(dir: &Path) -> serde_json::Value {
    fn strip(v: serde_json::Value) -> serde_json::Value {
        match v {
            serde_json::Value::Object(m) => m
                .into_iter()
                .filter(|(k, _)| !k.contains("second"))
                .map(|(k, v)| (k, strip(v)))
                .collect(),
            serde_json::Value::Array(a) => a.into_iter().map(strip).collect(),
            v => v,
        }
    }
    let text = std::fs::read_to_string(dir.join("claims.json")).unwrap();
    strip(serde_json::from_str(&text).unwrap())
}

#[test]
fn a_reproduction_over_two_ranks_is_that_of_one_process() {
    let _one = serial();
    let tmp = tempfile::tempdir().unwrap();
    let args = |out: &'static str| ["reproduce", "--quick", "--only", "fig5", "--out", out, "-q"];
    ok(sscc(0, tmp.path(), &args("alone")), "one process");
    // Three sample paths (A, its within-rupture path, B) dealt to two ranks.
    ok(sscc(2, tmp.path(), &args("ranks")), "two ranks");
    let (alone, ranks) = (tmp.path().join("alone"), tmp.path().join("ranks"));
    let runs = tables(&alone);
    assert_eq!(
        runs.iter()
            .filter(|(p, _)| p.ends_with("states.csv"))
            .count(),
        3
    );
    assert_eq!(tables(&ranks), runs);
    assert_eq!(claims(&ranks), claims(&alone));
}

#[test]
fn bad_input_is_reported_once_and_every_rank_exits_with_code_2() {
    let _one = serial();
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.toml");
    std::fs::write(&bad, "[sample]\nparticles = 100\nnet_stress = 20\n").unwrap();
    let out = sscc(3, tmp.path(), &["run", bad.to_str().unwrap(), "--out", "o"]);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.matches("error:").count(), 1, "{stderr}");
    assert!(stderr.contains("net_stress"), "{stderr}");
    // No scratch folder of the other ranks is left behind, and nothing was written.
    assert!(!tmp.path().join("o").exists());
}

#[test]
fn a_rank_that_dies_stops_the_job_and_its_states_resume_in_one_process() {
    let _one = serial();
    let tmp = tempfile::tempdir().unwrap();
    let (cfg, alone) = wet_alone(tmp.path());
    let mut job = command(2, &[], tmp.path(), &["run", &cfg, "--out", "two", "-q"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Rank 1 killed once the first state is written.
    let csv = tmp.path().join("two/states.csv");
    first_state(&mut job, &csv);
    let rank1 = rank_process(job.id(), 1).expect("rank 1 among mpirun's children");
    let kill = Command::new("kill")
        .args(["-KILL", &rank1.to_string()])
        .status();
    assert!(kill.unwrap().success());
    // The job stops (no rank left waiting), with the states finished before.
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(status) = job.try_wait().unwrap() {
            break status;
        }
        assert!(
            start.elapsed().as_secs() < 60,
            "the job still runs 60 s after"
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    assert!(!status.success(), "a killed rank's job succeeded");
    let rows = table(&csv);
    assert!(
        rows.len() >= 2 && rows.len() < alone.len(),
        "{} rows",
        rows.len()
    );
    assert_eq!(rows[..], alone[..rows.len()], "the finished states");
    // Its checkpoint is one process's (the springs gathered): resumed without MPI, the
    // uninterrupted states.
    ok(
        sscc(0, tmp.path(), &["run", &cfg, "--resume", "two", "-q"]),
        "resumed in one process",
    );
    assert_eq!(table(&csv), alone, "a 2-rank run resumed in one process");
}
