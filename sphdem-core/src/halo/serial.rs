//! One process: the whole box is the sub-domain, and periodic and mirror (GHOST) boundaries are
//! its only neighbours.

use super::{Boundaries, Face, FaceHalo, Transport};
use crate::fields::Fields;
use crate::particle::Particle;
use crate::species::Species;
use crate::vector::Vector;

/// The transport of a single process: there is no other rank to talk to.
#[derive(Copy, Clone, Debug, Default)]
pub struct Alone;

impl Transport for Alone {
    fn rank(&self) -> usize {
        0
    }
    fn size(&self) -> usize {
        1
    }
    fn swap<V: Vector, P: Fields<V>>(
        &self,
        to: Option<usize>,
        from: Option<usize>,
        _tag: i32,
        _send: &[P],
        _out: &mut Vec<P>,
    ) {
        assert!(
            to.is_none() && from.is_none(),
            "a single process has no neighbour rank"
        );
    }
    fn min_all(&self, x: f64) -> f64 {
        x
    }
    fn sum_all(&self, _xs: &mut [f64]) {}
}

/// The halo of a single process: periodic and mirror images of its own particles (of species
/// `P`, the fluid by default).
pub type SerialHalo<V, P = Particle<V>> = FaceHalo<V, Alone, P>;

impl<V: Vector, P: Species<V>> FaceHalo<V, Alone, P> {
    /// A serial halo over the global box.
    pub fn new(bounds: Boundaries<V>) -> Self {
        let faces = (0..V::NDIM)
            .map(|d| [0, 1].map(|side| Face::of_box(&bounds, d, side, None)))
            .collect();
        let (lower, upper) = (bounds.lower, bounds.upper);
        FaceHalo::with_faces(Alone, bounds, lower, upper, faces)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::halo::Halo;
    use glam::DVec2;

    fn bounds(periodic: [bool; 3], ghost: [u8; 6]) -> Boundaries<DVec2> {
        Boundaries {
            lower: DVec2::ZERO,
            upper: DVec2::ONE,
            periodic,
            ghost,
            dens_drop: [5.0, 0.0, 0.0],
            walls: [false; 6],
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

    /// Owners near the corners and edges of the unit square, moved by `shift` (within the box)
    /// and given velocity and density `shift` sets apart.
    fn owners(shift: f64) -> Vec<Particle<DVec2>> {
        let at = [
            (0.02, 0.03),
            (0.97, 0.01),
            (0.05, 0.96),
            (0.99, 0.98),
            (0.5, 0.04),
        ];
        at.iter()
            .enumerate()
            .map(|(k, &(x, y))| {
                let mut p = particle(x + shift, y - shift);
                p.tag = k as u64 + 1;
                p.v += DVec2::new(shift, -3.0 * shift);
                p.dens += 100.0 * shift;
                p
            })
            .collect()
    }

    /// The ghosts refreshed from moved owners are bit for bit those made afresh from them: the
    /// images of one rank are refreshed in one pass through composed maps (edge and corner
    /// images included), and where two maps jump the density, in steps.
    fn refresh_matches_fresh_images(b: Boundaries<DVec2>, steps: usize) {
        let mut halo = SerialHalo::new(b.clone());
        let mut ps = owners(0.0);
        halo.make_ghosts(&mut ps, 0.1);
        assert_eq!(halo.refresh_steps(), steps);
        let n = owners(0.0).len();
        assert!(ps.len() > n + 4, "corner images are made");
        ps[..n].copy_from_slice(&owners(0.004));
        halo.sync_ghosts(&mut ps);
        let mut fresh = owners(0.004);
        SerialHalo::new(b).make_ghosts(&mut fresh, 0.1);
        assert!(ps == fresh, "{ps:?}\n{fresh:?}");
        // the ghost states alone, refreshed the same way
        let mut states: Vec<Particle<DVec2>> = owners(0.0);
        halo.make_ghosts(&mut states, 0.1);
        states[..n].copy_from_slice(&owners(0.004));
        let mut written = states.clone();
        halo.sync_states(&mut states);
        assert!(states == fresh);
        // written by the owners, when one pass makes every ghost (a density jump on each of
        // two axes needs two)
        match halo.images() {
            Some(images) => {
                assert_ne!(written, fresh, "the ghosts are stale before");
                let (own, ghosts) = written.split_at_mut(n);
                let writer = images.writer(ghosts);
                // SAFETY: one call, over all owners
                unsafe { writer.set(0..n, own, |_, _| ()) };
                assert!(written == fresh);
            }
            None => assert!(steps > 1, "one pass, but no images"),
        }
    }

    #[test]
    fn periodic_and_mirror_images_refresh_in_one_pass_as_made_afresh() {
        // periodic in x (with DENS_DROP) and y: one pass
        refresh_matches_fresh_images(bounds([true, true, false], [0; 6]), 1);
        // periodic in x, no-slip mirrors in y: one pass
        refresh_matches_fresh_images(bounds([true, false, false], [0, 0, 2, 2, 0, 0]), 1);
        // a density jump on both axes: the corner images wait for the x images
        let both = Boundaries {
            dens_drop: [5.0, 3.0, 0.0],
            ..bounds([true, true, false], [0; 6])
        };
        refresh_matches_fresh_images(both, 2);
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
        // a particle far beyond a face lined by walls has crossed them: a blow-up naming its tag
        let mut closed = SerialHalo::new(Boundaries {
            walls: [true; 6],
            ..bounds([false; 3], [0; 6])
        });
        let mut far = vec![particle(2.0, 0.5)];
        let err = closed.migrate(&mut far, 7, 0.5).unwrap_err();
        assert!(err.to_string().contains("step 7") && err.to_string().contains("tag 1"));
        // an open face (neither periodic, a mirror nor walls) lets it go: removed, its tag given
        let mut open = SerialHalo::new(bounds([false; 3], [0; 6]));
        let mut leaving = vec![particle(0.5, 0.5), particle(2.0, 0.5), particle(0.5, -0.01)];
        leaving[1].tag = 2;
        leaving[2].tag = 3;
        let removed = open.migrate(&mut leaving, 7, 0.5).unwrap();
        assert_eq!(removed, vec![2, 3]);
        assert_eq!(leaving.len(), 1);
        assert_eq!(leaving[0].tag, 1);
    }
}
