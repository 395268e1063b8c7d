//! Upper bounds on every count a user gives (states, threads, spheres, table rows), and
//! the memory estimate checked before large allocations, so that a typo such as
//! `points = 100000000` or `--cells 1000000` is refused with a message instead of
//! running for days, aborting on a failed allocation or panicking on an overflow.

use std::sync::atomic::{AtomicUsize, Ordering};

/// Most states a suction path may have.
pub const MAX_STATES: usize = 10_000;

/// Most worker threads a command accepts.
pub const MAX_THREADS: usize = 1024;

/// Most seeds per sample `sscc reproduce` accepts (a full run of 3 seeds takes about
/// 13 minutes on two cores).
pub const MAX_SEEDS: u64 = 1000;

/// Fewest spheres a compressed sample may have: with a single sphere nothing resists
/// the servo, the periodic cell shrinks without bound and the neighbour search never
/// ends.
pub const MIN_COMPRESSED_SPHERES: usize = 2;

/// Memory of one sphere in a run (bytes): state vectors, neighbour pairs and their
/// contact and bridge buffers, snapshots; a generous estimate, only meant to catch
/// requests that cannot fit.
pub const BYTES_PER_SPHERE: f64 = 4096.0;

/// Memory available to this process (bytes): `MemAvailable` of /proc/meminfo, `None`
/// where there is no such file (then no check is made).
pub fn available_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// Refuse `what` when it needs about `bytes` and the machine has less available; the
/// message gives both figures. `bytes` is a float so that huge counts cannot overflow.
pub fn check_memory(what: &str, bytes: f64) -> Result<(), String> {
    let Some(avail) = available_memory() else {
        return Ok(());
    };
    if bytes > avail || !bytes.is_finite() {
        return Err(format!(
            "{what} needs about {} of memory; this machine has {} available (MemAvailable in /proc/meminfo)",
            human_bytes(bytes),
            human_bytes(avail)
        ));
    }
    Ok(())
}

/// Cores this process may run on: its CPU affinity, all the machine's unless it was
/// bound to some (as `mpirun` binds each rank; 1 where unknown).
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Cores of this machine (the online CPUs; [`cores`] where unknown).
pub fn machine_cores() -> usize {
    std::fs::read_to_string("/sys/devices/system/cpu/online")
        .ok()
        .and_then(|text| online_count(text.trim()))
        .unwrap_or_else(cores)
        .max(cores())
}

/// CPUs in a Linux CPU list such as "0-3,8,10-11".
fn online_count(list: &str) -> Option<usize> {
    list.split(',').try_fold(0, |n, part| {
        let (a, b) = part.split_once('-').unwrap_or((part, part));
        let (a, b): (usize, usize) = (a.parse().ok()?, b.parse().ok()?);
        Some(n + b.checked_sub(a)? + 1)
    })
}

/// Processes of this program on this machine that share its cores (MPI ranks on one
/// node; 1 otherwise).
static PROCESSES_HERE: AtomicUsize = AtomicUsize::new(1);

/// Say that `n` processes of this program (MPI ranks) share this machine's cores: the
/// default thread count of each becomes its share of the cores ([`cores_here`]).
pub fn share_cores(n: usize) {
    PROCESSES_HERE.store(n.max(1), Ordering::Relaxed);
}

/// This process's share of the cores: the cores it may run on ([`cores`]) when it was
/// bound to some, else ⌊machine cores / processes here⌋ (at least 1).
pub fn cores_here() -> usize {
    let (cores, here) = (cores(), PROCESSES_HERE.load(Ordering::Relaxed));
    if here > 1 && cores == machine_cores() {
        (cores / here).max(1)
    } else {
        cores
    }
}

/// Worker threads in use for a request of `threads` (0: this process's share of the
/// cores, [`cores_here`]): at most the cores it may run on, since more threads than
/// cores only wait on each other (1024 threads on 2 cores turn a 0.3 s job into
/// minutes); results do not depend on the count.
pub fn capped_threads(threads: usize) -> usize {
    if threads == 0 {
        cores_here()
    } else {
        threads.min(cores())
    }
}

/// The warning for a request of more threads than cores (those this process may run
/// on, or those of all the processes on this machine, [`share_cores`]), naming `what`
/// (a key or flag).
pub fn threads_warning(what: &str, threads: usize) -> Option<String> {
    let (cores, machine, here) = (
        cores(),
        machine_cores(),
        PROCESSES_HERE.load(Ordering::Relaxed),
    );
    if threads > cores && cores < machine {
        return Some(format!(
            "{what} = {threads}: this process may run on {cores} of this machine's {machine} cores (it was bound to them; under mpirun, `--bind-to none` or `--map-by slot:PE={threads}` gives each rank {threads}); using {cores} thread(s)"
        ));
    }
    if threads > cores {
        return Some(format!(
            "{what} = {threads}: this machine has {cores} core(s); using {cores} thread(s)"
        ));
    }
    (threads > cores_here() && threads * here > machine).then(|| {
        format!(
            "{what} = {threads}: {here} ranks on this machine × {threads} threads = {} threads on {machine} core(s) wait on each other; {} thread(s) per rank (the default) use every core once",
            threads * here,
            cores_here()
        )
    })
}

/// Check a count against its upper bound, naming the key or flag.
pub fn check_count(what: &str, value: usize, max: usize) -> Result<(), String> {
    if value > max {
        return Err(format!("{what} = {value}: at most {max} allowed"));
    }
    Ok(())
}

/// Bytes in binary units ("3.2 GiB").
pub fn human_bytes(b: f64) -> String {
    const UNITS: [&str; 6] = ["B", "KiB", "MiB", "GiB", "TiB", "PiB"];
    let mut v = b;
    let mut k = 0;
    while v >= 1024.0 && k + 1 < UNITS.len() {
        v /= 1024.0;
        k += 1;
    }
    format!("{} {}", crate::units::short(v), UNITS[k])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_requests_are_refused_with_both_figures() {
        if available_memory().is_none() {
            return;
        }
        let e = check_memory("1e10 spheres", 1e10 * BYTES_PER_SPHERE).unwrap_err();
        assert!(e.contains("TiB") && e.contains("MemAvailable"), "{e}");
        assert!(check_memory("10 spheres", 10.0 * BYTES_PER_SPHERE).is_ok());
    }

    #[test]
    fn cpu_lists_count_their_cpus() {
        assert_eq!(online_count("0"), Some(1));
        assert_eq!(online_count("0-1"), Some(2));
        assert_eq!(online_count("0-3,8,10-11"), Some(7));
        assert_eq!(online_count("3-1"), None);
        assert_eq!(online_count("x"), None);
        assert!(machine_cores() >= cores());
    }

    #[test]
    fn counts_name_their_bound() {
        assert!(check_count("path.log_range.points", 5, MAX_STATES).is_ok());
        let e = check_count("--threads", 2000, MAX_THREADS).unwrap_err();
        assert!(e.contains("--threads = 2000") && e.contains("1024"), "{e}");
    }
}
