//! The resident memory of this process (Linux `/proc`), and of every rank that shares
//! its sample: what a run over ranks needs per rank.

/// Resident memory of this process now and at its peak (bytes), from /proc (Linux);
/// None elsewhere.
pub fn resident_bytes() -> Option<(u64, u64)> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let field = |name: &str| -> Option<u64> {
        let line = status.lines().find(|l| l.starts_with(name))?;
        Some(line.split_whitespace().nth(1)?.parse::<u64>().ok()? * 1024)
    };
    Some((field("VmRSS:")?, field("VmHWM:")?))
}

/// Every rank's peak resident memory (bytes), in rank order, one value in one process,
/// from this rank's reading `mine` ([`resident_bytes`]); None where it cannot be read. A
/// collective call of the ranks sharing a sample (`dem::dist::each_rank`).
pub fn peak_by_rank(mine: Option<(u64, u64)>) -> Option<Vec<u64>> {
    let every = dem::dist::each_rank(mine.map_or(0, |r| r.1));
    mine.map(|_| every)
}

/// Byte counts as megabytes with `decimals` decimals, comma-separated (e.g. every
/// rank's peak, `45.1, 46.0`).
pub fn megabytes(bytes: &[u64], decimals: usize) -> String {
    let mb: Vec<String> = (bytes.iter())
        .map(|&b| format!("{:.decimals$}", b as f64 / 1e6))
        .collect();
    mb.join(", ")
}

#[cfg(test)]
mod tests {
    #[test]
    fn megabytes_are_decimal_and_in_order() {
        assert_eq!(super::megabytes(&[45_149_999, 46_000_000], 1), "45.1, 46.0");
        assert_eq!(super::megabytes(&[41_996_288], 0), "42");
        assert_eq!(super::megabytes(&[], 0), "");
    }
}
