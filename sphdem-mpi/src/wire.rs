//! Particles on the wire: the explicit little-endian encoding of a particle of any species that
//! travels between ranks, every declared field in declaration order
//! ([`sphdem_core::fields::Fields`]), rather than a copy of its memory (which the original did,
//! original-behaviour.md section 7, item 13: it ties the message to one compiler's layout and
//! copies padding).

use sphdem_core::fields::Fields;
use sphdem_core::vector::Vector;

/// Append the encoding of `particles` to `out`.
pub fn encode<V: Vector, P: Fields<V>>(particles: &[P], out: &mut Vec<u8>) {
    out.reserve(particles.len() * P::encoded_size());
    for p in particles {
        p.encode(out);
    }
}

/// Append the particles encoded in `bytes` by [`encode`] (on any rank) to `out`.
///
/// Panics if `bytes` is not a whole number of particles of this species and dimension or holds an
/// unknown kind: a message from another program, which an MPI job of one program never receives.
pub fn decode<V: Vector, P: Fields<V>>(bytes: &[u8], out: &mut Vec<P>) {
    let size = P::encoded_size();
    assert_eq!(bytes.len() % size, 0, "a message holds whole particles");
    out.reserve(bytes.len() / size);
    let mut rest = bytes;
    while !rest.is_empty() {
        out.push(P::decode(&mut rest));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec2, DVec3};
    use sphdem_core::particle::{Kind, Particle};
    use sphdem_core::vector::Vec1;

    /// A particle with every field different, so a field dropped or swapped on the wire shows.
    fn distinct<V: Vector>(tag: u64) -> Particle<V> {
        let mut k = 0.5;
        let mut next = || {
            k += 1.25;
            k
        };
        let mut vector = || V::from_slice(&[next(), next(), next()]);
        let [r, vhat, v, v0, f, fp, fv, fb, ff, normal] = [(); 10].map(|_| vector());
        let mut next = || {
            k -= 3.5;
            k
        };
        Particle {
            tag,
            iam: Kind::DemBoundary,
            r,
            vhat,
            v,
            v0,
            f,
            fp,
            fv,
            fb,
            ff,
            dens: next(),
            mass: next(),
            h: next(),
            dddt: next(),
            press: next(),
            colour: next(),
            porosity: next(),
            normal,
            omega: next(),
        }
    }

    fn round_trip<V: Vector>() {
        let ps = vec![
            distinct::<V>(u64::MAX - 3),
            Particle::default(),
            distinct::<V>(7),
        ];
        let mut bytes = Vec::new();
        encode(&ps, &mut bytes);
        // tag (8), kind (4), 10 vectors and 8 scalars as f64
        assert_eq!(bytes.len(), 3 * (8 + 4 + 8 * (10 * V::NDIM + 8)));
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
