//! `sphdem inspect NAME STEP`: what the restart of output STEP of run NAME holds (time, step,
//! dt, particles by kind, the rank files, the parameters and further constants), on one screen.
//! Works for any project (fluid or DEM, any dimension): it reads the files as VTK, not as one
//! project's particles.

use sphdem_core::particle::Kind;
use sphdem_io::naming;
use sphdem_io::vtk::Vtu;
use sphdem_mpi::driver::{restart_path, DriverError};
use std::collections::BTreeMap;
use std::fmt::Write;

/// The name of particle kind `iam`, as the seed's `iam` values.
fn kind_name(iam: i64) -> String {
    let kinds = [
        (Kind::Sph, "fluid (SPH)"),
        (Kind::SphBoundary, "SPH boundary"),
        (Kind::Immovable, "immovable"),
        (Kind::Boundary, "repulsive boundary"),
        (Kind::Ghost, "ghost"),
        (Kind::Dem, "DEM grains"),
        (Kind::DemBoundary, "fixed DEM grains"),
    ];
    kinds
        .iter()
        .find(|(k, _)| *k as i64 == iam)
        .map_or_else(|| format!("kind {iam}"), |(_, name)| name.to_string())
}

/// Field data that are globals, not parameters.
const GLOBALS: [&str; 6] = ["TIME", "STEP", "DT", "OUTPUT", "CUSTOM", "PIECES"];

/// The parameters only the fluid uses (every restart carries them), left out of the listing of
/// a restart that holds no fluid particle.
const FLUID_ONLY: [&str; 12] = [
    "GAMMA",
    "PRB",
    "REFD",
    "DENS",
    "SPSOUND",
    "VISCOSITY",
    "HFAC",
    "PSEP",
    "CFL",
    "SHIFTING",
    "DAMPTIME",
    "DENS_DROP",
];

/// A number as short as reads well: exact where that is short ("0.5", "1000"), else to six
/// decimals ("14285.714286") or six significant digits ("1.234568e-7").
fn number(x: f64) -> String {
    let exact = format!("{x}");
    if exact.len() <= 10 {
        exact
    } else if x.abs() >= 1e-3 {
        let fixed = format!("{x:.6}");
        fixed
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    } else {
        format!("{x:.6e}")
    }
}

/// Numbers separated by spaces.
fn numbers(v: &[f64]) -> String {
    v.iter().map(|x| number(*x)).collect::<Vec<_>>().join(" ")
}

/// The report of `sphdem inspect NAME STEP`.
pub fn inspect(name: &str, step: u64) -> Result<String, DriverError> {
    let first = restart_path(name, step)?;
    let vtu = Vtu::read(&first)?;
    let field = |n: &str| vtu.field(n).map(|a| a.values.to_f64());
    let one = |n: &str| -> Result<f64, DriverError> {
        field(n).and_then(|v| v.first().copied()).ok_or_else(|| {
            DriverError::Usage(format!(
                "{}: no {n} field; not a sphdem restart file (a restart is BRestartDDDDD_NN.vtu)",
                first.display()
            ))
        })
    };
    let pieces = one("PIECES")? as usize;
    let mut kinds: BTreeMap<i64, usize> = BTreeMap::new();
    let mut per_piece = Vec::new();
    for piece in 0..pieces {
        let other;
        let part = if piece == 0 {
            &vtu
        } else {
            other = Vtu::read(&naming::restart_vtu(name, step, piece))?;
            &other
        };
        let n = part.num_points();
        per_piece.push(n);
        match part.point_array("iam") {
            Some(iam) => {
                for k in iam.values.to_f64() {
                    *kinds.entry(k as i64).or_default() += 1;
                }
            }
            None => *kinds.entry(Kind::Sph as i64).or_default() += n,
        }
    }
    let total: usize = per_piece.iter().sum();
    let mut s = String::new();
    let _ = writeln!(s, "{} (output {step} of run {name:?})", first.display());
    let _ = writeln!(
        s,
        "  time {}   step {}   dt {}   output {}",
        number(one("TIME")?),
        one("STEP")?,
        number(one("DT")?),
        one("OUTPUT")?
    );
    let by_kind: Vec<String> = kinds
        .iter()
        .map(|(k, n)| format!("{n} {}", kind_name(*k)))
        .collect();
    let _ = writeln!(s, "  particles {total}: {}", by_kind.join(", "));
    let counts: Vec<String> = per_piece.iter().map(|n| n.to_string()).collect();
    let _ = match pieces {
        1 => writeln!(s, "  pieces 1 (one rank file, _00)"),
        _ => writeln!(
            s,
            "  pieces {pieces} (rank files _00 to _{:02}), particles in each: {}",
            pieces - 1,
            counts.join(", ")
        ),
    };
    let fields: Vec<&str> = vtu.point_data.iter().map(|a| a.name.as_str()).collect();
    let _ = writeln!(s, "  per particle: position, {}", fields.join(", "));
    let grains_only = kinds
        .keys()
        .all(|&k| k == Kind::Dem as i64 || k == Kind::DemBoundary as i64);
    let _ = writeln!(
        s,
        "  parameters (customConstants.rs names){}:",
        if grains_only {
            "; the fluid's are left out (no fluid particles)"
        } else {
            ""
        }
    );
    let params: Vec<String> = vtu
        .field
        .iter()
        .filter(|a| !GLOBALS.contains(&a.name.as_str()))
        .filter(|a| !(grains_only && FLUID_ONLY.contains(&a.name.as_str())))
        .map(|a| format!("{} = {}", a.name, numbers(&a.values.to_f64())))
        .collect();
    // two to a line, in columns
    for pair in params.chunks(2) {
        let _ = writeln!(
            s,
            "    {:<44}{}",
            pair[0],
            pair.get(1).map_or("", |p| p.as_str())
        );
    }
    if let Some(custom) = field("CUSTOM").filter(|c| c.iter().any(|x| *x != 0.0)) {
        let _ = writeln!(s, "  custom globals: {}", numbers(&custom));
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_well() {
        assert_eq!(number(0.5), "0.5");
        assert_eq!(number(1000.0), "1000");
        assert_eq!(number(1e4 / 0.7), "14285.714286");
        assert_eq!(number(2.0013750000000528), "2.001375");
        assert_eq!(number(1.2345678e-7), "1.234568e-7");
        assert_eq!(kind_name(11), "DEM grains");
        assert_eq!(kind_name(99), "kind 99");
    }
}
