//! Particles on the wire: the explicit little-endian encoding of a [`Particle`] that travels
//! between ranks (every field, in a fixed order), rather than a copy of its memory (which the
//! original did, original-behaviour.md section 7, item 13: it ties the message to one compiler's
//! layout and copies padding).

use sphdem_core::particle::{Kind, Particle};
use sphdem_core::vector::Vector;

/// The vector fields of a particle, in wire order.
fn vectors<V: Vector>(p: &mut Particle<V>) -> [&mut V; 9] {
    [
        &mut p.r,
        &mut p.vhat,
        &mut p.v,
        &mut p.v0,
        &mut p.f,
        &mut p.fp,
        &mut p.fv,
        &mut p.fb,
        &mut p.ff,
    ]
}

/// The scalar fields of a particle, in wire order.
fn scalars<V: Vector>(p: &mut Particle<V>) -> [&mut f64; 6] {
    [
        &mut p.dens,
        &mut p.mass,
        &mut p.h,
        &mut p.dddt,
        &mut p.press,
        &mut p.colour,
    ]
}

/// Bytes per particle: tag (8), kind (4), then the vectors and scalars as f64.
pub const fn encoded_size(ndim: usize) -> usize {
    8 + 4 + 8 * (9 * ndim + 6)
}

/// Append the encoding of `particles` to `out`.
pub fn encode<V: Vector>(particles: &[Particle<V>], out: &mut Vec<u8>) {
    out.reserve(particles.len() * encoded_size(V::NDIM));
    for p in particles {
        let mut p = *p;
        out.extend_from_slice(&p.tag.to_le_bytes());
        out.extend_from_slice(&(p.iam as i32).to_le_bytes());
        for v in vectors(&mut p) {
            for d in 0..V::NDIM {
                out.extend_from_slice(&v.get(d).to_le_bytes());
            }
        }
        for x in scalars(&mut p) {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }
}

/// Append the particles encoded in `bytes` by [`encode`] (on any rank) to `out`.
///
/// Panics if `bytes` is not a whole number of particles of this dimension or holds an unknown
/// kind: a message from another program, which an MPI job of one program never receives.
pub fn decode<V: Vector>(bytes: &[u8], out: &mut Vec<Particle<V>>) {
    let size = encoded_size(V::NDIM);
    assert_eq!(bytes.len() % size, 0, "a message holds whole particles");
    out.reserve(bytes.len() / size);
    for chunk in bytes.chunks_exact(size) {
        let mut words = chunk[12..]
            .chunks_exact(8)
            .map(|w| f64::from_le_bytes(w.try_into().expect("8-byte words")));
        let code = i32::from_le_bytes(chunk[8..12].try_into().expect("4-byte kind"));
        let mut p = Particle::<V> {
            tag: u64::from_le_bytes(chunk[..8].try_into().expect("8-byte tag")),
            iam: Kind::from_code(code).expect("a particle kind of this program"),
            ..Default::default()
        };
        for v in vectors(&mut p) {
            for d in 0..V::NDIM {
                v.set(d, words.next().expect("encoded_size covers every field"));
            }
        }
        for x in scalars(&mut p) {
            *x = words.next().expect("encoded_size covers every field");
        }
        out.push(p);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec2, DVec3};
    use sphdem_core::vector::Vec1;

    /// A particle with every field different, so a field dropped or swapped on the wire shows.
    fn distinct<V: Vector>(tag: u64) -> Particle<V> {
        let mut p = Particle::<V> {
            tag,
            iam: Kind::DemBoundary,
            ..Default::default()
        };
        let mut k = 0.5;
        for v in vectors(&mut p) {
            for d in 0..V::NDIM {
                v.set(d, k);
                k += 1.25;
            }
        }
        for x in scalars(&mut p) {
            *x = k;
            k -= 3.5;
        }
        p
    }

    fn round_trip<V: Vector>() {
        let ps = vec![
            distinct::<V>(u64::MAX - 3),
            Particle::default(),
            distinct::<V>(7),
        ];
        let mut bytes = Vec::new();
        encode(&ps, &mut bytes);
        assert_eq!(bytes.len(), 3 * encoded_size(V::NDIM));
        let mut back = vec![Particle::default()];
        decode(&bytes, &mut back);
        assert_eq!(&back[1..], &ps[..]);
    }

    #[test]
    fn every_field_survives_the_wire_in_every_dimension() {
        round_trip::<Vec1>();
        round_trip::<DVec2>();
        round_trip::<DVec3>();
    }
}
