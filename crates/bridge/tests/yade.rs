//! Yade capillary file `M(r=1)`: layout, cut at rupture, rows against the reference CSV.

use bridge::yade::{CapillaryFile, CapillaryFileSpec, YADE_RADIUS_RATIOS};
use bridge::{Model, bridge_at_gap, rupture};

#[test]
fn capillary_file_layout_and_values() {
    let spec = CapillaryFileSpec::new(1.0, 0.0);
    let f = CapillaryFile::build(&spec).unwrap();
    assert_eq!(f.file_name(), "M(r=1)");
    assert_eq!(f.blocks.len(), 80);
    assert_eq!(f.suctions.len(), 350);
    assert_eq!((f.suctions[0], f.suctions[1]), (0.0, 0.002));
    assert_eq!(*f.suctions.last().unwrap(), f.u_star_max);
    assert_eq!(f.u_star_max, f.u_star_max.floor());
    // u*_max: the touching bridge's mean filling angle is just above 0.7° there.
    let top = bridge_at_gap(Model::YoungLaplace, 1.0, 0.0, f.u_star_max, 0.0)
        .unwrap()
        .unwrap();
    let mean = 0.5 * (top.delta1 + top.delta2).to_degrees();
    assert!((0.7..0.7005).contains(&mean), "mean filling angle {mean}°");

    // Gaps: linear from 0 to the u* = 0 rupture gap; the last block holds u* = 0 only.
    let d_max = rupture(Model::YoungLaplace, 1.0, 0.0, 0.0)
        .unwrap()
        .gap_star;
    assert_eq!(f.blocks[0].len(), 350);
    assert_eq!(f.blocks[79].len(), 1);
    assert_eq!(f.blocks[79][0].gap_star, d_max);
    for (i, block) in f.blocks.iter().enumerate() {
        let gap = d_max * i as f64 / 79.0;
        assert!(block.iter().all(|w| (w.gap_star - gap).abs() < 1e-15));
        assert!(block.windows(2).all(|w| w[0].u_star < w[1].u_star));
        // Cut at rupture: the next suction's rupture gap is below this gap.
        if let Some(next) = f.suctions.get(block.len()) {
            let d = rupture(Model::YoungLaplace, 1.0, 0.0, *next)
                .unwrap()
                .gap_star;
            assert!(d < gap, "block {i}: u* = {next} still has a bridge");
        }
    }

    // Row at D* = 0, u* = 0.002 against the reference (δ1 55.61°, F* 0.6816, V* 0.4390).
    let w = f.blocks[0][1];
    assert_eq!(w.u_star, 0.002);
    assert!((w.delta1_deg - 55.61).abs() < 0.02 && (w.delta2_deg - 55.61).abs() < 0.02);
    assert!((w.force_star / 0.6816 - 1.0).abs() < 2e-3);
    assert!((w.volume_star / 0.4390 - 1.0).abs() < 2e-3);

    // Text: r, number of blocks, then "n 0 0 0 0 0 0 0" and n tab-separated 8-column rows.
    let text = f.to_text();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("1"));
    assert_eq!(lines.next(), Some("80"));
    for block in &f.blocks {
        let head: Vec<&str> = lines.next().unwrap().split('\t').collect();
        assert_eq!(head.len(), 8);
        assert_eq!(head[0].parse::<usize>().unwrap(), block.len());
        assert!(head[1..].iter().all(|v| *v == "0"));
        for w in block {
            let vals: Vec<f64> = lines
                .next()
                .unwrap()
                .split('\t')
                .map(|v| v.parse().unwrap())
                .collect();
            assert_eq!(vals.len(), 8);
            assert!((vals[3] / w.force_star - 1.0).abs() < 1e-7);
            assert!((vals[4] - w.delta1_deg).abs() < 1e-5 * w.delta1_deg);
        }
    }
    assert_eq!(lines.next(), None);
}

#[test]
fn yade_ratio_names() {
    let names: Vec<String> = YADE_RADIUS_RATIOS
        .iter()
        .map(|&r| {
            CapillaryFile {
                r,
                u_star_max: 0.0,
                suctions: vec![],
                blocks: vec![],
            }
            .file_name()
        })
        .collect();
    assert_eq!(
        names,
        [
            "M(r=1)",
            "M(r=1.1)",
            "M(r=1.25)",
            "M(r=1.5)",
            "M(r=1.75)",
            "M(r=2)",
            "M(r=3)",
            "M(r=4)",
            "M(r=5)",
            "M(r=10)"
        ]
    );
}
