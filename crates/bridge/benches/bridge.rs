//! Criterion benchmarks of the bridge crate: one exact profile (the direct solve at a
//! filling angle), the stable bridge at a gap (fold search plus gap solve), a table
//! lookup, and the default set of Yade capillary files.
//!
//! `cargo bench -p bridge -- --quick`; figures go to docs/performance.md.

use std::hint::black_box;
use std::time::Duration;

use bridge::yade::{CapillaryFile, CapillaryFileSpec, YADE_RADIUS_RATIOS};
use bridge::{Model, Table, TableSpec, bridge_at_gap, profile::young_laplace, rupture};
use criterion::{Criterion, criterion_group, criterion_main};
use rayon::prelude::*;

fn direct(c: &mut Criterion) {
    let mut g = c.benchmark_group("direct");
    // r = 2, θ = 0, u* = 10, δ1 = 30°: one Young–Laplace profile with event location.
    g.bench_function("profile_at_filling_angle", |b| {
        b.iter(|| {
            young_laplace(
                black_box(2.0),
                0.0,
                black_box(10.0),
                black_box(std::f64::consts::FRAC_PI_6),
            )
            .unwrap()
        })
    });
    g.bench_function("rupture", |b| {
        b.iter(|| rupture(Model::YoungLaplace, black_box(2.0), 0.0, black_box(10.0)).unwrap())
    });
    g.bench_function("bridge_at_gap", |b| {
        b.iter(|| {
            bridge_at_gap(
                Model::YoungLaplace,
                black_box(2.0),
                0.0,
                black_box(10.0),
                black_box(0.04),
            )
            .unwrap()
        })
    });
    g.bench_function("toroidal_at_gap", |b| {
        b.iter(|| {
            bridge_at_gap(
                Model::Toroidal,
                black_box(2.0),
                0.0,
                black_box(10.0),
                black_box(0.04),
            )
            .unwrap()
        })
    });
    g.finish();
}

fn table(c: &mut Criterion) {
    let spec = TableSpec::new(Model::YoungLaplace, 0.0, 10.0, 1000.0);
    let table = Table::build(&spec).unwrap();
    // 4096 queries spread over the domain (r, u*, ξ), some beyond rupture.
    let queries: Vec<(f64, f64, f64)> = (0..4096u32)
        .map(|i| {
            let h = |k: u32| {
                ((i.wrapping_mul(2_654_435_761).wrapping_add(k * 40_503)) % 10_007) as f64
                    / 10_007.0
            };
            let r = (h(1) * 10f64.ln()).exp();
            let u = if i % 16 == 0 {
                0.0
            } else {
                1e-3 * (h(2) * 1e6f64.ln()).exp()
            };
            (r, u, 1.05 * h(3) * table.rupture_gap_star(r, u))
        })
        .collect();
    let mut i = 0usize;
    c.bench_function("table/lookup", |b| {
        b.iter(|| {
            i = (i + 1) & 4095;
            let (r, u, d) = queries[i];
            table.lookup(black_box(r), black_box(u), black_box(d))
        })
    });
}

fn capillary_files(c: &mut Criterion) {
    let mut g = c.benchmark_group("capillary_files");
    g.sample_size(10).measurement_time(Duration::from_secs(30));
    g.bench_function("default_set", |b| {
        b.iter(|| {
            YADE_RADIUS_RATIOS
                .par_iter()
                .map(|&r| CapillaryFile::build(&CapillaryFileSpec::new(r, 0.0)).unwrap())
                .collect::<Vec<_>>()
        })
    });
    g.finish();
}

criterion_group!(benches, direct, table, capillary_files);
criterion_main!(benches);
