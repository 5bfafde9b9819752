//! The core's [`FaceHalo`] between MPI ranks (seed section 3.2.2): [`MpiTransport`] moves
//! particles and reductions over MPI_COMM_WORLD, and [`mpi_halo`] gives each rank the faces of its
//! sub-domain in the regular split of the box ([`split_domain`]).
//!
//! Sends are non-blocking, so no order in which ranks pair up can deadlock, and messages grow with
//! the halo (no fixed buffer, no abort on a busy face).

use crate::decomposition::split_domain;
use crate::wire;
use mpi::collective::SystemOperation;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use sphdem_core::fields::Fields;
use sphdem_core::halo::{Boundaries, Face, FaceHalo, Transform, Transport};
use sphdem_core::particle::Particle;
use sphdem_core::species::Species;
use sphdem_core::vector::Vector;

/// Particles and reductions over MPI_COMM_WORLD. MPI is called only by the thread that owns the
/// particle data (the rayon workers never communicate), which MPI_THREAD_FUNNELED allows; hence
/// Send and Sync.
pub struct MpiTransport {
    world: SimpleCommunicator,
}

// SAFETY: see the type's comment: the communicator is only used from the main thread.
unsafe impl Send for MpiTransport {}
// SAFETY: as above.
unsafe impl Sync for MpiTransport {}

impl Transport for MpiTransport {
    fn rank(&self) -> usize {
        self.world.rank() as usize
    }

    fn size(&self) -> usize {
        self.world.size() as usize
    }

    fn swap<V: Vector, P: Fields<V>>(
        &self,
        to: Option<usize>,
        from: Option<usize>,
        tag: i32,
        send: &[P],
        out: &mut Vec<P>,
    ) {
        let world = &self.world;
        let mut bytes = Vec::new();
        wire::encode(send, &mut bytes);
        let bytes = &bytes[..];
        mpi::request::scope(|scope| {
            let request = to.map(|r| {
                world
                    .process_at_rank(r as i32)
                    .immediate_send_with_tag(scope, bytes, tag)
            });
            if let Some(r) = from {
                let (got, _) = world
                    .process_at_rank(r as i32)
                    .receive_vec_with_tag::<u8>(tag);
                wire::decode(&got, out);
            }
            if let Some(request) = request {
                request.wait();
            }
        });
    }

    fn min_all(&self, x: f64) -> f64 {
        let mut out = x;
        self.world
            .all_reduce_into(&x, &mut out, SystemOperation::min());
        out
    }

    fn sum_all(&self, xs: &mut [f64]) {
        let local = xs.to_vec();
        self.world
            .all_reduce_into(&local[..], xs, SystemOperation::sum());
    }
}

/// The halo of one MPI rank, for the particles of species `P` (the fluid by default).
pub type MpiHalo<V, P = Particle<V>> = FaceHalo<V, MpiTransport, P>;

/// The halo of this rank of `world` in the split `split` (ranks numbered as in
/// [`split_domain`], axis 0 fastest) of the global box `bounds`: faces between sub-domains lead to
/// the neighbouring rank, faces on the box are periodic (to the rank across, or this rank itself
/// when the axis is not split), mirror walls or closed. Each species has its own halo, over its
/// own communicator (a duplicate of the world), so the messages of two species never mix.
pub fn mpi_halo<V: Vector, P: Species<V>>(
    world: SimpleCommunicator,
    bounds: Boundaries<V>,
    split: &[usize],
) -> MpiHalo<V, P> {
    let nd = V::NDIM;
    let rank = world.rank() as usize;
    assert_eq!(
        split.iter().product::<usize>(),
        world.size() as usize,
        "the split covers every rank"
    );
    let lo: Vec<f64> = (0..nd).map(|d| bounds.lower.get(d)).collect();
    let hi: Vec<f64> = (0..nd).map(|d| bounds.upper.get(d)).collect();
    let subs = split_domain(
        &lo,
        &hi,
        &bounds.periodic[..nd],
        &bounds.ghost[..2 * nd],
        split,
    );
    let me = &subs[rank];
    let faces = (0..nd)
        .map(|d| {
            [0, 1].map(|side| {
                let across = usize::try_from(me.face_neighbour(d, side)).ok();
                let n = split[d];
                let on_box = if side == 0 {
                    me.coords[d] == 0
                } else {
                    me.coords[d] + 1 == n
                };
                match (on_box, n) {
                    (false, _) => Face::Rank(
                        across.expect("a face between sub-domains has a rank beyond it"),
                        Transform::identity(),
                    ),
                    (true, 1) => Face::of_box(&bounds, d, side, None),
                    // periodic: the rank across the box; otherwise a wall (`across` unused)
                    (true, _) => Face::of_box(&bounds, d, side, across),
                }
            })
        })
        .collect();
    let (lower, upper) = (V::from_slice(&me.lower), V::from_slice(&me.upper));
    FaceHalo::with_faces(MpiTransport { world }, bounds, lower, upper, faces)
}
