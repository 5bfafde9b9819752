//! Restart files `BRestartDDDDD_NN.vtu`: every evolving quantity in Float64 (positions included),
//! plus the run's [`Params`] and [`Globals`] as field data, so that a run restarted from one
//! continues bit for bit (the original's restarts were lossy: original-behaviour.md section 5).

use crate::vtk::{Array, Encoding, Values, Vtu};
use crate::IoError;
use sphdem_core::globals::Globals;
use sphdem_core::params::Params;
use sphdem_core::particle::{Kind, Particle};
use sphdem_core::vector::Vector;
use std::path::Path;

/// Everything a run needs to continue.
#[derive(Clone, Debug, PartialEq)]
pub struct Restart<V: Vector> {
    /// The particles of this rank.
    pub particles: Vec<Particle<V>>,
    /// The run-time constants.
    pub params: Params,
    /// Time, step, timestep, output number.
    pub globals: Globals,
    /// How many rank files (`_NN`) make up this output.
    pub pieces: u64,
}

type VecField<V> = (&'static str, fn(&Particle<V>) -> V, fn(&mut Particle<V>, V));
type ScalarField<V> = (
    &'static str,
    fn(&Particle<V>) -> f64,
    fn(&mut Particle<V>, f64),
);

fn vector_fields<V: Vector>() -> [VecField<V>; 7] {
    [
        ("v", |p| p.v, |p, x| p.v = x),
        ("vhat", |p| p.vhat, |p, x| p.vhat = x),
        ("f", |p| p.f, |p, x| p.f = x),
        ("fp", |p| p.fp, |p, x| p.fp = x),
        ("fv", |p| p.fv, |p, x| p.fv = x),
        ("fb", |p| p.fb, |p, x| p.fb = x),
        ("ff", |p| p.ff, |p, x| p.ff = x),
    ]
}

fn scalar_fields<V: Vector>() -> [ScalarField<V>; 6] {
    [
        ("dens", |p| p.dens, |p, x| p.dens = x),
        ("dddt", |p| p.dddt, |p, x| p.dddt = x),
        ("press", |p| p.press, |p, x| p.press = x),
        ("h", |p| p.h, |p, x| p.h = x),
        ("mass", |p| p.mass, |p, x| p.mass = x),
        ("colour", |p| p.colour, |p, x| p.colour = x),
    ]
}

fn xyz<V: Vector>(ps: &[Particle<V>], get: impl Fn(&Particle<V>) -> V) -> Values {
    Values::F64(ps.iter().flat_map(|p| get(p).to_xyz()).collect())
}

/// Write a restart file.
pub fn write_restart<V: Vector>(path: &Path, r: &Restart<V>) -> Result<(), IoError> {
    let ps = &r.particles;
    let g = &r.globals;
    let mut field: Vec<Array> = r
        .params
        .to_fields()
        .into_iter()
        .map(|(name, v)| Array::new(name, v.len(), Values::F64(v)))
        .collect();
    field.push(Array::new("TIME", 1, Values::F64(vec![g.time])));
    field.push(Array::new("STEP", 1, Values::U64(vec![g.step])));
    field.push(Array::new("DT", 1, Values::F64(vec![g.dt])));
    field.push(Array::new("OUTPUT", 1, Values::U64(vec![g.out_step])));
    field.push(Array::new("CUSTOM", 9, Values::F64(g.custom.to_vec())));
    field.push(Array::new("PIECES", 1, Values::U64(vec![r.pieces])));
    let mut point_data = vec![
        Array::new("tag", 1, Values::U64(ps.iter().map(|p| p.tag).collect())),
        Array::new(
            "iam",
            1,
            Values::I32(ps.iter().map(|p| p.iam as i32).collect()),
        ),
    ];
    for (name, get, _) in vector_fields::<V>() {
        point_data.push(Array::new(name, 3, xyz(ps, get)));
    }
    for (name, get, _) in scalar_fields::<V>() {
        point_data.push(Array::new(
            name,
            1,
            Values::F64(ps.iter().map(get).collect()),
        ));
    }
    Vtu {
        field,
        points: Some(Array::new("Points", 3, xyz(ps, |p| p.r))),
        point_data,
    }
    .write(path, Encoding::Raw)
}

/// Read a restart file written by [`write_restart`], checking it is complete and matches NDIM.
pub fn read_restart<V: Vector>(path: &Path) -> Result<Restart<V>, IoError> {
    let vtu = Vtu::read(path)?;
    let bad = |what: String| {
        IoError::new(
            path,
            format!("{what}; it is not a complete sphdem restart file (re-run setup, or pick another output step)"),
        )
    };
    let f64s = |a: &Array| match &a.values {
        Values::F64(v) => Some(v.clone()),
        _ => None,
    };
    let params = Params::from_fields(|name| vtu.field(name).and_then(f64s))
        .map_err(|name| bad(format!("parameter {name} is missing")))?;
    if params.ndim != V::NDIM {
        return Err(IoError::new(
            path,
            format!(
                "holds {}-dimensional data but this program was built for NDIM = {}; use the project that wrote it",
                params.ndim,
                V::NDIM
            ),
        ));
    }
    let one_f64 = |name: &str| {
        vtu.field(name)
            .and_then(f64s)
            .and_then(|v| v.first().copied())
            .ok_or_else(|| bad(format!("field {name} is missing")))
    };
    let one_u64 = |name: &str| match vtu.field(name).map(|a| &a.values) {
        Some(Values::U64(v)) if !v.is_empty() => Ok(v[0]),
        _ => Err(bad(format!("field {name} is missing"))),
    };
    let custom = vtu
        .field("CUSTOM")
        .and_then(f64s)
        .filter(|v| v.len() == 9)
        .ok_or_else(|| bad("field CUSTOM is missing".into()))?;
    let globals = Globals {
        time: one_f64("TIME")?,
        step: one_u64("STEP")?,
        dt: one_f64("DT")?,
        out_step: one_u64("OUTPUT")?,
        custom: custom.try_into().unwrap_or([0.0; 9]),
        ..Default::default()
    };
    let n = vtu.num_points();
    let array = |name: &str, comps: usize| -> Result<Vec<f64>, IoError> {
        let a = vtu
            .point_array(name)
            .ok_or_else(|| bad(format!("array {name} is missing")))?;
        match &a.values {
            Values::F64(v) if v.len() == n * comps => Ok(v.clone()),
            _ => Err(bad(format!("array {name} is not Float64 with {n} tuples"))),
        }
    };
    let mut particles = vec![Particle::<V>::default(); n];
    match vtu.points.as_ref().map(|a| &a.values) {
        Some(Values::F64(r)) if r.len() == 3 * n => {
            for (p, c) in particles.iter_mut().zip(r.chunks_exact(3)) {
                p.r = V::from_slice(c);
            }
        }
        _ => return Err(bad("positions are not Float64".into())),
    }
    match vtu.point_array("tag").map(|a| &a.values) {
        Some(Values::U64(t)) if t.len() == n => {
            for (p, &t) in particles.iter_mut().zip(t) {
                p.tag = t;
            }
        }
        _ => return Err(bad("array tag is missing".into())),
    }
    match vtu.point_array("iam").map(|a| &a.values) {
        Some(Values::I32(k)) if k.len() == n => {
            for (p, &k) in particles.iter_mut().zip(k) {
                p.iam = Kind::from_code(k)
                    .ok_or_else(|| bad(format!("particle kind {k} is unknown")))?;
            }
        }
        _ => return Err(bad("array iam is missing".into())),
    }
    for (name, _, set) in vector_fields::<V>() {
        let a = array(name, 3)?;
        for (p, c) in particles.iter_mut().zip(a.chunks_exact(3)) {
            set(p, V::from_slice(c));
        }
    }
    for (name, _, set) in scalar_fields::<V>() {
        let a = array(name, 1)?;
        for (p, &x) in particles.iter_mut().zip(&a) {
            set(p, x);
        }
    }
    for p in particles.iter_mut() {
        p.v0 = p.v;
    }
    Ok(Restart {
        particles,
        params,
        globals,
        pieces: one_u64("PIECES")?,
    })
}

/// Complete a restart read from rank file 0 (`first`, of output `step` of `base`) with the other
/// rank files of the same output, however many ranks wrote it, keeping the particles for which
/// `keep` is true: how a run on any number of ranks starts from a restart written by any other.
pub fn add_restart_pieces<V: Vector>(
    mut first: Restart<V>,
    base: &str,
    step: u64,
    keep: impl Fn(&Particle<V>) -> bool,
) -> Result<Restart<V>, IoError> {
    let first_path = crate::naming::restart_vtu(base, step, 0);
    first.particles.retain(&keep);
    for piece in 1..first.pieces as usize {
        let path = crate::naming::restart_vtu(base, step, piece);
        if !path.exists() {
            return Err(IoError::new(
                &path,
                format!(
                    "is missing: {} says output {step} has {} rank files",
                    first_path.display(),
                    first.pieces
                ),
            ));
        }
        let other = read_restart::<V>(&path)?;
        if (other.globals.time, other.globals.step) != (first.globals.time, first.globals.step) {
            return Err(IoError::new(
                &path,
                format!(
                    "is from step {} but {} from step {}; the files of two runs are mixed",
                    other.globals.step,
                    first_path.display(),
                    first.globals.step
                ),
            ));
        }
        first
            .particles
            .extend(other.particles.into_iter().filter(|p| keep(p)));
    }
    Ok(first)
}

/// All particles of restart output `step` of `base`, from every rank file.
pub fn read_restart_all<V: Vector>(base: &str, step: u64) -> Result<Restart<V>, IoError> {
    let first = read_restart::<V>(&crate::naming::restart_vtu(base, step, 0))?;
    add_restart_pieces(first, base, step, |_| true)
}
