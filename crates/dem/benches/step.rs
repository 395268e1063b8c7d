//! Criterion benchmark of one DEM step on a dense periodic packing at 100 kPa, on one
//! and two threads, dry and with liquid bridges at 10 kPa.
//!
//! By default a 2000-sphere sample is generated and compressed first (seconds); set
//! `DEM_BENCH_PACKING=/path/packing.txt` (Yade text format, e.g. the output of
//! `sscc pack --particles 10000 ...`) to benchmark that packing instead.

use std::hint::black_box;
use std::sync::Arc;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dem::capillary::CapillarySettings;
use dem::capillary::fusion::FusionRule;
use dem::generate::CompressSpec;
use dem::{Material, Packing, SimParams, Simulation};

#[path = "../tests/support/mod.rs"]
mod support;

fn packing() -> Packing {
    if let Some(path) = std::env::var_os("DEM_BENCH_PACKING") {
        let text = std::fs::read_to_string(path).expect("read DEM_BENCH_PACKING");
        return Packing::read_yade_text(&text).expect("valid packing");
    }
    let (sim, _) = support::compressed_sample(2000, (1, 1), &CompressSpec::default());
    sim.packing()
}

fn wet(sim: &mut Simulation) {
    let r: Vec<f64> = sim.radii().to_vec();
    let r_min = r.iter().copied().fold(f64::INFINITY, f64::min);
    let r_max = r.iter().copied().fold(0.0, f64::max);
    let (gamma, suction) = (0.0728, 10e3);
    let spec = bridge::TableSpec::new(
        bridge::Model::Toroidal,
        0.0,
        r_max / r_min,
        1.05 * suction * r_max / gamma,
    );
    sim.set_capillary(Some(CapillarySettings {
        table: Arc::new(bridge::Table::build(&spec).unwrap()),
        gamma,
        suction,
        rule: FusionRule::Linear,
        form_within_rupture: true,
    }));
    sim.update_interactions();
    sim.set_suction(suction, false).unwrap();
}

fn bench(c: &mut Criterion) {
    let packing = packing();
    let n = packing.len() as u64;
    let mut group = c.benchmark_group("step");
    group.throughput(Throughput::Elements(n));
    group.sample_size(20);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        for bridges in [false, true] {
            let mut sim =
                Simulation::new(packing.clone(), Material::default(), SimParams::default())
                    .unwrap();
            if bridges {
                wet(&mut sim);
            }
            pool.install(|| sim.run(20));
            let name = format!(
                "{n}_spheres_{}_{threads}_threads",
                if bridges { "10kPa" } else { "dry" }
            );
            group.bench_function(name, |b| {
                b.iter(|| pool.install(|| black_box(&mut sim).step()))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
