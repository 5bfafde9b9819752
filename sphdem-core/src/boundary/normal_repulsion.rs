//! The seed's boundary force ("Lennard-Jones-type" in its manual; original-behaviour.md §2.4):
//! each repulsive boundary particle k carries the unit normal n_k of its wall, pointing into the
//! fluid, and pushes a fluid particle a along that normal only. With r_ak = r_a − r_k split into
//! its normal part r⊥ = r_ak·n_k and its tangential offsets t_i = (r_ak·e_i)/(BFAC·PSEP) along
//! the wall's tangents e_i,
//!
//! f_ak = sgn(r⊥) n_k · A · R(|r⊥|/PSEP) · ψ(t) · 2m_k/(m_a + m_k),
//!
//! R(q) = (1/|r⊥|)·{2/3 for q ≤ 2/3; 2q − 3q²/2 for q ≤ 1; (2 − q)²/2 for q < 2; 0 beyond},
//! ψ(t) = Π_i ½(1 + cos πt_i) for every |t_i| ≤ 1 (zero otherwise),
//! A = 0.01c² − c·min(w, 0), w = sgn(r⊥)(v_a − v_k)·n_k,
//!
//! c the speed of sound: A holds the fluid off the wall, and a particle approaching it (w < 0) is
//! pushed harder, which damps the approach. Along a flat wall of particles BFAC·PSEP apart the
//! weights ψ of the particles sum to exactly one wherever the fluid particle is (the two
//! neighbours' shares are ½(1 + cos πt) and ½(1 − cos πt)), so the push does not depend on
//! where along the wall the fluid particle is: no bumps. The kernel's h plays no part. The mass factor is Monaghan & Kajtar's
//! (2009) 2m_k/(m_a + m_k), which the original writes with m_a (equal masses: the same).
//!
//! The tangents: in 2D e = (−n_y, n_x); in 3D e₁ is the coordinate axis least aligned with n
//! with its normal part removed and e₂ = n × e₁, so on a wall along the coordinate planes they
//! are the lattice's own directions. Concave corners (a box's) are two walls whose lines
//! overlap at the corner; the original's radial normal at convex corners is not implemented.

use crate::error::SimError;
use crate::particle::{Kind, Particle};
use crate::vector::Vector;

/// The seed's boundary force with per-particle wall normals, for boundary particles `bfac`·PSEP
/// apart along their walls.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct NormalRepulsion {
    /// BFAC: the boundary particles' spacing along a wall over PSEP.
    pub bfac: f64,
}

/// R(q)·|r⊥|: the force's profile across the wall at q = |r⊥|/PSEP, continuous at q = 2/3 and 1
/// and zero from q = 2.
#[inline(always)]
pub fn profile(q: f64) -> f64 {
    if q <= 2.0 / 3.0 {
        2.0 / 3.0
    } else if q <= 1.0 {
        2.0 * q - 1.5 * q * q
    } else if q < 2.0 {
        0.5 * (2.0 - q) * (2.0 - q)
    } else {
        0.0
    }
}

/// ½(1 + cos πt) for |t| ≤ 1, else 0: one boundary particle's share of the wall at tangential
/// offset t (in spacings); two neighbours' shares sum to one.
#[inline(always)]
fn share(t: f64) -> f64 {
    if t.abs() <= 1.0 {
        0.5 * (1.0 + (std::f64::consts::PI * t).cos())
    } else {
        0.0
    }
}

/// The tangential weight ψ of offset `r` from a boundary particle of unit normal `n`, for a
/// spacing `s` along the wall (see the module's notes for the tangents).
#[inline(always)]
pub fn tangential_weight<V: Vector>(r: V, n: V, s: f64) -> f64 {
    match V::NDIM {
        1 => 1.0,
        2 => share((n.get(0) * r.get(1) - n.get(1) * r.get(0)) / s),
        _ => {
            let [nx, ny, nz] = n.to_xyz();
            let axis = if nx.abs() <= ny.abs() && nx.abs() <= nz.abs() {
                0
            } else if ny.abs() <= nz.abs() {
                1
            } else {
                2
            };
            let mut e1 = V::ZERO;
            e1.set(axis, 1.0);
            let e1 = e1 - n * n.get(axis);
            let e1 = e1 / e1.norm();
            let [ax, ay, az] = e1.to_xyz();
            let e2 = V::from_slice(&[ny * az - nz * ay, nz * ax - nx * az, nx * ay - ny * ax]);
            share(r.dot(e1) / s) * share(r.dot(e2) / s)
        }
    }
}

impl NormalRepulsion {
    /// The acceleration f_ak on a fluid particle of mass `m_a` and velocity v_a from a boundary
    /// particle of mass `m_k`, velocity v_k and unit normal `normal`, at r_ak = r_a − r_k, with
    /// v_ak = v_a − v_k, for fluid spacing `psep` and speed of sound `c`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn accel<V: Vector>(
        &self,
        r_ak: V,
        v_ak: V,
        normal: V,
        m_a: f64,
        m_k: f64,
        psep: f64,
        c: f64,
    ) -> V {
        let across = r_ak.dot(normal);
        let distance = across.abs();
        let q = distance / psep;
        if q >= 2.0 || distance == 0.0 {
            return V::ZERO;
        }
        let psi = tangential_weight(r_ak, normal, self.bfac * psep);
        if psi == 0.0 {
            return V::ZERO;
        }
        let side = across.signum();
        let w = side * v_ak.dot(normal);
        let a = 0.01 * c * c - c * w.min(0.0);
        normal * (side * a * profile(q) / distance * psi * 2.0 * m_k / (m_a + m_k))
    }

    /// The farthest a boundary particle reaches: 2 PSEP across the wall and BFAC·PSEP along each
    /// of its NDIM − 1 tangents. The fluid's neighbour lists (support·h) must reach that far.
    pub fn reach(&self, ndim: usize, psep: f64) -> f64 {
        psep * (4.0 + (ndim as f64 - 1.0) * self.bfac * self.bfac).sqrt()
    }

    /// Check that every boundary particle has a unit wall normal (the force pushes along it; a
    /// zero normal, as in walls made without one or a restart from before normals were stored,
    /// would push nothing); the error names the particle and the fix.
    pub fn check_normals<V: Vector>(&self, particles: &[Particle<V>]) -> Result<(), SimError> {
        match particles
            .iter()
            .find(|p| p.iam == Kind::Boundary && (p.normal.norm() - 1.0).abs() > 1e-6)
        {
            None => Ok(()),
            Some(p) => Err(SimError::Config(format!(
                "boundary particle {} has no unit wall normal (|n| = {:.3e}), along which the \
                 seed's boundary force pushes: make the walls with boundary_box, boundary_line or \
                 boundary_particles (which set it), or re-run setup if the restart predates normals",
                p.tag,
                p.normal.norm()
            ))),
        }
    }

    /// Check that every fluid particle's kernel support `support`·h reaches as far as the force
    /// ([`NormalRepulsion::reach`]), so that its neighbour lists hold every boundary particle
    /// that pushes it; the error names the particle, the values and the fix.
    pub fn check_reach<V: Vector>(
        &self,
        particles: &[Particle<V>],
        psep: f64,
        support: f64,
    ) -> Result<(), SimError> {
        let reach = self.reach(V::NDIM, psep);
        match particles
            .iter()
            .find(|p| p.iam == Kind::Sph && support * p.h < reach)
        {
            None => Ok(()),
            Some(p) => Err(SimError::Config(format!(
                "the seed's boundary force reaches {reach:.4e} (2 PSEP across a wall, BFAC = {} \
                 PSEP along it) but fluid particle {} sees only {:.4e} (support·h): raise HFAC \
                 to at least {:.3} or lower BFAC",
                self.bfac,
                p.tag,
                support * p.h,
                reach / (support * psep)
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec2, DVec3};

    const DP: f64 = 0.01;
    const C: f64 = 10.0;

    #[test]
    fn the_profile_is_continuous_and_the_pair_term_by_hand() {
        for q in [2.0 / 3.0, 1.0, 2.0] {
            let (lo, hi) = (profile(q - 1e-12), profile(q + 1e-12));
            assert!((lo - hi).abs() < 1e-10, "R jumps at q = {q}: {lo} {hi}");
        }
        let rep = NormalRepulsion { bfac: 1.0 };
        // 0.8 spacings above a floor particle, a quarter spacing along it, moving down at 0.5
        let f = rep.accel(
            DVec2::new(0.25 * DP, 0.8 * DP),
            DVec2::new(0.0, -0.5),
            DVec2::Y,
            1.0,
            1.0,
            DP,
            C,
        );
        let psi = 0.5 * (1.0 + (0.25 * std::f64::consts::PI).cos());
        let a = 0.01 * C * C + C * 0.5;
        let expected = a * (1.6 - 1.5 * 0.64) / (0.8 * DP) * psi;
        assert!(f.x == 0.0 && (f.y / expected - 1.0).abs() < 1e-14, "{f}");
        // from below the same line the push is downward, and receding adds nothing
        let g = rep.accel(
            DVec2::new(0.25 * DP, -0.8 * DP),
            DVec2::new(0.0, -0.5),
            DVec2::Y,
            1.0,
            1.0,
            DP,
            C,
        );
        let quiet = 0.01 * C * C * (1.6 - 1.5 * 0.64) / (0.8 * DP) * psi;
        assert!((g.y / -quiet - 1.0).abs() < 1e-14, "{g}");
    }

    /// The push on a particle at `at` from the boundary particles `walls` (position, normal),
    /// at rest, equal masses.
    fn push<V: Vector>(at: V, walls: &[(V, V)], bfac: f64) -> V {
        let rep = NormalRepulsion { bfac };
        walls
            .iter()
            .map(|&(k, n)| rep.accel(at - k, V::ZERO, n, 1.0, 1.0, DP, C))
            .fold(V::ZERO, |a, b| a + b)
    }

    #[test]
    fn along_a_flat_wall_the_push_is_the_same_everywhere() {
        for bfac in [1.0, 0.5] {
            let s = bfac * DP;
            let floor: Vec<_> = (-50..=50)
                .map(|i| (DVec2::new(i as f64 * s, 0.0), DVec2::Y))
                .collect();
            for height in [0.5, 0.9, 1.5] {
                let exact = 0.01 * C * C * profile(height) / (height * DP);
                for j in 0..=20 {
                    let at = DVec2::new(j as f64 / 20.0 * s, height * DP);
                    let f = push(at, &floor, bfac);
                    assert!(
                        f.x == 0.0 && (f.y / exact - 1.0).abs() < 1e-13,
                        "BFAC {bfac}, {height} PSEP up, {j}/20 along: {f} against {exact}"
                    );
                }
            }
        }
        // in 3D, over a floor lattice along x and y
        let floor: Vec<_> = (-10..=10)
            .flat_map(|i| (-10..=10).map(move |j| (i, j)))
            .map(|(i, j)| (DVec3::new(i as f64 * DP, j as f64 * DP, 0.0), DVec3::Z))
            .collect();
        let exact = 0.01 * C * C * profile(0.9) / (0.9 * DP);
        for (u, v) in [(0.0, 0.0), (0.3, 0.1), (0.5, 0.5), (0.77, 0.21)] {
            let f = push(DVec3::new(u * DP, v * DP, 0.9 * DP), &floor, 1.0);
            assert!(
                f.x == 0.0 && f.y == 0.0 && (f.z / exact - 1.0).abs() < 1e-13,
                "{f} against {exact}"
            );
        }
    }

    #[test]
    fn in_a_concave_corner_each_wall_pushes_along_its_own_normal() {
        // an L: the floor y = 0 (x ≥ 0) and the side x = 0 (y ≥ 0), both lines holding the
        // corner point, so each wall's weights sum to one up to the corner
        let mut corner: Vec<_> = (0..=60)
            .map(|i| (DVec2::new(i as f64 * DP, 0.0), DVec2::Y))
            .collect();
        corner.extend((0..=60).map(|i| (DVec2::new(0.0, i as f64 * DP), DVec2::X)));
        let one = |h: f64| 0.01 * C * C * profile(h) / (h * DP);
        for (x, y) in [(0.3, 0.7), (0.5, 0.5), (1.2, 0.8), (0.9, 1.7), (3.0, 0.6)] {
            let f = push(DVec2::new(x * DP, y * DP), &corner, 1.0);
            let expected = DVec2::new(one(x), one(y));
            assert!(
                (f - expected).length() < 1e-12 * expected.length(),
                "at ({x}, {y}) PSEP: {f} against {expected}"
            );
        }
    }

    #[test]
    fn the_reach_covers_the_support_of_the_force() {
        let rep = NormalRepulsion { bfac: 1.0 };
        assert!((rep.reach(2, DP) - 5.0f64.sqrt() * DP).abs() < 1e-15);
        assert!((rep.reach(3, DP) - 6.0f64.sqrt() * DP).abs() < 1e-15);
        // just inside it, the corner of the patch, the force is zero (ψ = 0 at |t| = 1)
        let edge = DVec2::new(DP, 1.999 * DP);
        assert!(
            rep.accel(edge, DVec2::ZERO, DVec2::Y, 1.0, 1.0, DP, C)
                .length()
                < 1e-9
        );
    }
}
