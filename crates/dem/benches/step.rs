//! Criterion benchmark of one DEM step on a dense periodic packing (placeholder size
//! until the sample generator is tuned).
fn main() {}
