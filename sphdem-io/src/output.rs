//! Output files `BDDDDD_NN.vtu` (seed section 5): Float32 arrays as the original, for ParaView.
//!
//! Arrays: dens, press, tag, iam, v, vhat, h, mass, colour, f, ff, fb, fv, fp; vectors with three
//! components (zero beyond NDIM). Positions and velocities pass through the user's `r_filter` and
//! `v_filter` first.

use crate::vtk::{Array, Encoding, Values, Vtu};
use crate::IoError;
use sphdem_core::particle::Particle;
use sphdem_core::vector::Vector;
use std::path::Path;

fn vec3<V: Vector>(ps: &[Particle<V>], get: impl Fn(&Particle<V>) -> V) -> Values {
    Values::F32(
        ps.iter()
            .flat_map(|p| get(p).to_xyz().map(|x| x as f32))
            .collect(),
    )
}

fn scalar<V: Vector>(ps: &[Particle<V>], get: impl Fn(&Particle<V>) -> f64) -> Values {
    Values::F32(ps.iter().map(|p| get(p) as f32).collect())
}

/// The output VTU of `particles` at time `time`.
pub fn output_vtu<V: Vector>(
    particles: &[Particle<V>],
    time: f64,
    r_filter: impl Fn(V) -> V,
    v_filter: impl Fn(V, V) -> V,
) -> Vtu {
    let ps = particles;
    let point_data = vec![
        Array::new("dens", 1, scalar(ps, |p| p.dens)),
        Array::new("press", 1, scalar(ps, |p| p.press)),
        Array::new(
            "tag",
            1,
            Values::I64(ps.iter().map(|p| p.tag as i64).collect()),
        ),
        Array::new(
            "iam",
            1,
            Values::I32(ps.iter().map(|p| p.iam as i32).collect()),
        ),
        Array::new("v", 3, vec3(ps, |p| v_filter(p.v, p.r))),
        Array::new("vhat", 3, vec3(ps, |p| v_filter(p.vhat, p.r))),
        Array::new("h", 1, scalar(ps, |p| p.h)),
        Array::new("mass", 1, scalar(ps, |p| p.mass)),
        Array::new("colour", 1, scalar(ps, |p| p.colour)),
        Array::new("f", 3, vec3(ps, |p| p.f)),
        Array::new("ff", 3, vec3(ps, |p| p.ff)),
        Array::new("fb", 3, vec3(ps, |p| p.fb)),
        Array::new("fv", 3, vec3(ps, |p| p.fv)),
        Array::new("fp", 3, vec3(ps, |p| p.fp)),
    ];
    Vtu {
        field: vec![Array::new("TIME", 1, Values::F64(vec![time]))],
        points: Some(Array::new("Points", 3, vec3(ps, |p| r_filter(p.r)))),
        point_data,
    }
}

/// Write the output VTU of `particles` to `path`.
pub fn write_output<V: Vector>(
    path: &Path,
    encoding: Encoding,
    particles: &[Particle<V>],
    time: f64,
    r_filter: impl Fn(V) -> V,
    v_filter: impl Fn(V, V) -> V,
) -> Result<Vtu, IoError> {
    let vtu = output_vtu(particles, time, r_filter, v_filter);
    vtu.write(path, encoding)?;
    Ok(vtu)
}
