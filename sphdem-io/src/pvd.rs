//! The ParaView collection file `B.pvd`: every output of a run as one time series.

use crate::IoError;
use std::path::Path;

/// Write `B.pvd` listing `(time, pvtu file name)` for each output.
pub fn write_pvd(path: &Path, entries: &[(f64, String)]) -> Result<(), IoError> {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n <Collection>\n",
    );
    for (t, file) in entries {
        s.push_str(&format!(
            "  <DataSet timestep=\"{t:.9e}\" group=\"\" part=\"0\" file=\"{file}\"/>\n"
        ));
    }
    s.push_str(" </Collection>\n</VTKFile>\n");
    crate::atomic::write_atomic(path, s.as_bytes())
}
