//! The particle of the seed (`Cparticle`, original-behaviour.md section 1) and its kinds.

use crate::declare_fields;
use crate::neighbours::Located;
use crate::species::Species;
use crate::vector::Vector;

/// What a particle is (the seed's `iam`). The integer values are those of the original code and
/// are written to the `iam` array of every output file.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Default)]
#[repr(i32)]
pub enum Kind {
    /// A fluid particle: density by continuity, pressure and viscous forces, moves with v̂.
    #[default]
    Sph = 0,
    /// A boundary particle that takes part in the SPH sums, evolves its density, and drifts with a
    /// prescribed v̂ (never kicked).
    SphBoundary = 1,
    /// A particle that never moves.
    Immovable = 2,
    /// A repulsive (Lennard-Jones-type) boundary particle.
    Boundary = 3,
    /// A ghost copy (only inside a halo, never in a file).
    Ghost = 4,
    /// A DEM particle.
    Dem = 11,
    /// A DEM boundary particle.
    DemBoundary = 12,
}

impl Kind {
    /// The kind with the original's integer code, if any.
    pub fn from_code(code: i32) -> Option<Kind> {
        Some(match code {
            0 => Kind::Sph,
            1 => Kind::SphBoundary,
            2 => Kind::Immovable,
            3 => Kind::Boundary,
            4 => Kind::Ghost,
            11 => Kind::Dem,
            12 => Kind::DemBoundary,
            _ => return None,
        })
    }
}

/// One particle. Accelerations are stored per unit mass: `f` is the total, and `fp` (pressure),
/// `fv` (viscous), `fb` (boundary) and `ff` (body / user) are its parts.
#[derive(Copy, Clone, Debug, PartialEq)]
#[repr(C)]
pub struct Particle<V: Vector> {
    /// Position.
    pub r: V,
    /// Advection velocity v̂ (moves the particle; prescribed wall velocity for boundaries).
    pub vhat: V,
    /// Density ρ (with `LIQ_DEM`, the superficial density ρ̂ = ερ).
    pub dens: f64,
    /// Mass m.
    pub mass: f64,
    /// Smoothing length h.
    pub h: f64,
    /// The particle's kind.
    pub iam: Kind,
    /// Unique identifier, conserved through migration and restarts.
    pub tag: u64,
    /// Velocity (the "true" velocity, used for viscosity and kinetic energy).
    pub v: V,
    /// Velocity at the start of the step (v0 of the leapfrog).
    pub v0: V,
    /// Total acceleration.
    pub f: V,
    /// Pressure acceleration.
    pub fp: V,
    /// Viscous acceleration.
    pub fv: V,
    /// Boundary acceleration.
    pub fb: V,
    /// Body (user) acceleration, e.g. gravity.
    pub ff: V,
    /// Rate of change of density dρ/dt.
    pub dddt: f64,
    /// Pressure P.
    pub press: f64,
    /// A free scalar for users (the Taylor–Green project writes the exact pressure here).
    pub colour: f64,
    /// The porosity ε, the fluid's volume fraction (1 without DEM grains; with `LIQ_DEM`, from
    /// the grains around the particle, [`crate::coupling::porosity`]).
    pub porosity: f64,
    /// The seed's `norm1`: a repulsive boundary particle's unit wall normal, pointing into the
    /// fluid ([`crate::boundary::normal_repulsion`]); zero for every other particle.
    pub normal: V,
    /// The grad-h factor Ω of `VAR_H` ([`crate::sph::grad_h`]) of the last sum that computed it
    /// (1 without `VAR_H`).
    pub omega: f64,
}

impl<V: Vector> Default for Particle<V> {
    /// A particle with every field zero, of kind `Sph`, in clear fluid (ε = 1), Ω = 1.
    fn default() -> Self {
        Particle {
            r: V::ZERO,
            vhat: V::ZERO,
            dens: 0.0,
            mass: 0.0,
            h: 0.0,
            iam: Kind::Sph,
            tag: 0,
            v: V::ZERO,
            v0: V::ZERO,
            f: V::ZERO,
            fp: V::ZERO,
            fv: V::ZERO,
            fb: V::ZERO,
            ff: V::ZERO,
            dddt: 0.0,
            press: 0.0,
            colour: 0.0,
            porosity: 1.0,
            normal: V::ZERO,
            omega: 1.0,
        }
    }
}

impl<V: Vector> Particle<V> {
    /// A fluid particle at `r` with velocity `v`, density, mass and smoothing length.
    pub fn sph(tag: u64, r: V, v: V, dens: f64, mass: f64, h: f64) -> Self {
        Particle {
            tag,
            iam: Kind::Sph,
            r,
            v,
            v0: v,
            vhat: v,
            dens,
            mass,
            h,
            ..Default::default()
        }
    }
}

declare_fields! {
    impl[V: Vector] Fields<V> for Particle<V>;
    density_drop_if |p| p.iam == Kind::Sph;
    fields {
        tag: Tag,
        iam: Kind,
        r: Position,
        vhat: Velocity,
        v: Velocity,
        v0: Velocity,
        f: Plain,
        fp: Plain,
        fv: Plain,
        fb: Plain,
        ff: Plain,
        dens: Density,
        mass: Plain,
        h: Plain,
        dddt: Plain,
        press: Plain,
        colour: Plain,
        porosity: Plain,
        normal: Displacement (optional),
        omega: Plain (optional),
    }
}

impl<V: Vector> Located<V> for Particle<V> {
    #[inline(always)]
    fn position(&self) -> V {
        self.r
    }
    #[inline(always)]
    fn smoothing_length(&self) -> f64 {
        self.h
    }
}

impl<V: Vector> Species<V> for Particle<V> {
    /// Every field of a fluid particle can change in a step (h, ρ, p, ...): a ghost refresh
    /// copies it whole.
    type Ghost = Self;
    #[inline(always)]
    fn ghost(&self) -> Self {
        *self
    }
    #[inline(always)]
    fn set_ghost(&mut self, g: &Self) {
        *self = *g;
    }
    #[inline(always)]
    fn tag(&self) -> u64 {
        self.tag
    }
    fn unsound(&self) -> Option<String> {
        let finite = self.r.is_finite() && self.v.is_finite() && self.f.is_finite();
        (!(finite && self.dens.is_finite() && self.dens > 0.0)).then(|| {
            format!(
                "has a non-finite or non-positive state (r = {:?}, v = {:?}, dens = {:e})",
                self.r, self.v, self.dens
            )
        })
    }
}

/// Filter of the seed's `Nsph::ifSph`: fluid particles only.
#[inline(always)]
pub fn if_sph<V: Vector>(p: &Particle<V>) -> bool {
    p.iam == Kind::Sph
}

/// Filter of the seed's `ifSphOrSphBoundary`: fluid and SPH-boundary particles.
#[inline(always)]
pub fn if_sph_or_sph_boundary<V: Vector>(p: &Particle<V>) -> bool {
    matches!(p.iam, Kind::Sph | Kind::SphBoundary)
}

/// Filter that accepts every particle.
#[inline(always)]
pub fn if_all<V: Vector>(_p: &Particle<V>) -> bool {
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fields::Fields;
    use glam::DVec2;

    /// Columns written before `omega` existed (a restart of an older build) still read, with
    /// Ω = 1; a column that is not optional is still required.
    #[test]
    fn columns_without_omega_read_with_omega_one() {
        let mut p = Particle::sph(5, DVec2::new(0.1, 0.2), DVec2::X, 1000.0, 0.01, 0.02);
        p.omega = 0.97;
        let columns = Particle::columns(&[p]);
        let read = |skip: &str| {
            let kept: Vec<_> = columns.iter().filter(|c| c.name != skip).cloned().collect();
            Particle::<DVec2>::from_columns(&kept, 1)
        };
        assert_eq!(read("").unwrap(), vec![p]);
        let old = read("omega").unwrap();
        assert_eq!(old[0], Particle { omega: 1.0, ..p });
        assert_eq!(read("dens").unwrap_err(), "array dens is missing");
    }
}
