//! The DEM grain (seed section 6.1: the `dem` particle): a sphere with its own radius
//! (polydisperse), mass, moment of inertia, velocity, angular velocity, the force and torque of
//! the last contact evaluation, and its contact history (the tangential springs, keyed by the
//! tag of the other body), declared once for the halo, the wire, the restart and the outputs.

use crate::declare_fields;
use crate::neighbours::Located;
use crate::particle::Kind;
use crate::species::Species;
use glam::DVec3;

/// Most contacts one grain can hold at once (12 is the kissing number of equal spheres; a
/// polydisperse packing can exceed it: a grain touching more is reported, never truncated).
pub const MAX_CONTACTS: usize = 16;

/// The tag that marks an unused slot of the contact history (walls have tags `WALL_TAG + w`).
pub const NO_CONTACT: u64 = u64::MAX;

/// The tag of wall `w` in a contact history.
pub const WALL_TAG: u64 = u64::MAX - 1024;

/// The most walls a scene declares (their tags stay below [`PARTICLE_WALL_TAG`]).
pub const MAX_WALLS: usize = 1022;

/// The tag of a grain's one contact with the surface of the wall particles
/// ([`crate::dem::particle_walls`]) in its contact history.
pub const PARTICLE_WALL_TAG: u64 = u64::MAX - 1;

/// One DEM grain. Forces and torques are stored as accelerations (per unit mass and per unit
/// moment of inertia), as the seed stores every force. The motion and fixed properties come
/// first (`repr(C)`), so that filling a run's working arrays from the grains (after each
/// rebuild) reads the first three cache lines of each and the contact history only where the
/// grain holds one.
#[derive(Copy, Clone, Debug, PartialEq)]
#[repr(C)]
pub struct DemParticle {
    /// Unique identifier.
    pub tag: u64,
    /// The kind (`Kind::Dem`, or `Kind::DemBoundary` for a grain that never moves).
    pub iam: Kind,
    /// Position of the centre.
    pub r: DVec3,
    /// Velocity.
    pub v: DVec3,
    /// Angular velocity ω.
    pub omega: DVec3,
    /// Acceleration from contacts, walls and body forces, F/m.
    pub f: DVec3,
    /// Angular acceleration from contact torques, T/I.
    pub torque: DVec3,
    /// Radius R.
    pub radius: f64,
    /// Mass m = ρ_p (4/3) π R³.
    pub mass: f64,
    /// Moment of inertia I = (2/5) m R² (solid sphere).
    pub inertia: f64,
    /// Number of bodies (grains and walls) touching it at the last contact evaluation.
    pub contacts: f64,
    /// Acceleration from the fluid, F/m (drag, pressure gradient and viscous stress; zero
    /// without `LIQ_DEM`), held over a fluid step.
    pub fluid: DVec3,
    /// Tags of the bodies of the tangential springs (`NO_CONTACT` for a free slot).
    pub touching: [u64; MAX_CONTACTS],
    /// The tangential springs s (Cundall–Strack), one per touching body.
    pub springs: [DVec3; MAX_CONTACTS],
}

impl Default for DemParticle {
    fn default() -> Self {
        DemParticle {
            tag: 0,
            iam: Kind::Dem,
            r: DVec3::ZERO,
            v: DVec3::ZERO,
            omega: DVec3::ZERO,
            f: DVec3::ZERO,
            torque: DVec3::ZERO,
            radius: 0.0,
            mass: 0.0,
            inertia: 0.0,
            contacts: 0.0,
            fluid: DVec3::ZERO,
            touching: [NO_CONTACT; MAX_CONTACTS],
            springs: [DVec3::ZERO; MAX_CONTACTS],
        }
    }
}

impl DemParticle {
    /// A solid sphere of radius R and density ρ_p at `r` with velocity `v` (the seed's
    /// `p.mass = DEM_VOL*DEM_DENS; p.iam = dem`): m = ρ_p (4/3) π R³, I = (2/5) m R².
    pub fn sphere(tag: u64, r: DVec3, v: DVec3, radius: f64, density: f64) -> Self {
        let mass = density * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
        DemParticle {
            tag,
            r,
            v,
            radius,
            mass,
            inertia: 0.4 * mass * radius * radius,
            ..Default::default()
        }
    }

    /// The tangential spring towards body `tag`, if the grain holds one.
    #[inline(always)]
    pub fn spring(&self, tag: u64) -> Option<DVec3> {
        self.touching
            .iter()
            .position(|&t| t == tag)
            .map(|k| self.springs[k])
    }
}

declare_fields! {
    impl[] Fields<DVec3> for DemParticle;
    density_drop_if |_p| false;
    fields {
        tag: Tag,
        iam: Kind,
        r: Position,
        v: Velocity,
        omega: Axial,
        f: Displacement,
        torque: Axial,
        radius: Plain,
        mass: Plain,
        inertia: Plain,
        contacts: Plain,
        fluid: Displacement,
        touching: Plain,
        springs: Displacement,
    }
}

/// `Located` for grain types at their centre `r`, with the radius as the reach length: the
/// container's support factor times the larger radius of a pair covers the reach of the
/// contact law.
macro_rules! located_by_radius {
    ($($t:ty),*) => {$(
        impl Located<DVec3> for $t {
            #[inline(always)]
            fn position(&self) -> DVec3 {
                self.r
            }
            #[inline(always)]
            fn smoothing_length(&self) -> f64 {
                self.radius
            }
        }
    )*};
}

located_by_radius!(DemParticle, ContactState);

/// The motion of a grain: what a step changes in it.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct DemMotion {
    /// Position of the centre.
    pub r: DVec3,
    /// Velocity.
    pub v: DVec3,
    /// Angular velocity ω.
    pub omega: DVec3,
    /// Acceleration F/m.
    pub f: DVec3,
    /// Angular acceleration T/I.
    pub torque: DVec3,
}

/// What the contacts of the other grains read of a grain, and so what a ghost refresh carries
/// from its owner: position, radius, mass, tag and the velocities v and ω (in a DEM step, those
/// predicted to the full step, see [`crate::dem::simulation`]). Position and radius come first
/// (`repr(C)`, 96 bytes): the neighbour test of a candidate reads one cache line. A ghost's
/// accelerations and contact history are those of the last rebuild: nothing reads them (each
/// grain sums its own contacts).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
#[repr(C)]
pub struct ContactState {
    /// Position of the centre.
    pub r: DVec3,
    /// Radius R.
    pub radius: f64,
    /// Velocity.
    pub v: DVec3,
    /// Mass m.
    pub mass: f64,
    /// Angular velocity ω.
    pub omega: DVec3,
    /// Unique identifier.
    pub tag: u64,
}

impl ContactState {
    /// The state of a grain of motion `m` and body `b` with the velocities `v`, `omega`.
    #[inline(always)]
    pub fn of(m: &DemMotion, b: &Body, v: DVec3, omega: DVec3) -> Self {
        ContactState {
            r: m.r,
            radius: b.radius,
            v,
            mass: b.mass,
            omega,
            tag: b.tag,
        }
    }
}

/// What stays fixed in a grain between rebuilds: its identity, kind, radius, mass, and the
/// inverses of its mass and moment of inertia (a step multiplies by them: F·(1/m), T·(1/I)).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Body {
    /// Unique identifier.
    pub tag: u64,
    /// The kind (`Kind::Dem` moves, `Kind::DemBoundary` does not).
    pub iam: Kind,
    /// Radius R.
    pub radius: f64,
    /// Mass m.
    pub mass: f64,
    /// 1/m.
    pub inv_mass: f64,
    /// 1/I, with I the moment of inertia.
    pub inv_inertia: f64,
}

impl DemParticle {
    /// The motion of the grain.
    #[inline(always)]
    pub fn motion(&self) -> DemMotion {
        DemMotion {
            r: self.r,
            v: self.v,
            omega: self.omega,
            f: self.f,
            torque: self.torque,
        }
    }

    /// Take the motion `m`.
    #[inline(always)]
    pub fn set_motion(&mut self, m: &DemMotion) {
        (self.r, self.v, self.omega, self.f, self.torque) = (m.r, m.v, m.omega, m.f, m.torque);
    }

    /// The fixed properties of the grain.
    #[inline(always)]
    pub fn body(&self) -> Body {
        Body {
            tag: self.tag,
            iam: self.iam,
            radius: self.radius,
            mass: self.mass,
            inv_mass: 1.0 / self.mass,
            inv_inertia: 1.0 / self.inertia,
        }
    }
}

declare_fields! {
    impl[] Fields<DVec3> for ContactState;
    density_drop_if |_p| false;
    fields { r: Position, radius: Plain, v: Velocity, mass: Plain, omega: Axial, tag: Tag }
}

impl Species<DVec3> for DemParticle {
    type Ghost = ContactState;
    #[inline(always)]
    fn ghost(&self) -> ContactState {
        ContactState {
            r: self.r,
            radius: self.radius,
            v: self.v,
            mass: self.mass,
            omega: self.omega,
            tag: self.tag,
        }
    }
    #[inline(always)]
    fn set_ghost(&mut self, g: &ContactState) {
        (self.r, self.v, self.omega) = (g.r, g.v, g.omega);
    }
    #[inline(always)]
    fn tag(&self) -> u64 {
        self.tag
    }
    fn unsound(&self) -> Option<String> {
        let finite = self.r.is_finite() && self.v.is_finite() && self.omega.is_finite();
        (!(finite && self.f.is_finite() && self.radius > 0.0 && self.mass > 0.0)).then(|| {
            format!(
                "has a non-finite or non-physical state (r = {:?}, v = {:?}, ω = {:?}, R = {:e}, m = {:e})",
                self.r, self.v, self.omega, self.radius, self.mass
            )
        })
    }
}
