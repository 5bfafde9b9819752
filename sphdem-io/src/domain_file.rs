//! The Domain file `BDomainNN.dat` (seed section 5): one line with the rank, then min and max of
//! its sub-domain per axis, then the 3^NDIM neighbour ranks (−1 for none; last index fastest).

use crate::IoError;
use std::path::Path;

/// Write the Domain file of one rank.
pub fn write_domain(
    path: &Path,
    rank: usize,
    lower: &[f64],
    upper: &[f64],
    neighbours: &[i64],
) -> Result<(), IoError> {
    let mut fields = vec![rank.to_string()];
    for (lo, hi) in lower.iter().zip(upper) {
        fields.push(format!("{lo:.17e}"));
        fields.push(format!("{hi:.17e}"));
    }
    fields.extend(neighbours.iter().map(|n| n.to_string()));
    let mut text = fields.join(" ");
    text.push('\n');
    crate::atomic::write_atomic(path, text.as_bytes())
}
