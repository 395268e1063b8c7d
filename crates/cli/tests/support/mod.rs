//! What the command-line tests share: running the built `sscc` and reading what it
//! printed. Included by each test file that needs it (`mod support;`); each uses a part.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Run the built `sscc` with `args` in the current folder.
pub fn sscc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sscc"))
        .args(args)
        .output()
        .expect("run sscc")
}

/// Run the built `sscc` with `args` in the folder `cwd`.
pub fn sscc_in(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sscc"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("run sscc")
}

/// The one JSON object a successful command printed on stdout.
pub fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "sscc failed ({:?}): {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not one JSON object ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

/// The JSON object of `sscc args` (which must succeed).
pub fn json_of(args: &[&str]) -> serde_json::Value {
    json(&sscc(args))
}

/// Bad input: `sscc args` exits with code 2 and its stderr names `needle`.
pub fn fails_with_2(args: &[&str], needle: &str) {
    let out = sscc(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err} should name {needle}");
}

/// The numbers of column `name` of the CSV file `csv`.
pub fn column(csv: &Path, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let k = lines
        .next()
        .unwrap()
        .split(',')
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {}", csv.display()));
    lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

/// The arguments of `sscc lattice` on a `packing` (`fcc`, `simple-cubic`) of spheres of
/// radius 0.01 mm dried along `suctions` (e.g. `1,10kPa`), into `out`.
pub fn lattice<'a>(packing: &'a str, suctions: &'a str, out: &'a Path) -> Vec<&'a str> {
    vec![
        "lattice",
        "--packing",
        packing,
        "--radius",
        "0.01mm",
        "--suctions",
        suctions,
        "--out",
        out.to_str().unwrap(),
    ]
}
