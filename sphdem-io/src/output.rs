//! Output files `BDDDDD_NN.vtu` (seed section 5): Float32 arrays as the original, for ParaView.
//!
//! Every declared field of the species ([`sphdem_core::fields::Fields`]) is an array, named as
//! the field (the fluid's dens, press, tag, iam, v, vhat, h, mass, colour, f, ff, fb, fv, fp, ...;
//! a DEM grain's radius, omega, contacts, ...); vectors have three components (zero beyond NDIM),
//! tags are Int64, kinds Int32. Positions and velocities pass through the user's `r_filter` and
//! `v_filter` first.

use crate::restart::to_array;
use crate::vtk::{Array, Encoding, Values, Vtu};
use crate::IoError;
use sphdem_core::fields::{Fields, Role, Values as FieldValues};
use sphdem_core::vector::Vector;
use std::path::Path;

/// The output VTU of `particles` at time `time`.
pub fn output_vtu<V: Vector, P: Fields<V>>(
    particles: &[P],
    time: f64,
    r_filter: impl Fn(V) -> V,
    v_filter: impl Fn(V, V) -> V,
) -> Vtu {
    let columns = P::columns(particles);
    let positions: Vec<V> = columns
        .iter()
        .find(|c| c.role == Role::Position)
        .map(|c| match &c.values {
            FieldValues::F64(v) => v.chunks_exact(3).map(V::from_slice).collect(),
            _ => Vec::new(),
        })
        .unwrap_or_default();
    let (mut points, mut point_data) = (None, Vec::new());
    for mut c in columns {
        if let FieldValues::F64(v) = &mut c.values {
            match c.role {
                Role::Position => {
                    for x in v.chunks_exact_mut(3) {
                        x.copy_from_slice(&r_filter(V::from_slice(x)).to_xyz());
                    }
                }
                Role::Velocity => {
                    for (x, r) in v.chunks_exact_mut(3).zip(&positions) {
                        x.copy_from_slice(&v_filter(V::from_slice(x), *r).to_xyz());
                    }
                }
                _ => {}
            }
        }
        let role = c.role;
        let a = to_array(c);
        let a = Array {
            values: match a.values {
                Values::F64(v) => Values::F32(v.iter().map(|&x| x as f32).collect()),
                Values::U64(v) => Values::I64(v.iter().map(|&x| x as i64).collect()),
                other => other,
            },
            ..a
        };
        if role == Role::Position {
            points = Some(Array {
                name: "Points".into(),
                ..a
            });
        } else {
            point_data.push(a);
        }
    }
    Vtu {
        field: vec![Array::new("TIME", 1, Values::F64(vec![time]))],
        points,
        point_data,
    }
}

/// Write the output VTU of `particles` to `path`.
pub fn write_output<V: Vector, P: Fields<V>>(
    path: &Path,
    encoding: Encoding,
    particles: &[P],
    time: f64,
    r_filter: impl Fn(V) -> V,
    v_filter: impl Fn(V, V) -> V,
) -> Result<Vtu, IoError> {
    let vtu = output_vtu(particles, time, r_filter, v_filter);
    vtu.write(path, encoding)?;
    Ok(vtu)
}
