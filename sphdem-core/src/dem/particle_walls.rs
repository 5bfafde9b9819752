//! Grains against walls made of particles (seed section 6.1: "normally the dem particles collide
//! with any boundary particle boundaries"; the switch `LIQ_DEM_CUSTOM_WALL_CONTACTS` turns it
//! off, [`DemScheme::WALL_PARTICLE_CONTACTS`](super::scheme::DemScheme::WALL_PARTICLE_CONTACTS)).
//!
//! A grain does not touch the wall particles one by one: a sphere against a lattice of spheres
//! rests in its dimples, about a spacing below the wall surface, and bumps as it rolls over them
//! (coupling-and-dem.md §5 item 7). Instead the wall surface is reconstructed from the particles
//! within reach, and the grain has one contact with it, with the same laws as a plane wall.
//!
//! **Surface points.** A wall particle w with wall neighbours w' within 2s (s the wall spacing)
//! is a surface point if c_w = Σ W(|r_ww'|/2s) r_ww'/|r_ww'| is at least [`SURFACE_THRESHOLD`]
//! of m_w = Σ W(|r_ww'|/2s) (W the Wendland C2 shape (1 − q)⁴(1 + 4q), r_ww' = r_w − r_w'): the
//! particles of a wall's interior have neighbours on every side and c_w = 0, those of its outer
//! layer lack the fluid side and |c_w|/m_w = 0.23 on a cubic lattice. Its outward normal is
//! n_w = c_w/|c_w|, and its tangent plane lies s/2 beyond it (where the dummy-wall fluid boundary
//! sits, [`crate::boundary::generators`]).
//!
//! **The reconstructed contact** of a sphere of radius R at r is the implicit moving least
//! squares surface of the surface points with their normals (Shen, O'Brien & Shewchuk 2004,
//! "Interpolating and approximating implicit surfaces from polygon soup", SIGGRAPH; Kolluri
//! 2008, "Provably good moving least squares", ACM Trans. Algorithms 4:18): with
//! a_w = (r − r_w)·n_w the height of the centre over w's layer and the weights
//!
//! φ_w = W(|r − r_w|/H) S(a_w/(s/2)), S(x) = x²(3 − 2x) on [0, 1], 0 below, 1 above,
//!
//! the distance from the surface to the centre, the normal and the surface velocity are
//!
//! d = Σ φ_w (a_w − s/2) / Σ φ_w, n = Σ φ_w n_w / |Σ φ_w n_w|, v_wall = Σ φ_w v_w / Σ φ_w,
//!
//! and the overlap δ = R − d. H = ρ + 2s, ρ the height over a wall at which the law stops acting
//! ([`NormalLaw::wall_reach`](super::contact::NormalLaw::wall_reach)), so that at that height the
//! grain sees the surface points 1.5 s around its foot. S drops the points whose layer the centre
//! is behind (the back face of a thin wall) and is 1 for every point whose tangent plane the
//! centre has not crossed.
//!
//! Why this form: along a flat wall every surface point has the same n_w and the same a_w, so d,
//! n and δ are exactly those of the plane s/2 beyond the outer layer, whatever the weights: no
//! ripple as the grain moves over the particles, the rest height of a plane, and the
//! restitution and contact time of a plane. The weights only decide how the planes of the points
//! blend where the normals differ: smoothly (W vanishes with its first two derivatives at H), so
//! a grain rolls round an edge or a curved wall without a jump. The price is in those places:
//! a concave corner is rounded over about the kernel's reach (a grain on a floor within 1.5 s of a
//! side wall feels a little of it; at 0.9 s from the three faces of a box's corner a sphere of
//! radius s overlaps 0.07 s, against 0.1 s for each face alone), and on a wall of radius of
//! curvature R_c the surface is off by about ⟨ℓ²⟩/(2R_c), ℓ the distance of the points from the
//! foot (outwards for a convex wall, inwards for a concave one), and the normal tilts where the
//! rings of a curved wall are not in line (inside a pipe of radius 20 s: 0.017 s and 0.021 rad).
//!
//! **History.** The grain has one contact with the reconstructed surface, whatever particles make
//! it, so its tangential spring is kept under one tag,
//! [`PARTICLE_WALL_TAG`](super::particle::PARTICLE_WALL_TAG): a spring per wall
//! particle would be reset each time the grain rolls off one, which is the bumpiness again.
//!
//! The surface points are found once, when the walls are given (or, in a coupled scene, each
//! time the fluid's particles are rebuilt or its walls move), and kept in a cell grid over this
//! rank's sub-domain, the points of each cell sorted by tag and position, from which the DEM
//! stage lists each grain's candidates at each rebuild ([`ParticleWalls::list`]): a grain's
//! contact sums them in the same order on any number of threads and ranks.

use crate::error::SimError;
use crate::neighbours::{CellGrid, VerletLists};
use glam::DVec3;
use rayon::prelude::*;

/// The smallest |c_w|/m_w of a surface point (see the module documentation): half the 0.23 of a
/// flat wall's outer layer, well above the zero of an interior particle.
pub const SURFACE_THRESHOLD: f64 = 0.1;

/// A wall particle as the grains see it: its tag, position and the velocity of the wall.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct WallParticle {
    /// Unique identifier (orders the sums).
    pub tag: u64,
    /// Position.
    pub r: DVec3,
    /// Velocity of the wall surface there.
    pub v: DVec3,
}

impl WallParticle {
    /// Wall particles at `positions`, at rest, tagged from `first_tag` on (as
    /// [`crate::boundary::wall_particles`] tags a fluid's).
    pub fn at_rest(positions: &[DVec3], first_tag: u64) -> Vec<WallParticle> {
        positions
            .iter()
            .enumerate()
            .map(|(k, &r)| WallParticle {
                tag: first_tag + k as u64,
                r,
                v: DVec3::ZERO,
            })
            .collect()
    }
}

/// A surface point: a wall particle of a wall's outer layer with its outward normal.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
struct SurfacePoint {
    r: DVec3,
    n: DVec3,
    v: DVec3,
}

/// The Wendland C2 shape (1 − q)⁴(1 + 4q) for q = r/H < 1, 0 beyond.
#[inline(always)]
fn wendland(q: f64) -> f64 {
    if q >= 1.0 {
        return 0.0;
    }
    let t = 1.0 - q;
    let t2 = t * t;
    t2 * t2 * (1.0 + 4.0 * q)
}

/// The smooth step S(x) = x²(3 − 2x) on [0, 1], 0 below and 1 above.
#[inline(always)]
fn smooth_step(x: f64) -> f64 {
    if x >= 1.0 {
        1.0
    } else if x <= 0.0 {
        0.0
    } else {
        x * x * (3.0 - 2.0 * x)
    }
}

/// The key that orders points independently of the order they were given in: tag, then position.
fn order(p: &WallParticle) -> (u64, [u64; 3]) {
    (p.tag, p.r.to_array().map(f64::to_bits))
}

/// The wall surface the grains of this rank see, reconstructed from the wall particles.
#[derive(Clone, Debug, Default)]
pub struct ParticleWalls {
    /// The wall spacing s.
    spacing: f64,
    /// The largest kernel radius H a grain may use; the grid's cells are 2·H_max wide, so the
    /// lists of radius H_max + margin (margin at most H_max) see every point they need.
    reach: f64,
    grid: CellGrid<DVec3>,
    /// The surface points (the grid's entries index them).
    surface: Vec<SurfacePoint>,
}

impl ParticleWalls {
    /// How far beyond a box the wall particles given to [`ParticleWalls::new`] must reach for
    /// grains whose law reaches `reach` over a wall, at wall spacing `spacing`: the surface
    /// points it keeps (within 2·H_max + s, H_max = ρ_max + 2s) and their neighbours within the
    /// normals' stencil 2s.
    pub fn wall_pad(reach: f64, spacing: f64) -> f64 {
        2.0 * (reach + 2.0 * spacing) + 3.0 * spacing
    }

    /// The surface of the wall particles `walls` of lattice spacing `spacing`, for grains whose
    /// law reaches at most `reach` = ρ_max above a wall, in the box [`lower`, `upper`] (this
    /// rank's sub-domain): the surface points within 2·H_max + s of it are kept, H_max = ρ_max +
    /// 2s (a list of radius H_max plus a margin of at most H_max from a grain in the box, and s
    /// more). `walls` must hold every wall particle within [`ParticleWalls::wall_pad`] of the
    /// box. Refused: a spacing that is not a positive number.
    pub fn new(
        walls: &[WallParticle],
        spacing: f64,
        reach: f64,
        lower: DVec3,
        upper: DVec3,
    ) -> Result<Self, SimError> {
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(SimError::Config(format!(
                "wall particle spacing {spacing} for the grains' contacts must be a positive \
                 number (BFAC·PSEP, the spacing the walls were generated with)"
            )));
        }
        let h_max = reach + 2.0 * spacing;
        let (stencil, pad) = (2.0 * spacing, 2.0 * h_max + spacing);
        let keep = |r: DVec3, pad: f64| {
            (r.cmpge(lower - DVec3::splat(pad)) & r.cmple(upper + DVec3::splat(pad))).all()
        };
        let mut near: Vec<WallParticle> = walls
            .iter()
            .copied()
            .filter(|w| keep(w.r, pad + stencil))
            .collect();
        near.sort_unstable_by_key(order);
        let mut normals = CellGrid::default();
        normals.reshape(
            lower - DVec3::splat(pad + stencil),
            upper + DVec3::splat(pad + stencil),
            stencil,
        );
        normals.fill(near.len(), |i| (near[i].r, 0.0));
        let entries = normals.entries();
        let points: Vec<SurfacePoint> = near
            .par_iter()
            .filter(|w| keep(w.r, pad))
            .filter_map(|w| {
                let (mut c, mut m) = (DVec3::ZERO, 0.0);
                for &(a, b) in normals.rows(w.r).ranges() {
                    for e in &entries[a as usize..b as usize] {
                        let d = w.r - e.r;
                        let len = d.length();
                        if len > 0.0 {
                            let k = wendland(len / stencil);
                            c += d * (k / len);
                            m += k;
                        }
                    }
                }
                let len = c.length();
                (m > 0.0 && len >= SURFACE_THRESHOLD * m).then(|| SurfacePoint {
                    r: w.r,
                    n: c / len,
                    v: w.v,
                })
            })
            .collect();
        let mut grid = CellGrid::default();
        grid.reshape(
            lower - DVec3::splat(pad),
            upper + DVec3::splat(pad),
            2.0 * h_max,
        );
        grid.fill(points.len(), |i| (points[i].r, 0.0));
        Ok(ParticleWalls {
            spacing,
            reach: h_max,
            grid,
            surface: points,
        })
    }

    /// The number of surface points this rank keeps.
    pub fn surface_points(&self) -> usize {
        self.surface.len()
    }

    /// Fill `lists` with the surface points within H_max + `margin` of each of `n` points
    /// (`point(i)`), in the grid's order: the candidates of [`ParticleWalls::touch_among`] while
    /// no point has moved more than `margin`. The margin (the grains' Verlet skin, 0.2 of their
    /// reach) is at most H_max, which the grid's cells of 2·H_max cover.
    pub fn list(
        &self,
        lists: &mut VerletLists,
        n: usize,
        point: impl Fn(usize) -> DVec3 + Sync,
        margin: f64,
    ) {
        assert!(
            margin <= self.reach,
            "a wall list margin {margin} beyond H_max {} (the grid's cells are 2·H_max)",
            self.reach
        );
        lists.build_cross(&self.grid, n, point, self.reach + margin);
    }

    /// The reconstructed contact (n, δ, v_wall) of a sphere of `radius` at `r` whose law acts
    /// up to the height `reach` = ρ over a wall (see the module documentation), or `None` if no
    /// surface point is within H = ρ + 2s (H at most the H_max the walls were made for).
    pub fn touch(&self, r: DVec3, radius: f64, reach: f64) -> Option<(DVec3, f64, DVec3)> {
        let entries = self.grid.entries();
        let near = self.grid.rows(r);
        let candidates = near
            .ranges()
            .iter()
            .flat_map(|&(a, b)| &entries[a as usize..b as usize])
            .map(|e| e.index);
        self.touch_among(r, radius, reach, candidates)
    }

    /// [`ParticleWalls::touch`] among the surface points `candidates` (every one within H of
    /// `r`, in the grid's order: a list of [`ParticleWalls::list`]).
    #[inline]
    pub fn touch_among(
        &self,
        r: DVec3,
        radius: f64,
        reach: f64,
        candidates: impl IntoIterator<Item = u32>,
    ) -> Option<(DVec3, f64, DVec3)> {
        let s = self.spacing;
        let h = (reach + 2.0 * s).min(self.reach);
        let (h2, inv_h, half, inv_half) = (h * h, 1.0 / h, 0.5 * s, 2.0 / s);
        let (mut sum, mut d, mut n, mut v) = (0.0, 0.0, DVec3::ZERO, DVec3::ZERO);
        for k in candidates {
            let p = &self.surface[k as usize];
            let dr = r - p.r;
            let q2 = dr.length_squared();
            let above = dr.dot(p.n);
            if q2 >= h2 || above <= 0.0 {
                continue;
            }
            let w = wendland(q2.sqrt() * inv_h) * smooth_step(above * inv_half);
            sum += w;
            d += w * (above - half);
            n += p.n * w;
            v += p.v * w;
        }
        if sum <= 0.0 {
            return None;
        }
        let n = n.try_normalize()?;
        Some((n, radius - d / sum, v / sum))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::generators::{box_walls, cylinder_walls, plane_walls, FluidSide};
    use glam::DVec2;

    fn particles(points: &[DVec3]) -> Vec<WallParticle> {
        WallParticle::at_rest(points, 0)
    }

    /// A 3-layer floor of spacing 1 under [0, 12]², surface z = 0.
    fn floor() -> ParticleWalls {
        let pts = plane_walls(
            DVec3::ZERO,
            DVec3::X * 12.0,
            DVec3::Y * 12.0,
            DVec3::Z,
            1.0,
            3,
        )
        .unwrap();
        ParticleWalls::new(
            &particles(&pts),
            1.0,
            1.0,
            DVec3::splat(-2.0),
            DVec3::splat(14.0),
        )
        .unwrap()
    }

    #[test]
    fn the_outer_layer_is_the_surface() {
        // 12 × 12 on top, the bottom layer (the back face, normal down) and the 44 edge
        // particles of the middle layer (the patch's sides): not the middle layer's interior
        let w = floor();
        assert_eq!(w.surface_points(), 2 * 144 + 44);
        let top: Vec<_> = w.surface.iter().filter(|p| p.r.z > -1.0).collect();
        assert_eq!(top.len(), 144);
        // away from the patch's edges the normal is exactly up
        for p in top
            .iter()
            .filter(|p| p.r.x > 2.0 && p.r.x < 10.0 && p.r.y > 2.0 && p.r.y < 10.0)
        {
            assert!((p.n - DVec3::Z).length() < 1e-14, "{p:?}");
        }
    }

    #[test]
    fn a_flat_floor_is_the_plane_half_a_spacing_beyond_its_outer_layer() {
        // anywhere over the interior, at heights from a deep overlap to the edge of the reach,
        // the contact is the plane z = 0's to round-off
        let w = floor();
        let mut worst: f64 = 0.0;
        for i in 0..40 {
            for k in 0..8 {
                let r = DVec3::new(
                    4.0 + 0.1 * i as f64,
                    5.0 + 0.037 * i as f64,
                    0.3 + 0.2 * k as f64,
                );
                let (n, delta, v) = w.touch(r, 1.0, 1.0).unwrap();
                worst = worst.max((delta - (1.0 - r.z)).abs());
                assert!((n - DVec3::Z).length() < 1e-14 && v == DVec3::ZERO);
            }
        }
        assert!(worst < 1e-14, "{worst}");
        // out of reach: nothing (H = 1 + 2 = 3, the outer layer is at −0.5)
        assert!(w.touch(DVec3::new(6.0, 6.0, 2.6), 1.0, 1.0).is_none());
    }

    #[test]
    fn a_box_corner_pushes_out_of_the_corner() {
        // the lower corner of a box [0, 8]³ of spacing 1 with 3 layers: at the corner's diagonal,
        // 0.9 from each face, the normal is along (1, 1, 1), and the overlap of a unit sphere
        // is less than each face's 0.1 (the corner is rounded) but not by much
        let pts = box_walls(DVec3::ZERO, DVec3::splat(8.0), 1.0, 3, &[]).unwrap();
        let w =
            ParticleWalls::new(&particles(&pts), 1.0, 1.0, DVec3::ZERO, DVec3::splat(8.0)).unwrap();
        let r = DVec3::splat(0.9);
        let (n, delta, _) = w.touch(r, 1.0, 1.0).unwrap();
        assert!((n - DVec3::ONE.normalize()).length() < 1e-12, "{n}");
        println!("corner: overlap {delta:.4} (each face 0.1)");
        assert!(delta > 0.05 && delta < 0.1, "{delta}");
        // a face's middle is its plane
        let (n, delta, _) = w.touch(DVec3::new(4.0, 4.0, 0.8), 1.0, 1.0).unwrap();
        assert!((n - DVec3::Z).length() < 1e-12 && (delta - 0.2).abs() < 1e-12);
    }

    #[test]
    fn a_pipe_is_its_cylinder_to_the_curvature_error() {
        // the inside of a pipe of radius 20 (spacing 1): at 0.8 from the wall the overlap of a
        // unit sphere is 0.2, to the ⟨ℓ²⟩/(2R_c) ≈ 0.05 of the module documentation (measured
        // 0.017), and the normal is radial to the tilt of the rings' normals, whose neighbours
        // on the next ring are not in line (measured 0.021 rad)
        let pts = cylinder_walls(DVec2::ZERO, 20.0, 0.0, 10.0, FluidSide::Inside, 1.0, 3).unwrap();
        let w = ParticleWalls::new(
            &particles(&pts),
            1.0,
            1.0,
            DVec3::new(-21.0, -21.0, 0.0),
            DVec3::new(21.0, 21.0, 10.0),
        )
        .unwrap();
        let (mut worst, mut tilt): (f64, f64) = (0.0, 0.0);
        for i in 0..20 {
            let phi = 0.1 * i as f64;
            let r = DVec3::new(19.2 * phi.cos(), 19.2 * phi.sin(), 5.0);
            let (n, delta, _) = w.touch(r, 1.0, 1.0).unwrap();
            worst = worst.max((delta - 0.2).abs());
            let radial = -DVec3::new(phi.cos(), phi.sin(), 0.0);
            tilt = tilt.max((n - radial).length());
        }
        println!("pipe of radius 20 s: overlap error {worst:.3e} s, normal {tilt:.3e} rad");
        assert!(worst < 0.05 && tilt < 0.03, "{worst} {tilt}");
    }

    #[test]
    fn a_bad_spacing_is_refused() {
        let e = ParticleWalls::new(&[], 0.0, 1.0, DVec3::ZERO, DVec3::ONE).unwrap_err();
        assert!(e.to_string().contains("spacing 0"), "{e}");
    }
}
