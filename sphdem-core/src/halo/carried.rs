//! A value a stage keeps beside the particles of a species (one per particle, owned and ghosts,
//! in the particles' order), refreshed at the ghosts from their owners like the particles' own
//! fields: the coupling force per unit Shepard sum of a grain, which the fluid around a ghost
//! grain reads (seed section 6.2.2). Only these bytes go on the wire.

use crate::declare_fields;
use crate::vector::Vector;

/// A vector and a scalar carried to the ghosts. The vector maps through a face as a
/// displacement (flipped by a mirror, unchanged by a periodic shift), the scalar is unchanged.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Carried<V: Vector> {
    /// A vector value (e.g. a force).
    pub vector: V,
    /// A scalar value (e.g. a Shepard sum).
    pub scalar: f64,
}

declare_fields! {
    impl[V: Vector] Fields<V> for Carried<V>;
    density_drop_if |_p| false;
    fields { vector: Displacement, scalar: Plain }
}
