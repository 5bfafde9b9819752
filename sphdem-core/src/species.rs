//! A species: one kind of particle with its own container, cutoff rule, cell grid, lists, halo
//! and ghosts (DESIGN.md, "Species and stages"). The fluid ([`crate::particle::Particle`]) and
//! the DEM grains ([`crate::dem::particle::DemParticle`]) are species; the container
//! [`crate::data::ParticleData`] and the halo are generic over it.

use crate::fields::Fields;
use crate::neighbours::Located;
use crate::vector::Vector;

/// What the container and the halo need of a particle type, beyond its declared fields: its
/// identifier, its position and reach (through [`Located`]: the neighbour cutoff of a pair is
/// the container's support factor times the larger of the two reach lengths), and a soundness
/// check of its state.
pub trait Species<V: Vector>: Fields<V> + Located<V> {
    /// The fields a step changes, which a ghost refresh ([`crate::halo::Halo::sync_ghosts`])
    /// carries from each owner to its ghosts (mapped through the ghost's face, and only these
    /// bytes on the wire under MPI). The other fields of a ghost are copied whole when the ghosts
    /// are made, at each rebuild. `Self` when every field can change in a step.
    type Ghost: Fields<V>;
    /// The ghost state of this particle.
    fn ghost(&self) -> Self::Ghost;
    /// Take the ghost state `g` (of the owner, mapped through the face).
    fn set_ghost(&mut self, g: &Self::Ghost);
    /// The unique identifier, conserved through migration and restarts.
    fn tag(&self) -> u64;
    /// `None` if the state is finite and physical, else what is wrong (for the blow-up error).
    fn unsound(&self) -> Option<String>;
}
