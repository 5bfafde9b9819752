//! What a pair loop reads about a neighbour, packed: the two SPH sweeps of a step (midpoint
//! forces, end-of-step continuity and shifting) each read a handful of a neighbour's fields, a few
//! times per candidate. A [`Particle`] is over 200 bytes; copying just those fields into one dense
//! array before a sweep (a sequential pass) makes every neighbour one cache line (2D) and the whole
//! halo fit in cache. Quantities the sums need per neighbour but that depend on the neighbour only
//! (the pressure's own factor, the volume m/ρ) are computed once here instead of once per pair.
//!
//! A particle that takes no part in the SPH sums (not `sph` or `sphBoundary`) is put at infinity,
//! so the neighbour test |r_ab| < support·h never accepts it and the sums need no kind check.
//!
//! The same structs hold a group of neighbours side by side ([`Lanes`]) for the sums that run
//! four or eight pairs per instruction ([`crate::lanes::Group`]), gathered from the packed
//! states by a transpose where the lanes have one; a neighbour list whose length is not a
//! multiple of the group is completed by weightless copies of the particle itself, whose every
//! contribution is exactly zero.

use crate::lanes::{Lanes, PairVector, Wide};
use crate::neighbours::Located;
use crate::particle::{if_sph_or_sph_boundary, Kind, Particle};
use crate::sph::pressure::own_factor;
use crate::vector::Vector;
use std::mem::{offset_of, size_of};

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
pub struct ForceState<V: PairVector> {
    /// Position (infinity if the particle is not in the SPH sums).
    pub r: V,
    /// Advection velocity v̂.
    pub vhat: V,
    /// Smoothing length h.
    pub h: V::R,
    /// Mass m.
    pub mass: V::R,
    /// Density ρ.
    pub dens: V::R,
    /// The pressure's own factor, P/ρ² or P ([`own_factor`]); P/(Ωρ²) with `VAR_H`.
    pub pressure: V::R,
}

impl<V: Vector> ForceState<V> {
    /// The state of `p`, whose pressure P has just been set, for the pressure form
    /// `density_ratio` ([`own_factor`]); with `grad_h` (`VAR_H`, not with `density_ratio`) the
    /// factor is P/(Ωρ²), Ω = `p.omega` ([`crate::sph::grad_h`]). With `dummy_walls` a wall
    /// particle's velocity is the one its extrapolation left in `v` ([`crate::boundary::dummy`]).
    #[inline(always)]
    pub fn of(p: &Particle<V>, density_ratio: bool, dummy_walls: bool, grad_h: bool) -> Self {
        ForceState {
            r: sum_position(p),
            vhat: if dummy_walls && p.iam == Kind::SphBoundary {
                p.v
            } else {
                p.vhat
            },
            h: p.h,
            mass: p.mass,
            dens: p.dens,
            pressure: if grad_h {
                own_factor(p.press, p.dens, false) / p.omega
            } else {
                own_factor(p.press, p.dens, density_ratio)
            },
        }
    }

    /// This state with no mass: as a neighbour it adds exactly zero to every sum.
    #[inline(always)]
    pub fn weightless(&self) -> Self {
        ForceState { mass: 0.0, ..*self }
    }
}

/// A neighbour as the end-of-step sum (continuity, shifting gradients) sees it (80 bytes in 2D;
/// h last, as the sums with one h do not read it, so that in 2D the first eight f64, one
/// transpose of [`Columns`], hold all but ρ of what they read).
#[derive(Copy, Clone, Debug, Default)]
#[repr(C)]
pub struct EndState<V: PairVector> {
    /// Position (infinity if the particle is not in the SPH sums).
    pub r: V,
    /// Advection velocity v̂.
    pub vhat: V,
    /// Velocity v.
    pub v: V,
    /// Mass m.
    pub mass: V::R,
    /// Volume m/ρ.
    pub vol: V::R,
    /// Density ρ.
    pub dens: V::R,
    /// Smoothing length h.
    pub h: V::R,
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

    /// This state with no mass and no volume: as a neighbour it adds exactly zero to every sum.
    #[inline(always)]
    pub fn weightless(&self) -> Self {
        EndState {
            mass: 0.0,
            vol: 0.0,
            ..*self
        }
    }
}

/// States side by side, one per lane, read as columns of f64 (`T` is one of this module's
/// states, `repr(C)` structs of f64 only): the first eight f64 of each, where a state holds at
/// least eight (2D and 3D), from one transpose ([`Wide::columns8`]: eight loads and 24 shuffles
/// with AVX-512), the others element by element.
struct Columns<'s, T, R: Wide, const N: usize> {
    states: [&'s T; N],
    head: [R; 8],
}

impl<'s, T, R: Wide, const N: usize> Columns<'s, T, R, N> {
    const HEAD: bool = size_of::<T>() >= 8 * size_of::<f64>();

    #[inline(always)]
    fn of(states: [&'s T; N]) -> Self {
        let head = if Self::HEAD {
            // SAFETY: T is a repr(C) struct of f64 only, of at least eight (HEAD)
            R::columns8(states.map(|s| unsafe { &*(s as *const T).cast::<[f64; 8]>() }))
        } else {
            [R::default(); 8]
        };
        Columns { states, head }
    }

    /// The f64 at byte offset `at` of every state.
    #[inline(always)]
    fn at(&self, at: usize) -> R {
        let i = at / size_of::<f64>();
        if Self::HEAD && i < 8 {
            self.head[i]
        } else {
            assert!(at + size_of::<f64>() <= size_of::<T>());
            // SAFETY: T is a repr(C) struct of f64 only, and `at` is inside it (asserted)
            R::from_fn(|k| unsafe { *(self.states[k] as *const T).cast::<f64>().add(i) })
        }
    }

    /// The vector (`NDIM` f64, component d at `at` + 8d) at byte offset `at` of every state.
    #[inline(always)]
    fn vector<V: Vector>(&self, at: usize) -> Lanes<V, R> {
        let c = std::array::from_fn(|d| {
            if d < V::NDIM {
                self.at(at + d * size_of::<f64>())
            } else {
                R::default()
            }
        });
        Lanes::from_components(c)
    }
}

impl<V: Vector, R: Wide> ForceState<Lanes<V, R>> {
    /// The states `s` side by side, one per lane (position left out: the sums use r_ab).
    #[inline(always)]
    pub fn gather<const N: usize>(s: [&ForceState<V>; N]) -> Self {
        let c = Columns::<_, R, N>::of(s);
        ForceState {
            r: Lanes::default(),
            vhat: c.vector(offset_of!(ForceState<V>, vhat)),
            h: c.at(offset_of!(ForceState<V>, h)),
            mass: c.at(offset_of!(ForceState<V>, mass)),
            dens: c.at(offset_of!(ForceState<V>, dens)),
            pressure: c.at(offset_of!(ForceState<V>, pressure)),
        }
    }
}

impl<V: Vector, R: Wide> EndState<Lanes<V, R>> {
    /// The states `s` side by side, one per lane (position left out: the sums use r_ab).
    #[inline(always)]
    pub fn gather<const N: usize>(s: [&EndState<V>; N]) -> Self {
        let c = Columns::<_, R, N>::of(s);
        EndState {
            r: Lanes::default(),
            vhat: c.vector(offset_of!(EndState<V>, vhat)),
            v: c.vector(offset_of!(EndState<V>, v)),
            h: c.at(offset_of!(EndState<V>, h)),
            mass: c.at(offset_of!(EndState<V>, mass)),
            vol: c.at(offset_of!(EndState<V>, vol)),
            dens: c.at(offset_of!(EndState<V>, dens)),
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
    /// From the transpose of [`Columns`].
    #[inline(always)]
    fn positions<R: Wide, const N: usize>(group: [&Self; N]) -> Lanes<V, R> {
        Columns::<_, R, N>::of(group).vector(offset_of!(ForceState<V>, r))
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
    /// From the transpose of [`Columns`].
    #[inline(always)]
    fn positions<R: Wide, const N: usize>(group: [&Self; N]) -> Lanes<V, R> {
        Columns::<_, R, N>::of(group).vector(offset_of!(EndState<V>, r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes::{Group, PairVector, GROUP};
    use crate::vector::Vec1;
    use glam::{DVec2, DVec3};

    /// f64 number `i` of state `k`: every value distinct.
    fn value(k: usize, i: usize) -> f64 {
        100.0 * k as f64 + i as f64 + 0.25
    }

    fn vector<V: Vector>(k: usize, i: usize) -> V {
        V::from_slice(&[value(k, i), value(k, i + 1), value(k, i + 2)])
    }

    /// The lanes of `got` are the `want` of each state.
    fn same<V: Vector>(got: Lanes<V, Group>, want: impl Fn(usize) -> V) {
        for d in 0..V::NDIM {
            let lanes: [f64; GROUP] = std::array::from_fn(|k| got.component(d).lanes()[k]);
            assert_eq!(
                lanes,
                std::array::from_fn(|k| want(k).get(d)),
                "component {d}"
            );
        }
    }

    /// The states gathered from the transpose (2D, 3D) or element by element (1D) hold, lane
    /// by lane, each state's fields: the layout `Columns` reads is that of the structs.
    fn gathers_every_field<V: Vector>() {
        let force: [ForceState<V>; GROUP] = std::array::from_fn(|k| ForceState {
            r: vector(k, 0),
            vhat: vector(k, 3),
            h: value(k, 6),
            mass: value(k, 7),
            dens: value(k, 8),
            pressure: value(k, 9),
        });
        let g = ForceState::<Lanes<V, Group>>::gather(force.each_ref());
        same(g.vhat, |k| force[k].vhat);
        same(ForceState::positions(force.each_ref()), |k| force[k].r);
        let scalars = [(g.h, 6), (g.mass, 7), (g.dens, 8), (g.pressure, 9)];
        for (lanes, i) in scalars {
            assert_eq!(
                lanes.lanes(),
                std::array::from_fn(|k| value(k, i)),
                "field {i}"
            );
        }
        let end: [EndState<V>; GROUP] = std::array::from_fn(|k| EndState {
            r: vector(k, 0),
            vhat: vector(k, 3),
            v: vector(k, 6),
            mass: value(k, 9),
            vol: value(k, 10),
            dens: value(k, 11),
            h: value(k, 12),
        });
        let g = EndState::<Lanes<V, Group>>::gather(end.each_ref());
        same(g.vhat, |k| end[k].vhat);
        same(g.v, |k| end[k].v);
        same(EndState::positions(end.each_ref()), |k| end[k].r);
        let scalars = [(g.mass, 9), (g.vol, 10), (g.dens, 11), (g.h, 12)];
        for (lanes, i) in scalars {
            assert_eq!(
                lanes.lanes(),
                std::array::from_fn(|k| value(k, i)),
                "field {i}"
            );
        }
    }

    #[test]
    fn gathered_states_hold_each_states_fields_in_1d_2d_and_3d() {
        gathers_every_field::<Vec1>();
        gathers_every_field::<DVec2>();
        gathers_every_field::<DVec3>();
    }
}
