//! File names of seed section 5 for a base name B: DDDDD is the output number (5 digits), NN the
//! rank (2 digits).

use std::path::PathBuf;

/// `BDDDDD_NN.vtu`: particles of rank NN at output DDDDD.
pub fn output_vtu(base: &str, step: u64, rank: usize) -> PathBuf {
    PathBuf::from(format!("{base}{step:05}_{rank:02}.vtu"))
}

/// `BDDDDD.pvtu`: the pieces of output DDDDD.
pub fn output_pvtu(base: &str, step: u64) -> PathBuf {
    PathBuf::from(format!("{base}{step:05}.pvtu"))
}

/// `BRestartDDDDD_NN.vtu`: the restart of rank NN at output DDDDD.
pub fn restart_vtu(base: &str, step: u64, rank: usize) -> PathBuf {
    PathBuf::from(format!("{base}Restart{step:05}_{rank:02}.vtu"))
}

/// `BRestartDDDDD.pvtu`: the pieces of a restart (so ParaView opens all ranks at once).
pub fn restart_pvtu(base: &str, step: u64) -> PathBuf {
    PathBuf::from(format!("{base}Restart{step:05}.pvtu"))
}

/// `BGlobalsNN.dat`.
pub fn globals(base: &str, rank: usize) -> PathBuf {
    PathBuf::from(format!("{base}Globals{rank:02}.dat"))
}

/// `BDomainNN.dat`.
pub fn domain(base: &str, rank: usize) -> PathBuf {
    PathBuf::from(format!("{base}Domain{rank:02}.dat"))
}

/// `B.pvd`.
pub fn pvd(base: &str) -> PathBuf {
    PathBuf::from(format!("{base}.pvd"))
}

/// The file name without its directory (pvtu and pvd files refer to pieces by relative name).
pub fn file_name(path: &std::path::Path) -> String {
    path.file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}
