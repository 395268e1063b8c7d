//! Minimal VTK XML PolyData (.vtp) and ParaView collection (.pvd) writers.
//!
//! Particles are vertices with radius and coordination; bridges are line cells (each with
//! its own two end points, so bridges across the periodic boundary draw to the image)
//! with force, volume and fusion number.

use anyhow::{Context, Result};
use glam::DVec3;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One bridge drawn as a segment.
#[derive(Debug, Clone, Copy)]
pub struct BridgeSegment {
    /// Centre of the first sphere (m).
    pub a: DVec3,
    /// Centre (or periodic image) of the second sphere (m).
    pub b: DVec3,
    /// Force after fusion (N).
    pub force: f64,
    /// Liquid volume (m³).
    pub volume: f64,
    /// Fusion number.
    pub fusion: u32,
}

fn data_array<T: std::fmt::Display>(
    out: &mut String,
    name: &str,
    kind: &str,
    comps: usize,
    values: impl Iterator<Item = T>,
) {
    let _ = write!(
        out,
        "<DataArray type=\"{kind}\" Name=\"{name}\" NumberOfComponents=\"{comps}\" format=\"ascii\">"
    );
    for v in values {
        let _ = write!(out, "{v} ");
    }
    out.push_str("</DataArray>\n");
}

fn polydata(points: &[DVec3], verts: bool, lines: bool, arrays: &str, cell_data: bool) -> String {
    let n = points.len();
    let mut s = String::with_capacity(64 * n + arrays.len() + 512);
    s.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n");
    let (nv, nl) = (if verts { n } else { 0 }, if lines { n / 2 } else { 0 });
    let _ = writeln!(
        s,
        "<Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{nv}\" NumberOfLines=\"{nl}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    s.push_str("<Points>\n");
    data_array(
        &mut s,
        "Points",
        "Float64",
        3,
        points
            .iter()
            .map(|p| format!("{:e} {:e} {:e}", p.x, p.y, p.z)),
    );
    s.push_str("</Points>\n");
    if cell_data {
        s.push_str("<CellData>\n");
    } else {
        s.push_str("<PointData>\n");
    }
    s.push_str(arrays);
    s.push_str(if cell_data {
        "</CellData>\n"
    } else {
        "</PointData>\n"
    });
    if verts {
        s.push_str("<Verts>\n");
        data_array(&mut s, "connectivity", "Int64", 1, 0..n);
        data_array(&mut s, "offsets", "Int64", 1, 1..=n);
        s.push_str("</Verts>\n");
    }
    if lines {
        s.push_str("<Lines>\n");
        data_array(&mut s, "connectivity", "Int64", 1, 0..2 * nl);
        data_array(&mut s, "offsets", "Int64", 1, (1..=nl).map(|k| 2 * k));
        s.push_str("</Lines>\n");
    }
    s.push_str("</Piece>\n</PolyData>\n</VTKFile>\n");
    s
}

/// Write particles as vertices with `radius` (m) and `coordination` point data.
pub fn write_particles(
    path: &Path,
    positions: &[DVec3],
    radii: &[f64],
    coordination: &[u32],
) -> Result<()> {
    let mut arrays = String::new();
    data_array(
        &mut arrays,
        "radius",
        "Float64",
        1,
        radii.iter().map(|r| format!("{r:e}")),
    );
    data_array(&mut arrays, "coordination", "Int32", 1, coordination.iter());
    std::fs::write(path, polydata(positions, true, false, &arrays, false))
        .with_context(|| format!("writing {}", path.display()))
}

/// Write bridges as line cells with `force_n`, `volume_m3` and `fusion_number` cell data.
pub fn write_bridges(path: &Path, bridges: &[BridgeSegment]) -> Result<()> {
    let points: Vec<DVec3> = bridges.iter().flat_map(|b| [b.a, b.b]).collect();
    let mut arrays = String::new();
    data_array(
        &mut arrays,
        "force_n",
        "Float64",
        1,
        bridges.iter().map(|b| format!("{:e}", b.force)),
    );
    data_array(
        &mut arrays,
        "volume_m3",
        "Float64",
        1,
        bridges.iter().map(|b| format!("{:e}", b.volume)),
    );
    data_array(
        &mut arrays,
        "fusion_number",
        "Int32",
        1,
        bridges.iter().map(|b| b.fusion),
    );
    std::fs::write(path, polydata(&points, false, true, &arrays, true))
        .with_context(|| format!("writing {}", path.display()))
}

/// A ParaView time series, rewritten after every added step so an interrupted run
/// leaves a valid collection.
#[derive(Debug)]
pub struct PvdSeries {
    path: PathBuf,
    entries: Vec<(f64, String)>,
}

impl PvdSeries {
    /// A new, empty series written at `path`.
    pub fn new(path: PathBuf) -> Self {
        PvdSeries {
            path,
            entries: Vec::new(),
        }
    }

    /// Add `file` (relative to the .pvd) at `time` and rewrite the collection.
    pub fn push(&mut self, time: f64, file: &str) -> Result<()> {
        self.entries.push((time, file.to_string()));
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n",
        );
        for (t, f) in &self.entries {
            let _ = writeln!(
                s,
                "<DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{f}\"/>"
            );
        }
        s.push_str("</Collection>\n</VTKFile>\n");
        std::fs::write(&self.path, s).with_context(|| format!("writing {}", self.path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_consistent_polydata() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("p.vtp");
        write_particles(&p, &[DVec3::ZERO, DVec3::X], &[0.5, 0.5], &[1, 1]).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(text.contains("NumberOfPoints=\"2\" NumberOfVerts=\"2\""));
        assert!(text.contains("Name=\"radius\""));
        let b = dir.path().join("b.vtp");
        let seg = BridgeSegment {
            a: DVec3::ZERO,
            b: DVec3::X,
            force: 1e-6,
            volume: 1e-15,
            fusion: 2,
        };
        write_bridges(&b, &[seg, seg]).unwrap();
        let text = std::fs::read_to_string(&b).unwrap();
        assert!(text.contains("NumberOfPoints=\"4\"") && text.contains("NumberOfLines=\"2\""));
        assert!(text.contains("<DataArray type=\"Int64\" Name=\"offsets\" NumberOfComponents=\"1\" format=\"ascii\">2 4 </DataArray>"));
        let mut pvd = PvdSeries::new(dir.path().join("s.pvd"));
        pvd.push(1.0, "p.vtp").unwrap();
        pvd.push(2.0, "p2.vtp").unwrap();
        let text = std::fs::read_to_string(dir.path().join("s.pvd")).unwrap();
        assert_eq!(text.matches("<DataSet").count(), 2);
    }
}
