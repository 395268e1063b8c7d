//! Output files that know nothing of the experiments: the output folder and JSON, the
//! grading of a sample, ParaView snapshots.

pub mod folder;
pub mod grading;
pub mod vtk;
