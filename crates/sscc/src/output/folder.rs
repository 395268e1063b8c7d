//! Output places checked before any work (a folder, or a file's folder, that exists or
//! can be created, and can be written), and JSON files written into them.

use std::path::Path;

/// Check that the folder `out` (created by the run if missing) can be written: the
/// path, or its nearest existing ancestor, is a folder in which a folder can be
/// created. Nothing is left behind, and checks from several threads at once do not
/// meet. `flag` names the option in the message.
pub fn check_writable_folder(flag: &str, out: &Path) -> Result<(), String> {
    let shown = out.display();
    let existing = out
        .ancestors()
        .find(|a| !a.as_os_str().is_empty() && a.exists())
        .unwrap_or(Path::new("."));
    if existing.is_file() {
        return Err(format!(
            "{flag} {shown}: {} is a file, expected a folder",
            existing.display()
        ));
    }
    // One name per check: jobs side by side check their folders at once.
    static PROBES: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let k = PROBES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let probe = existing.join(format!(".sscc-write-probe-{}-{k}", std::process::id()));
    match std::fs::create_dir(&probe) {
        Ok(()) => {
            let _ = std::fs::remove_dir(&probe);
            Ok(())
        }
        Err(e) => Err(format!(
            "{flag} {shown}: cannot write in {}: {e}",
            existing.display()
        )),
    }
}

/// Check that the file `path` can be written: not a folder, and its folder writable
/// ([`check_writable_folder`]).
pub fn check_writable_file(flag: &str, path: &Path) -> Result<(), String> {
    if path.is_dir() {
        return Err(format!(
            "{flag} {}: is a folder, expected a file name",
            path.display()
        ));
    }
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    check_writable_folder(flag, parent).map_err(|e| {
        e.replacen(
            &format!("{flag} {}", parent.display()),
            &format!("{flag} {}", path.display()),
            1,
        )
    })
}

/// Write `value` as pretty JSON to `path` (replacing it).
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> anyhow::Result<()> {
    use anyhow::Context;
    let text = serde_json::to_string_pretty(value)?;
    std::fs::write(path, text + "\n").with_context(|| format!("writing {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unwritable_places_are_named() {
        let tmp = tempfile::tempdir().unwrap();
        assert!(check_writable_folder("--out", &tmp.path().join("a/b")).is_ok());
        assert!(!tmp.path().join("a").exists(), "the probe leaves nothing");
        let file = tmp.path().join("f.txt");
        std::fs::write(&file, "x").unwrap();
        let e = check_writable_folder("--out", &file.join("sub")).unwrap_err();
        assert!(e.contains("is a file"), "{e}");
        let e = check_writable_file("--out", tmp.path()).unwrap_err();
        assert!(e.contains("is a folder"), "{e}");
        if Path::new("/proc/self").exists() {
            let e = check_writable_folder("--out", Path::new("/proc/nope")).unwrap_err();
            assert!(e.contains("cannot write in /proc"), "{e}");
        }
    }

    #[test]
    fn checks_from_many_threads_at_once_do_not_meet() {
        // The jobs of a reproduction check their folders under one parent side by side.
        let tmp = tempfile::tempdir().unwrap();
        std::thread::scope(|s| {
            for k in 0..16 {
                let dir = tmp.path().join(format!("run-{k}"));
                s.spawn(move || {
                    for _ in 0..50 {
                        check_writable_folder("--out", &dir).unwrap();
                    }
                });
            }
        });
        assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0);
    }
}
