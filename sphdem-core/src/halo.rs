//! The halo: the only door between a sub-domain and the rest of the world (DESIGN.md).
//!
//! A [`Halo`] migrates particles that left the local sub-domain, appends ghost copies of the
//! particles within a margin of its faces, keeps those ghosts in step with their owners, sums ghost
//! contributions back to owners, and performs global reductions. [`SerialHalo`] implements it for one
//! process, where periodic and mirror (GHOST) boundaries are the only "neighbours"; the MPI halo of
//! `sphdem-mpi` implements the same trait between ranks. DENS_DROP is a transform applied on the way
//! through (original-behaviour.md section 2.4).

use crate::error::SimError;
use crate::particle::{Kind, Particle};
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
}

/// An affine map applied to a particle when it is copied or moved through a face:
/// r' = flip∘r + shift, v' = vflip∘v (also v̂, v0), ρ' = ρ + dens_add (fluid only).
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

#[inline(always)]
fn mul_elem<V: Vector>(a: V, b: V) -> V {
    let mut out = a;
    for d in 0..V::NDIM {
        out.set(d, a.get(d) * b.get(d));
    }
    out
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
            flip: mul_elem(self.flip, next.flip),
            shift: mul_elem(self.shift, next.flip) + next.shift,
            vflip: mul_elem(self.vflip, next.vflip),
            dens_add: self.dens_add + next.dens_add,
        }
    }

    /// Apply the map to a copy of `p`.
    #[inline(always)]
    pub fn apply(&self, p: &Particle<V>) -> Particle<V> {
        let mut q = *p;
        q.r = mul_elem(p.r, self.flip) + self.shift;
        q.v = mul_elem(p.v, self.vflip);
        q.vhat = mul_elem(p.vhat, self.vflip);
        q.v0 = mul_elem(p.v0, self.vflip);
        if p.iam == Kind::Sph {
            q.dens += self.dens_add;
        }
        q
    }
}

/// The operations that connect a sub-domain to its neighbours. Particles live in one array:
/// the `n_local` owned particles first, then the ghosts this halo appended.
pub trait Halo<V: Vector>: Send + Sync {
    /// This process's rank and the number of ranks.
    fn rank(&self) -> usize;
    /// Number of ranks.
    fn size(&self) -> usize;
    /// The sub-domain [lower, upper] this rank owns.
    fn sub_domain(&self) -> (V, V);
    /// Forget the ghosts and move every particle of `particles` (locals only: the caller has
    /// removed the ghosts) that left the sub-domain to where it belongs (wrap, reflect, or send to
    /// its new owner; received particles are appended). `step` and `time` label a blow-up error.
    fn migrate(
        &mut self,
        particles: &mut Vec<Particle<V>>,
        step: u64,
        time: f64,
    ) -> Result<(), SimError>;
    /// Append to `particles` (locals only) ghost copies of every particle within `margin` of a face
    /// shared with a neighbour (including periodic and mirror images). Corners and edges are covered.
    fn make_ghosts(&mut self, particles: &mut Vec<Particle<V>>, margin: f64);
    /// Refresh every ghost from its owner (same list and order as `make_ghosts`), after the owners'
    /// fields changed.
    fn sync_ghosts(&mut self, particles: &mut [Particle<V>]);
    /// Combine each ghost's contribution back into its owner with `add(owner, ghost)`.
    fn reverse_sum(
        &mut self,
        particles: &mut [Particle<V>],
        add: &(dyn Fn(&mut Particle<V>, &Particle<V>) + Sync),
    );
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

/// The halo of a single process: periodic and mirror images of its own particles.
#[derive(Clone, Debug)]
pub struct SerialHalo<V: Vector> {
    bounds: Boundaries<V>,
    /// For each ghost (in order), the index of its owner and the map from owner to ghost.
    ghosts: Vec<(u32, Transform<V>)>,
}

impl<V: Vector> SerialHalo<V> {
    /// A serial halo over the global box.
    pub fn new(bounds: Boundaries<V>) -> Self {
        SerialHalo {
            bounds,
            ghosts: Vec::new(),
        }
    }

    /// Number of ghosts currently held.
    pub fn num_ghosts(&self) -> usize {
        self.ghosts.len()
    }
}

impl<V: Vector> Halo<V> for SerialHalo<V> {
    fn rank(&self) -> usize {
        0
    }
    fn size(&self) -> usize {
        1
    }
    fn sub_domain(&self) -> (V, V) {
        (self.bounds.lower, self.bounds.upper)
    }

    fn migrate(
        &mut self,
        particles: &mut Vec<Particle<V>>,
        step: u64,
        time: f64,
    ) -> Result<(), SimError> {
        self.ghosts.clear();
        let b = &self.bounds;
        for p in particles.iter_mut() {
            for d in 0..V::NDIM {
                let (lo, hi) = (b.lower.get(d), b.upper.get(d));
                let len = hi - lo;
                let x = p.r.get(d);
                let t = if b.periodic[d] {
                    if x < lo {
                        Transform::periodic(d, len, -b.dens_drop[d])
                    } else if x >= hi {
                        Transform::periodic(d, -len, b.dens_drop[d])
                    } else {
                        continue;
                    }
                } else if x < lo && b.ghost[2 * d] > 0 {
                    Transform::mirror(d, lo, false)
                } else if x > hi && b.ghost[2 * d + 1] > 0 {
                    Transform::mirror(d, hi, false)
                } else if x < lo - 0.25 * len || x > hi + 0.25 * len || !x.is_finite() {
                    return Err(SimError::BlowUp {
                        step,
                        time,
                        tag: p.tag,
                        what: format!("left the domain (r[{d}] = {x:.6e}, box [{lo}, {hi}])"),
                    });
                } else {
                    continue;
                };
                *p = t.apply(p);
                let x = p.r.get(d);
                if !(lo..=hi).contains(&x) {
                    return Err(SimError::BlowUp {
                        step,
                        time,
                        tag: p.tag,
                        what: format!(
                            "moved more than one box length in a step (r[{d}] = {x:.6e})"
                        ),
                    });
                }
            }
        }
        Ok(())
    }

    fn make_ghosts(&mut self, particles: &mut Vec<Particle<V>>, margin: f64) {
        self.ghosts.clear();
        let n_local = particles.len();
        let b = self.bounds.clone();
        // Axis by axis, over locals and the ghosts made so far, so edges and corners are covered.
        for d in 0..V::NDIM {
            let (lo, hi) = (b.lower.get(d), b.upper.get(d));
            let len = hi - lo;
            let mut lower_image = None;
            let mut upper_image = None;
            if b.periodic[d] {
                // a copy of a particle near the upper face, placed below the lower face
                lower_image = Some(Transform::periodic(d, -len, b.dens_drop[d]));
                upper_image = Some(Transform::periodic(d, len, -b.dens_drop[d]));
            } else {
                if b.ghost[2 * d] > 0 {
                    lower_image = Some(Transform::mirror(d, lo, b.ghost[2 * d] == 2));
                }
                if b.ghost[2 * d + 1] > 0 {
                    upper_image = Some(Transform::mirror(d, hi, b.ghost[2 * d + 1] == 2));
                }
            }
            let count = particles.len();
            for i in 0..count {
                let x = particles[i].r.get(d);
                let (owner, base) = if i < n_local {
                    (i as u32, Transform::identity())
                } else {
                    self.ghosts[i - n_local]
                };
                // A periodic lower image comes from particles near the upper face; a mirror
                // image of the lower face from particles near the lower face.
                let near_lo = x < lo + margin;
                let near_hi = x > hi - margin;
                let candidates = if b.periodic[d] {
                    [(near_hi, lower_image), (near_lo, upper_image)]
                } else {
                    [(near_lo, lower_image), (near_hi, upper_image)]
                };
                for (near, image) in candidates {
                    if let (true, Some(t)) = (near, image) {
                        let g = t.apply(&particles[i]);
                        particles.push(g);
                        self.ghosts.push((owner, base.then(t)));
                    }
                }
            }
        }
    }

    fn sync_ghosts(&mut self, particles: &mut [Particle<V>]) {
        let (locals, ghosts) = particles.split_at_mut(particles.len() - self.ghosts.len());
        for (g, (owner, t)) in ghosts.iter_mut().zip(&self.ghosts) {
            *g = t.apply(&locals[*owner as usize]);
        }
    }

    fn reverse_sum(
        &mut self,
        particles: &mut [Particle<V>],
        add: &(dyn Fn(&mut Particle<V>, &Particle<V>) + Sync),
    ) {
        let (locals, ghosts) = particles.split_at_mut(particles.len() - self.ghosts.len());
        for (g, (owner, _)) in ghosts.iter().zip(&self.ghosts) {
            add(&mut locals[*owner as usize], g);
        }
    }

    fn min_all(&self, x: f64) -> f64 {
        x
    }
    fn sum_all(&self, _xs: &mut [f64]) {}
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    fn bounds(periodic: [bool; 3], ghost: [u8; 6]) -> Boundaries<DVec2> {
        Boundaries {
            lower: DVec2::ZERO,
            upper: DVec2::ONE,
            periodic,
            ghost,
            dens_drop: [5.0, 0.0, 0.0],
        }
    }

    fn particle(x: f64, y: f64) -> Particle<DVec2> {
        Particle::sph(
            1,
            DVec2::new(x, y),
            DVec2::new(0.3, -0.2),
            1000.0,
            1.0,
            0.05,
        )
    }

    #[test]
    fn periodic_corner_has_three_images_with_dens_drop() {
        let mut halo = SerialHalo::new(bounds([true, true, false], [0; 6]));
        let mut ps = vec![particle(0.95, 0.02)];
        halo.make_ghosts(&mut ps, 0.1);
        assert_eq!(halo.num_ghosts(), 3);
        let images: Vec<DVec2> = ps[1..].iter().map(|p| p.r).collect();
        for expected in [
            DVec2::new(-0.05, 0.02),
            DVec2::new(0.95, 1.02),
            DVec2::new(-0.05, 1.02),
        ] {
            assert!(
                images.iter().any(|r| (*r - expected).length() < 1e-12),
                "{images:?}"
            );
        }
        // copies placed below RMIN in x come from the upper side: ρ + DENS_DROP[0]; the y image
        // crosses no face with a density drop
        for p in &ps[1..] {
            assert_eq!(p.dens, if p.r.x < 0.0 { 1005.0 } else { 1000.0 });
        }
    }

    #[test]
    fn mirror_walls_flip_normal_or_whole_velocity() {
        let mut halo = SerialHalo::new(bounds([false; 3], [1, 0, 2, 0, 0, 0]));
        let mut ps = vec![particle(0.5, 0.03), particle(0.02, 0.5)];
        halo.make_ghosts(&mut ps, 0.1);
        assert_eq!(halo.num_ghosts(), 2);
        let slip = ps.iter().find(|p| p.r.x < 0.0).unwrap();
        assert_eq!(slip.r, DVec2::new(-0.02, 0.5));
        assert_eq!(slip.v, DVec2::new(-0.3, -0.2));
        let no_slip = ps.iter().find(|p| p.r.y < 0.0).unwrap();
        assert_eq!(no_slip.r, DVec2::new(0.5, -0.03));
        assert_eq!(no_slip.v, DVec2::new(-0.3, 0.2));
    }

    #[test]
    fn migration_wraps_and_reflects_and_reverse_sum_reaches_owners() {
        let mut halo = SerialHalo::new(bounds([true, false, false], [0, 0, 1, 1, 0, 0]));
        let mut ps = vec![particle(1.01, 0.5), particle(0.5, -0.01)];
        halo.migrate(&mut ps, 0, 0.0).unwrap();
        assert!((ps[0].r.x - 0.01).abs() < 1e-12 && ps[0].dens == 1000.0 + 5.0);
        assert!((ps[1].r.y - 0.01).abs() < 1e-12 && ps[1].v.y == 0.2);
        halo.make_ghosts(&mut ps, 0.1);
        for g in ps[2..].iter_mut() {
            g.colour = 1.0;
        }
        halo.reverse_sum(&mut ps, &|owner, ghost| owner.colour += ghost.colour);
        assert_eq!(ps[0].colour + ps[1].colour, halo.num_ghosts() as f64);
        // a particle far outside a closed box is a blow-up naming its tag
        let mut closed = SerialHalo::new(bounds([false; 3], [0; 6]));
        let mut far = vec![particle(2.0, 0.5)];
        let err = closed.migrate(&mut far, 7, 0.5).unwrap_err();
        assert!(err.to_string().contains("step 7") && err.to_string().contains("tag 1"));
    }
}
