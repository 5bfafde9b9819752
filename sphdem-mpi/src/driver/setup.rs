//! `setup NAME`: check the initial particles and write the step-0 files of seed section 3.2.3
//! (restart, Globals and Domain files).

use super::DriverError;
use crate::decomposition::split_domain;
use sphdem_core::diagnostics::summarise;
use sphdem_core::globals::Globals;
use sphdem_core::halo::SerialHalo;
use sphdem_core::params::Params;
use sphdem_core::particle::Particle;
use sphdem_core::prelude::ParticleData;
use sphdem_core::vector::Vector;
use sphdem_io::globals_file::GlobalsFile;
use sphdem_io::restart::{write_restart, Restart};
use sphdem_io::{domain_file, naming};
use std::collections::HashSet;

/// The arguments every `setup` takes.
#[derive(clap::Args, Debug, Clone)]
pub struct SetupArgs {
    /// Base name of the initial data files (e.g. `tg` writes tgRestart00000_00.vtu, ...)
    #[arg(value_name = "NAME")]
    pub name: String,
    /// Replace existing files of the same name
    #[arg(long)]
    pub force: bool,
}

fn check_particles<V: Vector>(ps: &[Particle<V>], params: &Params) -> Result<(), DriverError> {
    if ps.is_empty() {
        return Err(DriverError::Usage("setup created no particles".into()));
    }
    let mut tags = HashSet::with_capacity(ps.len());
    for p in ps {
        if !tags.insert(p.tag) {
            return Err(DriverError::Usage(format!(
                "two particles have tag {}; tags must be unique",
                p.tag
            )));
        }
        let inside = (0..V::NDIM).all(|d| {
            let x = p.r.get(d);
            x >= params.rmin[d] && x <= params.rmax[d]
        });
        if !inside || !p.r.is_finite() {
            return Err(DriverError::Usage(format!(
                "particle {} at {:?} is outside the domain RMIN {:?} RMAX {:?}",
                p.tag,
                p.r,
                &params.rmin[..V::NDIM],
                &params.rmax[..V::NDIM]
            )));
        }
        if !(p.mass > 0.0 && p.h > 0.0 && p.dens > 0.0 && p.v.is_finite()) {
            return Err(DriverError::Usage(format!(
                "particle {} needs positive mass, h and density and a finite velocity",
                p.tag
            )));
        }
    }
    Ok(())
}

/// Write the initial files of `particles` with `params` under the base name of `args`.
pub fn write_initial<V: Vector>(
    args: &SetupArgs,
    particles: Vec<Particle<V>>,
    params: Params,
) -> Result<(), DriverError> {
    super::refuse_multiple_ranks(
        "setup writes the initial files on one process",
        "run setup without mpirun (any number of ranks can then run it)",
    )?;
    params.validate()?;
    check_particles(&particles, &params)?;
    let name = &args.name;
    super::require_parent_dir(name)?;
    let restart = naming::restart_vtu(name, 0, 0);
    if restart.exists() && !args.force {
        return Err(DriverError::Usage(format!(
            "{} exists; choose another NAME or pass --force to replace it",
            restart.display()
        )));
    }
    let nd = V::NDIM;
    let sub = split_domain(
        &params.rmin[..nd],
        &params.rmax[..nd],
        &params.periodic[..nd],
        &params.ghost[..2 * nd],
        &vec![1; nd],
    );
    let globals = Globals::default();
    let data = ParticleData::new(
        particles,
        2.0,
        Box::new(SerialHalo::new(params.boundaries::<V>())),
        globals.clone(),
    );
    write_restart(
        &restart,
        &Restart::new(data.locals().to_vec(), params.clone(), globals.clone(), 1),
    )?;
    GlobalsFile::create(&naming::globals(name, 0))?.append(&globals, &summarise(&data))?;
    domain_file::write_domain(
        &naming::domain(name, 0),
        0,
        &sub[0].lower,
        &sub[0].upper,
        &sub[0].neighbours,
    )?;
    eprintln!(
        "setup: wrote {} ({} particles, {}D)",
        restart.display(),
        data.locals().len(),
        nd
    );
    Ok(())
}
