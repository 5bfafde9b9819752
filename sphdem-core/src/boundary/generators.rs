//! Wall generators (the seed's `boundaryLine`, `boundaryPlane`, `boundaryCircle`,
//! `boundaryCylinder`; original-behaviour.md section 1): positions of wall particles at spacing
//! s = BFAC·PSEP in `layers` layers behind a wall surface, the first layer s/2 behind it, so the
//! surface lies halfway between the fluid's last lattice row and the wall's first, as on a
//! lattice that continues through the wall.
//!
//! A fluid particle within the support of the kernel of a wall must find wall particles all
//! across it, so a wall needs ⌈support·h/s⌉ layers ([`wall_layers`]); fewer is an error
//! ([`check_wall_layers`]).

use crate::error::SimError;
use crate::particle::{Kind, Particle};
use crate::vector::Vector;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// ⌈support·h/s⌉: the number of layers of spacing `spacing` that fill a kernel support of
/// radius `support`·`h` behind a wall.
pub fn wall_layers(support: f64, h: f64, spacing: f64) -> usize {
    // a ratio within round-off of an integer (2·1.3/1.3) counts as that integer
    (support * h / spacing - 1e-9).ceil().max(1.0) as usize
}

/// Check that `layers` layers of spacing `spacing` fill the kernel support `support`·`h` and
/// that the spacing is a positive number not coarser than h, naming the value and the fix.
pub fn check_wall_layers(
    support: f64,
    h: f64,
    spacing: f64,
    layers: usize,
) -> Result<(), SimError> {
    if !(spacing.is_finite() && spacing > 0.0 && spacing <= h) {
        return Err(SimError::Config(format!(
            "wall particle spacing {spacing:e} is unusable with h = {h:e}: use a positive \
             spacing no larger than h (BFAC·PSEP with BFAC ≈ 1)"
        )));
    }
    let needed = wall_layers(support, h, spacing);
    if layers < needed {
        return Err(SimError::Config(format!(
            "{layers} wall layers of spacing {spacing:e} do not fill the kernel's support \
             {:e}: use at least {needed} layers",
            support * h
        )));
    }
    Ok(())
}

/// The number of spacings `spacing` in `length`, if it is a whole number (to 1e-6).
fn whole_spacings(length: f64, spacing: f64, what: &str) -> Result<usize, SimError> {
    let n = (length / spacing).round();
    if !(n >= 1.0 && ((length / spacing) - n).abs() < 1e-6) {
        return Err(SimError::Config(format!(
            "{what} {length:e} is not a whole number of wall spacings {spacing:e}: choose a \
             spacing that divides it (it is {:.4} spacings)",
            length / spacing
        )));
    }
    Ok(n as usize)
}

/// The walls around the box [`lower`, `upper`]: every point of the lattice lower + (i + ½)s
/// outside the box by at most `layers` spacings, corners included, except beyond the faces that
/// `open` marks (`open[2d]` the lower face of axis d, `open[2d + 1]` the upper one; missing
/// entries are closed). The box's sides must be whole numbers of spacings.
pub fn box_walls<V: Vector>(
    lower: V,
    upper: V,
    spacing: f64,
    layers: usize,
    open: &[bool],
) -> Result<Vec<V>, SimError> {
    let nd = V::NDIM;
    let mut n = [1usize; 3];
    for (d, n) in n.iter_mut().enumerate().take(nd) {
        *n = whole_spacings(upper.get(d) - lower.get(d), spacing, "a side of the box")?;
    }
    let is_open = |face: usize| open.get(face).copied().unwrap_or(false);
    let l = layers as i64;
    let range = |d: usize| -> std::ops::Range<i64> {
        if d >= nd {
            return 0..1;
        }
        let lo = if is_open(2 * d) { 0 } else { -l };
        let hi = n[d] as i64 + if is_open(2 * d + 1) { 0 } else { l };
        lo..hi
    };
    let mut points = Vec::new();
    for k in range(2) {
        for j in range(1) {
            for i in range(0) {
                let idx = [i, j, k];
                let inside = (0..nd).all(|d| idx[d] >= 0 && idx[d] < n[d] as i64);
                if inside {
                    continue;
                }
                let mut r = lower;
                for (d, &id) in idx.iter().enumerate().take(nd) {
                    r.set(d, lower.get(d) + (id as f64 + 0.5) * spacing);
                }
                points.push(r);
            }
        }
    }
    Ok(points)
}

/// A straight wall in 2D along the segment from `a` to `b` (a whole number of spacings long),
/// the fluid on the side of the unit normal `into_fluid`: `layers` rows of points at
/// a + (i + ½)s t − (l + ½)s n, t the unit tangent.
pub fn line_walls(
    a: DVec2,
    b: DVec2,
    into_fluid: DVec2,
    spacing: f64,
    layers: usize,
) -> Result<Vec<DVec2>, SimError> {
    let n_along = whole_spacings((b - a).length(), spacing, "the wall's length")?;
    let t = (b - a).normalize();
    let n = into_fluid.normalize();
    Ok((0..layers)
        .flat_map(|l| {
            (0..n_along).map(move |i| {
                a + t * ((i as f64 + 0.5) * spacing) - n * ((l as f64 + 0.5) * spacing)
            })
        })
        .collect())
}

/// A flat wall in 3D over the parallelogram `corner` + u·`edge_u` + v·`edge_v` (u, v ∈ [0, 1],
/// edges a whole number of spacings long), the fluid on the side of `into_fluid`: `layers`
/// layers of points a lattice spacing apart.
pub fn plane_walls(
    corner: DVec3,
    edge_u: DVec3,
    edge_v: DVec3,
    into_fluid: DVec3,
    spacing: f64,
    layers: usize,
) -> Result<Vec<DVec3>, SimError> {
    let nu = whole_spacings(edge_u.length(), spacing, "the wall's first edge")?;
    let nv = whole_spacings(edge_v.length(), spacing, "the wall's second edge")?;
    let (tu, tv, n) = (
        edge_u.normalize(),
        edge_v.normalize(),
        into_fluid.normalize(),
    );
    let mut points = Vec::with_capacity(nu * nv * layers);
    for l in 0..layers {
        for j in 0..nv {
            for i in 0..nu {
                points.push(
                    corner + tu * ((i as f64 + 0.5) * spacing) + tv * ((j as f64 + 0.5) * spacing)
                        - n * ((l as f64 + 0.5) * spacing),
                );
            }
        }
    }
    Ok(points)
}

/// Which side of a curved wall the fluid is on.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum FluidSide {
    /// Fluid inside the circle (a round tank): the wall rings lie outside the radius.
    Inside,
    /// Fluid outside the circle (an obstacle): the wall rings lie inside the radius.
    Outside,
}

/// The radii of the rings of a curved wall of radius `radius`: R ± (l + ½)s, l < `layers`, away
/// from the fluid, and the number of points on each, round(2πr/s) (at least one).
fn rings(
    radius: f64,
    side: FluidSide,
    spacing: f64,
    layers: usize,
) -> impl Iterator<Item = (f64, usize)> {
    (0..layers).filter_map(move |l| {
        let offset = (l as f64 + 0.5) * spacing;
        let r = match side {
            FluidSide::Inside => radius + offset,
            FluidSide::Outside => radius - offset,
        };
        (r > 0.0).then(|| (r, ((2.0 * PI * r / spacing).round() as usize).max(1)))
    })
}

/// A circular wall in 2D of radius `radius` about `centre`: `layers` rings of points, about a
/// spacing apart along each ring, on the side away from the fluid.
pub fn circle_walls(
    centre: DVec2,
    radius: f64,
    side: FluidSide,
    spacing: f64,
    layers: usize,
) -> Vec<DVec2> {
    rings(radius, side, spacing, layers)
        .flat_map(|(r, n)| {
            (0..n).map(move |i| {
                let phi = 2.0 * PI * i as f64 / n as f64;
                centre + DVec2::new(phi.cos(), phi.sin()) * r
            })
        })
        .collect()
}

/// A cylindrical wall in 3D about the z axis through `centre` (x, y), from `z0` to `z1` (a whole
/// number of spacings apart): the rings of [`circle_walls`] stacked at z0 + (k + ½)s.
pub fn cylinder_walls(
    centre: DVec2,
    radius: f64,
    z0: f64,
    z1: f64,
    side: FluidSide,
    spacing: f64,
    layers: usize,
) -> Result<Vec<DVec3>, SimError> {
    let nz = whole_spacings(z1 - z0, spacing, "the cylinder's length")?;
    let ring = circle_walls(centre, radius, side, spacing, layers);
    Ok((0..nz)
        .flat_map(|k| {
            let z = z0 + (k as f64 + 0.5) * spacing;
            ring.iter().map(move |p| p.extend(z))
        })
        .collect())
}

/// Wall particles (kind sphBoundary) at `positions`, moving with the wall velocity `velocity`,
/// of density `dens` and mass dens·s^NDIM for spacing `spacing`, smoothing length `h`, tagged
/// from `first_tag` on.
pub fn wall_particles<V: Vector>(
    positions: &[V],
    velocity: V,
    dens: f64,
    spacing: f64,
    h: f64,
    first_tag: u64,
) -> Vec<Particle<V>> {
    let mass = dens * spacing.powi(V::NDIM as i32);
    positions
        .iter()
        .enumerate()
        .map(|(k, &r)| Particle {
            iam: Kind::SphBoundary,
            ..Particle::sph(first_tag + k as u64, r, velocity, dens, mass, h)
        })
        .collect()
}

/// The seed's repulsive boundary on the faces of the box [`lower`, `upper`] (for
/// [`crate::boundary::normal_repulsion`]): on every face not marked `open` (as in
/// [`box_walls`]), one layer of points lower + i·s on the face itself, edges and corners
/// included, each with the face's unit normal into the box. Faces that meet share their edge
/// points, each copy with its own face's normal, so every face's weights sum to one up to the
/// corner. The box's sides must be whole numbers of spacings.
pub fn boundary_box<V: Vector>(
    lower: V,
    upper: V,
    spacing: f64,
    open: &[bool],
) -> Result<Vec<(V, V)>, SimError> {
    let nd = V::NDIM;
    let mut n = [0usize; 3];
    for (d, n) in n.iter_mut().enumerate().take(nd) {
        *n = whole_spacings(upper.get(d) - lower.get(d), spacing, "a side of the box")?;
    }
    let mut sites = Vec::new();
    for d in 0..nd {
        for (side, at) in [(0usize, lower.get(d)), (1, upper.get(d))] {
            if open.get(2 * d + side).copied().unwrap_or(false) {
                continue;
            }
            let mut normal = V::ZERO;
            normal.set(d, if side == 0 { 1.0 } else { -1.0 });
            // the lattice of the face: every axis but d, 0..=n
            let count = |e: usize| if e < nd && e != d { n[e] + 1 } else { 1 };
            for k in 0..count(2) {
                for j in 0..count(1) {
                    for i in 0..count(0) {
                        let idx = [i, j, k];
                        let mut r = lower;
                        for (e, &ie) in idx.iter().enumerate().take(nd) {
                            r.set(e, lower.get(e) + ie as f64 * spacing);
                        }
                        r.set(d, at);
                        sites.push((r, normal));
                    }
                }
            }
        }
    }
    Ok(sites)
}

/// The seed's repulsive boundary along the segment from `a` to `b` in 2D (a whole number of
/// spacings long): points a + i·s t, both ends included, with the unit normal `into_fluid`.
pub fn boundary_line(
    a: DVec2,
    b: DVec2,
    into_fluid: DVec2,
    spacing: f64,
) -> Result<Vec<(DVec2, DVec2)>, SimError> {
    let n_along = whole_spacings((b - a).length(), spacing, "the wall's length")?;
    let (t, n) = ((b - a).normalize(), into_fluid.normalize());
    Ok((0..=n_along)
        .map(|i| (a + t * (i as f64 * spacing), n))
        .collect())
}

/// Repulsive boundary particles (kind boundary) at the `sites` (position, unit normal into the
/// fluid), at rest, of density `dens` and mass dens·s^NDIM for spacing `spacing`, smoothing
/// length `h`, tagged from `first_tag` on.
pub fn boundary_particles<V: Vector>(
    sites: &[(V, V)],
    dens: f64,
    spacing: f64,
    h: f64,
    first_tag: u64,
) -> Vec<Particle<V>> {
    let positions: Vec<V> = sites.iter().map(|&(r, _)| r).collect();
    wall_particles(&positions, V::ZERO, dens, spacing, h, first_tag)
        .into_iter()
        .zip(sites)
        .map(|(p, &(_, normal))| Particle {
            iam: Kind::Boundary,
            normal,
            ..p
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_boundary_box_has_its_faces_corners_shared() {
        // 2D, 4 × 2 spacings, open top: floor 5 points, sides 3 each
        let sites = boundary_box(
            DVec2::ZERO,
            DVec2::new(4.0, 2.0),
            1.0,
            &[false, false, false, true],
        )
        .unwrap();
        assert_eq!(sites.len(), 5 + 3 + 3);
        let at_origin: Vec<_> = sites.iter().filter(|s| s.0 == DVec2::ZERO).collect();
        assert_eq!(
            at_origin.len(),
            2,
            "the corner is on the floor and the left side"
        );
        assert!(sites.iter().all(|&(r, n)| {
            (r.y == 0.0 && n == DVec2::Y)
                || (r.x == 0.0 && n == DVec2::X)
                || (r.x == 4.0 && n == -DVec2::X)
        }));
        // 3D closed unit cube of 2 spacings: 6 faces of 3 × 3
        let cube = boundary_box(DVec3::ZERO, DVec3::ONE, 0.5, &[]).unwrap();
        assert_eq!(cube.len(), 6 * 9);
        assert!(
            cube.iter()
                .all(|&(r, n)| (r + n * 0.5).cmpge(DVec3::ZERO).all()
                    && (r + n * 0.5).cmple(DVec3::ONE).all()),
            "normals point into the box"
        );
        let line = boundary_line(DVec2::ZERO, DVec2::new(0.0, 3.0), DVec2::X, 1.0).unwrap();
        assert_eq!(line.len(), 4);
        assert!(boundary_line(DVec2::ZERO, DVec2::new(0.0, 2.5), DVec2::X, 1.0).is_err());
    }

    #[test]
    fn layers_fill_the_support() {
        assert_eq!(wall_layers(2.0, 1.3, 1.0), 3);
        assert_eq!(wall_layers(2.0, 1.5, 1.0), 3);
        assert_eq!(wall_layers(2.0, 2.0, 1.0), 4);
        assert!(check_wall_layers(2.0, 1.3, 1.0, 3).is_ok());
        let few = check_wall_layers(2.0, 1.3, 1.0, 2).unwrap_err().to_string();
        assert!(few.contains("at least 3 layers"), "{few}");
        let coarse = check_wall_layers(2.0, 1.3, 2.0, 5).unwrap_err().to_string();
        assert!(coarse.contains("spacing 2e0"), "{coarse}");
    }

    #[test]
    fn box_walls_continue_the_lattice_with_corners() {
        let (lo, hi) = (DVec2::new(0.0, 0.0), DVec2::new(4.0, 3.0));
        let all = box_walls(lo, hi, 1.0, 2, &[]).unwrap();
        // (4 + 4)(3 + 4) − 4·3 points
        assert_eq!(all.len(), 8 * 7 - 12);
        assert!(all.contains(&DVec2::new(-1.5, -1.5)) && all.contains(&DVec2::new(5.5, 4.5)));
        assert!(all
            .iter()
            .all(|p| p.x < 0.0 || p.x > 4.0 || p.y < 0.0 || p.y > 3.0));
        // an open top: nothing above y = 3, the side walls reach it
        let tank = box_walls(lo, hi, 1.0, 2, &[false, false, false, true]).unwrap();
        assert_eq!(tank.len(), 8 * 5 - 12);
        assert!(tank.iter().all(|p| p.y < 3.0));
        assert!(tank.contains(&DVec2::new(-0.5, 2.5)));
        let err = box_walls(lo, DVec2::new(4.5, 3.0), 1.0, 2, &[]).unwrap_err();
        assert!(err.to_string().contains("4.5000 spacings"), "{err}");
    }

    #[test]
    fn box_walls_in_3d() {
        let all = box_walls(DVec3::ZERO, DVec3::splat(2.0), 1.0, 1, &[]).unwrap();
        assert_eq!(all.len(), 4 * 4 * 4 - 8);
    }

    #[test]
    fn line_and_plane_walls_lie_behind_the_surface() {
        let line = line_walls(DVec2::ZERO, DVec2::new(3.0, 0.0), DVec2::Y, 0.5, 2).unwrap();
        assert_eq!(line.len(), 12);
        assert!(line.contains(&DVec2::new(0.25, -0.25)) && line.contains(&DVec2::new(2.75, -0.75)));
        let plane = plane_walls(DVec3::ZERO, DVec3::X, DVec3::Y * 2.0, DVec3::Z, 0.5, 3).unwrap();
        assert_eq!(plane.len(), 2 * 4 * 3);
        assert!(plane.iter().all(|p| p.z < 0.0 && p.z > -1.5));
    }

    #[test]
    fn circles_and_cylinders_keep_the_spacing() {
        let tank = circle_walls(DVec2::ZERO, 1.0, FluidSide::Inside, 0.1, 3);
        let obstacle = circle_walls(DVec2::ZERO, 1.0, FluidSide::Outside, 0.1, 3);
        for (points, rmin, rmax) in [(&tank, 1.0, 1.3), (&obstacle, 0.7, 1.0)] {
            assert!(points
                .iter()
                .all(|p| p.length() > rmin && p.length() < rmax));
            // the points of a ring are one spacing apart to 1 %
            let ring: Vec<_> = points
                .iter()
                .filter(|p| (p.length() - (rmin + 0.05)).abs() < 1e-9)
                .collect();
            let gap = (*ring[1] - *ring[0]).length();
            assert!((gap - 0.1).abs() < 1e-3, "{gap}");
        }
        let cyl = cylinder_walls(DVec2::ZERO, 1.0, 0.0, 1.0, FluidSide::Inside, 0.1, 3).unwrap();
        assert_eq!(cyl.len(), 10 * tank.len());
    }
}
