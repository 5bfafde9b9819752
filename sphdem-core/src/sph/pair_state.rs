//! What a pair loop reads about a neighbour, packed: the two SPH sweeps of a step (midpoint
//! forces, end-of-step continuity and shifting) each read a handful of a neighbour's fields, a few
//! times per candidate. A [`Particle`] is over 200 bytes; copying just those fields into one dense
//! array before a sweep (a sequential pass) makes every neighbour one cache line (2D) and the whole
//! halo fit in cache. Quantities the sums need per neighbour but that depend on the neighbour only
//! (P/ρ², the volume m/ρ) are computed once here instead of once per pair.
//!
//! A particle that takes no part in the SPH sums (not `sph` or `sphBoundary`) is put at infinity,
//! so the neighbour test |r_ab| < support·h never accepts it and the sums need no kind check.

use crate::neighbours::Located;
use crate::particle::{if_sph_or_sph_boundary, Particle};
use crate::vector::Vector;

/// The position of a particle in a packed array: its own, or infinity when it is not in the sums.
#[inline(always)]
fn sum_position<V: Vector>(p: &Particle<V>) -> V {
    if if_sph_or_sph_boundary(p) {
        p.r
    } else {
        V::from_slice(&[f64::INFINITY; 3])
    }
}

/// A neighbour as the midpoint force sum sees it (64 bytes in 2D).
#[derive(Copy, Clone, Debug, Default)]
#[repr(C)]
pub struct ForceState<V: Vector> {
    /// Position (infinity if the particle is not in the SPH sums).
    pub r: V,
    /// Advection velocity v̂.
    pub vhat: V,
    /// Smoothing length h.
    pub h: f64,
    /// Mass m.
    pub mass: f64,
    /// Density ρ.
    pub dens: f64,
    /// P/ρ².
    pub pdr2: f64,
}

impl<V: Vector> ForceState<V> {
    /// The state of `p`, whose pressure P has just been set.
    #[inline(always)]
    pub fn of(p: &Particle<V>) -> Self {
        ForceState {
            r: sum_position(p),
            vhat: p.vhat,
            h: p.h,
            mass: p.mass,
            dens: p.dens,
            pdr2: p.press / (p.dens * p.dens),
        }
    }
}

/// A neighbour as the end-of-step sum (continuity, shifting gradients) sees it (80 bytes in 2D).
#[derive(Copy, Clone, Debug, Default)]
#[repr(C)]
pub struct EndState<V: Vector> {
    /// Position (infinity if the particle is not in the SPH sums).
    pub r: V,
    /// Advection velocity v̂.
    pub vhat: V,
    /// Velocity v.
    pub v: V,
    /// Smoothing length h.
    pub h: f64,
    /// Mass m.
    pub mass: f64,
    /// Volume m/ρ.
    pub vol: f64,
    /// Density ρ.
    pub dens: f64,
}

impl<V: Vector> EndState<V> {
    /// The state of `p`.
    #[inline(always)]
    pub fn of(p: &Particle<V>) -> Self {
        EndState {
            r: sum_position(p),
            vhat: p.vhat,
            v: p.v,
            h: p.h,
            mass: p.mass,
            vol: p.mass / p.dens,
            dens: p.dens,
        }
    }
}

impl<V: Vector> Located<V> for ForceState<V> {
    #[inline(always)]
    fn position(&self) -> V {
        self.r
    }
    #[inline(always)]
    fn smoothing_length(&self) -> f64 {
        self.h
    }
}

impl<V: Vector> Located<V> for EndState<V> {
    #[inline(always)]
    fn position(&self) -> V {
        self.r
    }
    #[inline(always)]
    fn smoothing_length(&self) -> f64 {
        self.h
    }
}
