//! The halo: the only door between a sub-domain and the rest of the world (DESIGN.md).
//!
//! A [`Halo`] migrates particles that left the local sub-domain, appends ghost copies of the
//! particles within a margin of its faces, keeps those ghosts in step with their owners, sums ghost
//! contributions back to owners, and performs global reductions. One implementation serves every
//! case: [`FaceHalo`], the halo of one sub-domain of a regular grid whose [`Face`]s lead to other
//! ranks, to this rank itself across a periodic box, to a mirror wall or nowhere, over a
//! [`Transport`]. [`SerialHalo`] is it on one process (the whole box, [`Alone`]); `sphdem-mpi`'s
//! MPI halo is it between ranks. DENS_DROP is a transform applied on the way through
//! (original-behaviour.md section 2.4).

mod carried;
pub mod exact_sum;
mod exchange;
mod face;
mod images;
mod serial;

pub use carried::Carried;
pub use exchange::{FaceHalo, Transport};
pub use face::Face;
pub use images::{ImageWriter, Images};
pub use serial::{Alone, SerialHalo};

use crate::error::SimError;
use crate::particle::Particle;
use crate::species::Species;
use crate::vector::Vector;

/// The global box and what happens at each of its faces (seed section 3.1.2).
#[derive(Clone, Debug, PartialEq)]
pub struct Boundaries<V: Vector> {
    /// Lower corner RMIN.
    pub lower: V,
    /// Upper corner RMAX.
    pub upper: V,
    /// `PERIODIC[d]`: the box wraps along axis d.
    pub periodic: [bool; 3],
    /// `GHOST[2d]`, `GHOST[2d+1]`: 0 none, 1 free-slip mirror, 2 no-slip mirror, at the lower/upper face.
    pub ghost: [u8; 6],
    /// `DENS_DROP[d]`: density added to fluid copies arriving from the lower side (subtracted from the upper).
    pub dens_drop: [f64; 3],
    /// `WALLS[2d]`, `WALLS[2d+1]`: wall particles line the lower/upper face of axis d, so a
    /// particle beyond it has crossed the wall. A face that is neither periodic, a mirror nor
    /// lined by walls is open: a particle leaving through it is removed.
    pub walls: [bool; 6],
}

/// An affine map applied to a particle when it is copied or moved through a face:
/// r' = flip∘r + shift, v' = vflip∘v (also v̂, v0), ρ' = ρ + dens_add (fluid only); each field
/// of a particle maps by its declared [`crate::fields::Role`].
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Transform<V: Vector> {
    /// ±1 per component of the position.
    pub flip: V,
    /// Added to the position after the flip.
    pub shift: V,
    /// ±1 per component of the velocities.
    pub vflip: V,
    /// Added to the density of fluid particles.
    pub dens_add: f64,
}

fn ones<V: Vector>() -> V {
    V::from_slice(&[1.0; 3])
}

impl<V: Vector> Transform<V> {
    /// The identity map.
    pub fn identity() -> Self {
        Transform {
            flip: ones(),
            shift: V::ZERO,
            vflip: ones(),
            dens_add: 0.0,
        }
    }

    /// A periodic shift by `shift` along one axis, with the density jump of DENS_DROP.
    pub fn periodic(axis: usize, shift: f64, dens_add: f64) -> Self {
        let mut t = Self::identity();
        t.shift.set(axis, shift);
        t.dens_add = dens_add;
        t
    }

    /// The mirror image in the plane x_axis = `wall`: slip flips the normal velocity,
    /// no-slip (GHOST = 2) negates the whole velocity.
    pub fn mirror(axis: usize, wall: f64, no_slip: bool) -> Self {
        let mut t = Self::identity();
        t.flip.set(axis, -1.0);
        t.shift.set(axis, 2.0 * wall);
        if no_slip {
            t.vflip = -t.vflip;
        } else {
            t.vflip.set(axis, -1.0);
        }
        t
    }

    /// The map "first `self`, then `next`".
    pub fn then(self, next: Transform<V>) -> Self {
        Transform {
            flip: self.flip.mul_elem(next.flip),
            shift: self.shift.mul_elem(next.flip) + next.shift,
            vflip: self.vflip.mul_elem(next.vflip),
            dens_add: self.dens_add + next.dens_add,
        }
    }
}

/// The operations that connect a sub-domain to its neighbours, for the particles of one species
/// `P` (each species has its own halo, with its own ghosts). Particles live in one array: the
/// `n_local` owned particles first, then the ghosts this halo appended.
pub trait Halo<V: Vector, P: Species<V> = Particle<V>>: Send + Sync {
    /// This process's rank and the number of ranks.
    fn rank(&self) -> usize;
    /// Number of ranks.
    fn size(&self) -> usize;
    /// The sub-domain [lower, upper] this rank owns.
    fn sub_domain(&self) -> (V, V);
    /// Forget the ghosts and move every particle of `particles` (locals only: the caller has
    /// removed the ghosts) that left the sub-domain to where it belongs (wrap, reflect, or send to
    /// its new owner; received particles are appended), and remove those that left through an
    /// open face, returning their tags. `step` and `time` label a blow-up error.
    fn migrate(
        &mut self,
        particles: &mut Vec<P>,
        step: u64,
        time: f64,
    ) -> Result<Vec<u64>, SimError>;
    /// Append to `particles` (locals only) ghost copies of every particle within `margin` of a face
    /// shared with a neighbour (including periodic and mirror images). Corners and edges are covered.
    fn make_ghosts(&mut self, particles: &mut Vec<P>, margin: f64);
    /// Refresh every ghost from its owner (same list and order as `make_ghosts`), after the owners'
    /// fields changed.
    fn sync_ghosts(&mut self, particles: &mut [P]);
    /// Refresh the ghost states of `states` (one per particle, in the particles' order: owned
    /// first, then ghosts) from their owners' states, as [`Halo::sync_ghosts`] does for the
    /// particles themselves: for a stage that steps a compact copy of the particles' motion.
    fn sync_states(&mut self, states: &mut [P::Ghost]);
    /// The ghosts of the last `make_ghosts` as images of this rank's owned particles, listed by
    /// owner, when one pass over the owners can make them all: none comes from another rank,
    /// and the maps compose (not so where DENS_DROP jumps the density on two axes). A stage may
    /// then write the ghosts' states in its own pass over the owners ([`Images::writer`]), which
    /// leaves them as [`Halo::sync_states`] would, instead of refreshing them in a pass after it.
    fn images(&self) -> Option<&Images<V>>;
    /// Refresh the ghost entries of `values` (one per particle, in the particles' order) from
    /// their owners' entries, as [`Halo::sync_ghosts`] does for the particles: for a value a
    /// stage keeps beside them ([`Carried`]).
    fn sync_carried(&mut self, values: &mut [Carried<V>]);
    /// Combine each ghost's contribution back into its owner with `add(owner, ghost)`.
    fn reverse_sum(&mut self, particles: &mut [P], add: &(dyn Fn(&mut P, &P) + Sync));
    /// Global minimum over ranks.
    fn min_all(&self, x: f64) -> f64;
    /// Global sums over ranks, element by element, in place.
    fn sum_all(&self, xs: &mut [f64]);
    /// Make a check collective: every rank gets its own error, and a rank whose check passed
    /// gets [`SimError::OtherRank`] when any other rank's failed (so no rank waits forever in
    /// the next exchange).
    fn agree(&self, local: Result<(), SimError>) -> Result<(), SimError> {
        let ok = if local.is_ok() { 1.0 } else { 0.0 };
        if self.min_all(ok) < 1.0 {
            local.and(Err(SimError::OtherRank))
        } else {
            local
        }
    }
}
