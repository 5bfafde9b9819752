//! The seed's helpers that fill a region with grains (seed section 6.1, `misc.h`):
//! `addGridDEMparticles`, `addRandomDEMparticles` and `addRandomDEMparticlesCyl`. Each returns
//! equal spheres of radius R and density ρ_p with tags from `first_tag` up; the random ones are
//! reproducible (a pure function of the seed key) and never overlap.

use super::particle::DemParticle;
use crate::random::unit_deviate;
use glam::DVec3;
use std::collections::HashMap;

/// What every helper needs to make a grain.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Grains {
    /// Radius R (`DEM_RADIUS`).
    pub radius: f64,
    /// Density ρ_p (`DEM_DENS`).
    pub density: f64,
    /// The tag of the first grain.
    pub first_tag: u64,
}

impl Grains {
    fn make(&self, k: usize, r: DVec3) -> DemParticle {
        DemParticle::sphere(
            self.first_tag + k as u64,
            r,
            DVec3::ZERO,
            self.radius,
            self.density,
        )
    }

    /// Volume of one grain, (4/3) π R³ (`DEM_VOL`).
    pub fn volume(&self) -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * self.radius.powi(3)
    }
}

/// Grains on a simple cubic lattice of the given spacing in the box [min, max]: centres at
/// min + (i + ½)·spacing for every i whose centre lies inside, x fastest.
pub fn add_grid_dem_particles_spaced(
    grains: &Grains,
    min: DVec3,
    max: DVec3,
    spacing: f64,
) -> Vec<DemParticle> {
    let count = |d: usize| ((max[d] - min[d]) / spacing + 1e-9).floor().max(0.0) as usize;
    let (nx, ny, nz) = (count(0), count(1), count(2));
    let mut out = Vec::with_capacity(nx * ny * nz);
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let c = DVec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5);
                out.push(grains.make(out.len(), min + c * spacing));
            }
        }
    }
    out
}

/// The simple cubic lattice of nominal porosity ε that fits a whole number of cells across
/// `side`: n = the whole number nearest side/s (at least 1) for s = (V_p/(1 − ε))^(1/3); returns
/// n, the spacing side/n and that lattice's porosity 1 − V_p/spacing³.
pub fn fitted_lattice(grains: &Grains, side: f64, porosity: f64) -> (usize, f64, f64) {
    let s = (grains.volume() / (1.0 - porosity)).cbrt();
    let n = (side / s).round().max(1.0) as usize;
    let spacing = side / n as f64;
    (n, spacing, 1.0 - grains.volume() / spacing.powi(3))
}

/// The seed's `addGridDEMparticles`: a simple cubic lattice in [min, max] whose spacing gives
/// the porosity ε, s = (V_p/(1 − ε))^(1/3) (one grain per cubic cell of side s).
pub fn add_grid_dem_particles(
    grains: &Grains,
    min: DVec3,
    max: DVec3,
    porosity: f64,
) -> Vec<DemParticle> {
    let spacing = (grains.volume() / (1.0 - porosity)).cbrt();
    add_grid_dem_particles_spaced(grains, min, max, spacing)
}

/// Why random placement failed: the region cannot hold that many grains without overlaps.
#[derive(Clone, Debug, PartialEq)]
pub struct TooDense {
    /// Grains asked for.
    pub wanted: usize,
    /// Grains placed before giving up.
    pub placed: usize,
}

impl std::fmt::Display for TooDense {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "only {} of {} grains fit without overlaps (random sequential placement jams near \
             a solid fraction of 0.38); ask for a larger porosity or a larger region",
            self.placed, self.wanted
        )
    }
}

/// Random sequential placement of `n` grains with centres drawn by `point(key)`, rejecting any
/// that overlaps one already placed (found through a hash grid of cells of side 2R).
fn place_randomly(
    grains: &Grains,
    n: usize,
    point: impl Fn(u64) -> DVec3,
) -> Result<Vec<DemParticle>, TooDense> {
    let side = 2.0 * grains.radius;
    let cell = |r: DVec3| (r / side).floor().as_ivec3();
    let mut grid: HashMap<glam::IVec3, Vec<usize>> = HashMap::new();
    let mut out: Vec<DemParticle> = Vec::with_capacity(n);
    let attempts = 1000 * n as u64 + 1000;
    let first = grains.first_tag.wrapping_mul(0x9E37_79B9);
    let mut tried = 0;
    while out.len() < n {
        if tried >= attempts {
            return Err(TooDense {
                wanted: n,
                placed: out.len(),
            });
        }
        let r = point(first.wrapping_add(tried));
        tried += 1;
        let c = cell(r);
        let clear = (-1..=1).all(|dz| {
            (-1..=1).all(|dy| {
                (-1..=1).all(|dx| {
                    grid.get(&(c + glam::IVec3::new(dx, dy, dz)))
                        .is_none_or(|list| list.iter().all(|&k| (out[k].r - r).length() >= side))
                })
            })
        });
        if clear {
            grid.entry(c).or_default().push(out.len());
            out.push(grains.make(out.len(), r));
        }
    }
    Ok(out)
}

/// The seed's `addRandomDEMparticles`: grains at random, without overlaps, with their centres in
/// the box [min + R, max − R] (so they lie inside [min, max]), as many as give the porosity ε of
/// the box: n = round((1 − ε) V_box / V_p).
pub fn add_random_dem_particles(
    grains: &Grains,
    min: DVec3,
    max: DVec3,
    porosity: f64,
) -> Result<Vec<DemParticle>, TooDense> {
    let size = max - min;
    let n = ((1.0 - porosity) * size.x * size.y * size.z / grains.volume()).round() as usize;
    let inner = size - DVec3::splat(2.0 * grains.radius);
    place_randomly(grains, n, |key| {
        let u = |axis: u64| 0.5 * (1.0 + unit_deviate(key.wrapping_mul(3).wrapping_add(axis)));
        min + DVec3::splat(grains.radius) + inner * DVec3::new(u(0), u(1), u(2))
    })
}

/// The seed's `addRandomDEMparticlesCyl`: `n` grains at random, without overlaps, inside the
/// vertical (z) cylinder of the given radius and height whose base centre is `origin`.
pub fn add_random_dem_particles_cyl(
    grains: &Grains,
    origin: DVec3,
    radius: f64,
    height: f64,
    n: usize,
) -> Result<Vec<DemParticle>, TooDense> {
    let (rr, hh) = (radius - grains.radius, height - 2.0 * grains.radius);
    place_randomly(grains, n, |key| {
        let u = |axis: u64| 0.5 * (1.0 + unit_deviate(key.wrapping_mul(3).wrapping_add(axis)));
        // uniform in the disc: radius ∝ √u
        let (s, phi) = (rr * u(0).sqrt(), 2.0 * std::f64::consts::PI * u(1));
        origin + DVec3::new(s * phi.cos(), s * phi.sin(), grains.radius + hh * u(2))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: Grains = Grains {
        radius: 0.5e-3,
        density: 2500.0,
        first_tag: 10,
    };

    fn no_overlaps(ps: &[DemParticle]) {
        for (i, a) in ps.iter().enumerate() {
            for b in &ps[i + 1..] {
                assert!(
                    (a.r - b.r).length() >= a.radius + b.radius,
                    "{} {}",
                    a.tag,
                    b.tag
                );
            }
        }
    }

    #[test]
    fn grid_spacing_gives_the_porosity() {
        let ps = add_grid_dem_particles(&G, DVec3::ZERO, DVec3::splat(0.01), 0.8);
        let s = (G.volume() / 0.2f64).cbrt();
        let n = (0.01 / s).floor() as usize;
        assert_eq!(ps.len(), n * n * n);
        // the lattice's own porosity: one grain per cell of side s
        let eps = 1.0 - ps.len() as f64 * G.volume() / (n as f64 * s).powi(3);
        assert!((eps - 0.8).abs() < 1e-12, "{eps}");
        assert_eq!((ps[0].tag, ps[ps.len() - 1].tag), (10, 9 + ps.len() as u64));
        no_overlaps(&ps);
    }

    #[test]
    fn random_grains_fill_the_porosity_without_overlaps_reproducibly() {
        let (min, max) = (DVec3::ZERO, DVec3::splat(0.006));
        let ps = add_random_dem_particles(&G, min, max, 0.8).unwrap();
        let n = (0.2 * 0.006f64.powi(3) / G.volume()).round() as usize;
        assert_eq!(ps.len(), n);
        no_overlaps(&ps);
        for p in &ps {
            assert!((0..3).all(|d| p.r[d] >= G.radius && p.r[d] <= 0.006 - G.radius));
        }
        assert_eq!(ps, add_random_dem_particles(&G, min, max, 0.8).unwrap());
        let err = add_random_dem_particles(&G, min, max, 0.3).unwrap_err();
        assert!(err.placed < err.wanted && err.to_string().contains("porosity"));
    }

    #[test]
    fn random_grains_stay_inside_the_cylinder() {
        let origin = DVec3::new(0.01, 0.01, 0.0);
        let ps = add_random_dem_particles_cyl(&G, origin, 0.004, 0.01, 150).unwrap();
        assert_eq!(ps.len(), 150);
        no_overlaps(&ps);
        for p in &ps {
            let d = p.r - origin;
            assert!(d.truncate().length() <= 0.004 - G.radius + 1e-15);
            assert!(d.z >= G.radius && d.z <= 0.01 - G.radius);
        }
    }
}
