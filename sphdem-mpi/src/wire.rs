//! Particles on the wire: a [`Particle`] travels between ranks as its own bytes. Every rank runs
//! the same binary on the same kind of machine (an MPI job), and a particle has no padding (all
//! its fields are 8-byte numbers; [`Kind`](sphdem_core::particle::Kind) is stored in 8 bytes), so
//! the bytes of a valid particle are a valid particle again on arrival.

use sphdem_core::particle::Particle;
use sphdem_core::vector::Vector;
use std::mem::size_of;

/// Size of a particle with no padding: nine vectors, seven scalars, kind and tag.
const fn packed_size(ndim: usize) -> usize {
    (9 * ndim + 9) * 8
}

fn assert_unpadded<V: Vector>() {
    assert_eq!(
        size_of::<Particle<V>>(),
        packed_size(V::NDIM),
        "Particle gained padding or a field: update sphdem-mpi/src/wire.rs"
    );
}

/// The bytes of `particles`.
pub fn as_bytes<V: Vector>(particles: &[Particle<V>]) -> &[u8] {
    assert_unpadded::<V>();
    // SAFETY: Particle is repr(C), Copy and without padding (checked above), so every byte of
    // the slice is initialised; the length is the slice's size in bytes.
    unsafe {
        std::slice::from_raw_parts(
            particles.as_ptr().cast::<u8>(),
            std::mem::size_of_val(particles),
        )
    }
}

/// Append the particles whose bytes are `bytes` (made by [`as_bytes`] in the same program) to `out`.
pub fn extend_from_bytes<V: Vector>(out: &mut Vec<Particle<V>>, bytes: &[u8]) {
    assert_unpadded::<V>();
    let size = size_of::<Particle<V>>();
    assert_eq!(bytes.len() % size, 0, "a message holds whole particles");
    let n = bytes.len() / size;
    out.reserve(n);
    // SAFETY: the capacity holds n more particles; the bytes are those of n valid particles of
    // this program (as_bytes on another rank running the same binary), copied byte for byte into
    // properly aligned storage before the length is extended.
    unsafe {
        let dst = out.as_mut_ptr().add(out.len()).cast::<u8>();
        std::ptr::copy_nonoverlapping(bytes.as_ptr(), dst, bytes.len());
        out.set_len(out.len() + n);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec2, DVec3};
    use sphdem_core::particle::Kind;
    use sphdem_core::vector::Vec1;

    fn round_trip<V: Vector>(r: V) {
        let mut p = Particle::sph(42, r, r, 1000.0, 0.5, 0.1);
        p.iam = Kind::DemBoundary;
        p.colour = -3.0;
        let ps = vec![p, Particle::default()];
        let mut back = vec![Particle::default()];
        extend_from_bytes(&mut back, as_bytes(&ps));
        assert_eq!(&back[1..], &ps[..]);
    }

    #[test]
    fn particles_survive_the_wire_in_every_dimension() {
        round_trip(Vec1(0.3));
        round_trip(DVec2::new(0.3, -1.0));
        round_trip(DVec3::new(0.3, -1.0, 2.5));
    }
}
