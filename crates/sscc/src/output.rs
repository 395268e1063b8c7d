//! Output files that know nothing of the experiments: the output folder and JSON, the
//! grading of a sample, the stepping time by stage, ParaView snapshots.

pub mod folder;
pub mod grading;
pub mod stages;
pub mod vtk;
