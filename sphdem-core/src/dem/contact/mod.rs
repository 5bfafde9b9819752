//! The kinematics of one contact between two spheres a and b (or a sphere and a wall), and the
//! force laws that act on it.
//!
//! [`Contact`] holds what every law needs: the unit normal n from b to a, the overlap
//! δ = R_a + R_b − |r_a − r_b| and the normal and tangential parts of the relative velocity of the
//! contact point. A normal law ([`NormalLaw`]: [`Linear`], [`Hertz`], [`Lubrication`]) turns
//! (δ, v_n) into the magnitude F_n of the normal force F_n n on a; [`Coulomb`] adds the tangential
//! spring with Coulomb friction and [`RollingResistance`] the rolling torque.
//!
//! Pair symmetry: [`Contact::between`] is written so that computing the pair from b's side gives
//! bit-for-bit the negated n and v_t and the same δ and v_n; every law here is then exactly odd in
//! (n, v_t, spring), so the forces gathered on a and on b are exactly equal and opposite, whatever
//! order the pairs are visited in. (Across a periodic face each side sees the other's image,
//! whose position is shifted by the box length, so there the negation holds to round-off.)

mod hertz;
mod linear;
mod lubrication;
mod rolling;
mod tangential;

pub use hertz::Hertz;
pub use linear::Linear;
pub use lubrication::{Lubrication, ROUGHNESS_EPSILON};
pub use rolling::RollingResistance;
pub use tangential::Coulomb;

use glam::DVec3;

/// The geometry and relative velocity of one contact, seen from body a.
///
/// - `n`: unit normal from b (or the wall) to a, n = (r_a − r_b)/|r_a − r_b|;
/// - `overlap`: δ = R_a + R_b − |r_a − r_b|, positive in contact, negative across a gap;
/// - `vn`: v_n = v_c·n, the normal relative velocity of the contact point (negative when the
///   bodies approach), with v_c = (v_a − v_b) − (R_a ω_a + R_b ω_b) × n;
/// - `vt`: v_t = v_c − v_n n, its tangential part.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Contact {
    /// Unit normal from b (or the wall) to a.
    pub n: DVec3,
    /// Overlap δ (positive in contact, negative = a gap).
    pub overlap: f64,
    /// Normal relative velocity v_n = v_c·n of the contact point (negative when approaching).
    pub vn: f64,
    /// Tangential relative velocity v_t = v_c − v_n n of the contact point.
    pub vt: DVec3,
}

impl Contact {
    /// The contact of sphere a (radius R_a, velocity v_a, angular velocity ω_a) with sphere b,
    /// `dr` = r_a − r_b (non-zero):
    ///
    /// n = dr/|dr|, δ = R_a + R_b − |dr|, v_c = (v_a − v_b) − (R_a ω_a + R_b ω_b) × n,
    /// v_n = v_c·n, v_t = v_c − v_n n.
    ///
    /// v_c is the velocity of a's surface at the contact point, v_a + ω_a × (−R_a n), minus that
    /// of b's, v_b + ω_b × (R_b n) (the standard rigid-body contact kinematics, e.g. Luding 2008,
    /// "Introduction to discrete element methods", Eur. J. Env. Civil Eng. 12, 785).
    ///
    /// Swapping a and b (`dr` → −dr) gives bit-for-bit −n and −v_t and the same δ and v_n: the
    /// arithmetic only negates operands (IEEE x − y = −(y − x), x + y = y + x,
    /// s × (−n) = −(s × n)), and R_a ω_a + R_b ω_b is a two-term sum, which commutes exactly.
    #[inline]
    pub fn between(
        dr: DVec3,
        radius_a: f64,
        radius_b: f64,
        v_a: DVec3,
        v_b: DVec3,
        omega_a: DVec3,
        omega_b: DVec3,
    ) -> Contact {
        let dist = dr.length();
        let n = dr / dist;
        let overlap = radius_a + radius_b - dist;
        let spin = omega_a * radius_a + omega_b * radius_b;
        Self::from_contact_velocity(n, overlap, (v_a - v_b) - spin.cross(n))
    }

    /// The contact of a sphere (radius R, velocity v, angular velocity ω) with a wall, given the
    /// unit normal `n` from the wall to the sphere centre and the overlap δ (from
    /// [`Wall::touch`](crate::dem::wall::Wall::touch)):
    ///
    /// v_c = v − v_wall − R ω × n, v_n = v_c·n, v_t = v_c − v_n n.
    ///
    /// These are the formulas of [`Contact::between`] with b a body of infinite radius and mass
    /// that moves at v_wall and does not rotate.
    #[inline]
    pub fn with_wall(
        n: DVec3,
        overlap: f64,
        radius: f64,
        v: DVec3,
        omega: DVec3,
        v_wall: DVec3,
    ) -> Contact {
        Self::from_contact_velocity(n, overlap, (v - v_wall) - (omega * radius).cross(n))
    }

    /// Splits the contact-point velocity v_c into v_n = v_c·n and v_t = v_c − v_n n.
    #[inline]
    fn from_contact_velocity(n: DVec3, overlap: f64, vc: DVec3) -> Contact {
        let vn = vc.dot(n);
        Contact {
            n,
            overlap,
            vn,
            vt: vc - n * vn,
        }
    }
}

/// A normal contact law: the magnitude of the normal force from the overlap and the normal
/// velocity of the contact point.
pub trait NormalLaw: Copy + Send + Sync + 'static {
    /// F_n, the normal force on a along n (positive = repulsive), for the overlap δ (negative = a
    /// gap), the normal velocity v_n (negative when approaching), the reduced mass m* and the
    /// reduced radius R* (see [`reduced`]; against a wall m* = m and R* = R).
    fn force(&self, overlap: f64, vn: f64, m_eff: f64, r_eff: f64) -> f64;
    /// The centre distance below which the law acts on spheres of radii R_a and R_b: R_a + R_b
    /// for contact laws, more for laws that act across a gap.
    fn reach(&self, radius_a: f64, radius_b: f64) -> f64;
    /// The height of a sphere's centre over a wall surface below which the law acts on a sphere
    /// of `radius`: the radius for contact laws, more for laws that act across a gap (R* = R
    /// against a wall).
    #[inline]
    fn wall_reach(&self, radius: f64) -> f64 {
        radius
    }
    /// The stiffness k_t of the tangential (Cundall–Strack) spring, F_t = −k_t s, at overlap δ
    /// and reduced radius R* (see [`Coulomb::force`]).
    fn tangential_stiffness(&self, overlap: f64, r_eff: f64) -> f64;
}

/// The reduced value ab/(a + b) of two masses (m* = m_a m_b/(m_a + m_b)) or two radii
/// (R* = R_a R_b/(R_a + R_b)), the effective mass and radius of a two-body contact (e.g. Luding
/// 2008). It is exactly symmetric in a and b.
///
/// For a sphere against a wall (b of infinite mass and radius) the limit is m* = m and R* = R:
/// pass those directly, since ab/(a + b) with b = ∞ is NaN.
#[inline]
pub fn reduced(a: f64, b: f64) -> f64 {
    a * b / (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::unit_deviate;

    /// x and y are exact negations of each other (zeros of either sign count as equal).
    fn negated(x: f64, y: f64) -> bool {
        x.to_bits() == (-y).to_bits() || (x == 0.0 && y == 0.0)
    }

    fn negated_vec(x: DVec3, y: DVec3) -> bool {
        negated(x.x, y.x) && negated(x.y, y.y) && negated(x.z, y.z)
    }

    fn same(x: f64, y: f64) -> bool {
        x.to_bits() == y.to_bits()
    }

    fn vec(key: u64, scale: f64) -> DVec3 {
        DVec3::new(
            unit_deviate(3 * key),
            unit_deviate(3 * key + 1),
            unit_deviate(3 * key + 2),
        ) * scale
    }

    #[test]
    fn head_on_approach() {
        // a at (1.5, 0, 0) radius 1, b at the origin radius 1: |dr| = 1.5, n = (1, 0, 0),
        // δ = 1 + 1 − 1.5 = 0.5; v_a − v_b = (−2, 0, 0) − (1, 0, 0) = (−3, 0, 0), no spin:
        // v_n = −3 (approaching), v_t = 0.
        let c = Contact::between(
            DVec3::new(1.5, 0.0, 0.0),
            1.0,
            1.0,
            DVec3::new(-2.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::ZERO,
            DVec3::ZERO,
        );
        assert_eq!(c.n, DVec3::X);
        assert_eq!(c.overlap, 0.5);
        assert_eq!(c.vn, -3.0);
        assert_eq!(c.vt, DVec3::ZERO);
    }

    #[test]
    fn spin_gives_tangential_velocity() {
        // dr = (0, 0, 2) → n = (0, 0, 1), δ = 0.5 + 1.5 − 2 = 0. R_a ω_a + R_b ω_b
        // = 0.5 (0, 2, 0) + 1.5 (0, 4, 0) = (0, 7, 0); (0, 7, 0) × (0, 0, 1) = (7, 0, 0);
        // v_c = (v_a − v_b) − (7, 0, 0) = (1, 0, −1) − (7, 0, 0) = (−6, 0, −1):
        // v_n = −1, v_t = (−6, 0, 0).
        let c = Contact::between(
            DVec3::new(0.0, 0.0, 2.0),
            0.5,
            1.5,
            DVec3::new(1.0, 0.0, -1.0),
            DVec3::ZERO,
            DVec3::new(0.0, 2.0, 0.0),
            DVec3::new(0.0, 4.0, 0.0),
        );
        assert_eq!(c.n, DVec3::Z);
        assert_eq!(c.overlap, 0.0);
        assert_eq!(c.vn, -1.0);
        assert_eq!(c.vt, DVec3::new(-6.0, 0.0, 0.0));
    }

    #[test]
    fn gap_is_a_negative_overlap() {
        // |dr| = 5 (3-4-0 triangle), R_a + R_b = 3: δ = −2, n = (0.6, 0.8, 0).
        let c = Contact::between(
            DVec3::new(3.0, 4.0, 0.0),
            1.0,
            2.0,
            DVec3::ZERO,
            DVec3::ZERO,
            DVec3::ZERO,
            DVec3::ZERO,
        );
        assert_eq!(c.overlap, -2.0);
        assert!((c.n - DVec3::new(0.6, 0.8, 0.0)).length() < 1e-15);
    }

    #[test]
    fn pair_from_both_sides_is_exactly_negated() {
        let mut touching = 0;
        for i in 0..1000u64 {
            let k = 10 * i;
            let dr = vec(k, 1e-3);
            let (ra, rb) = (
                6e-4 + 1e-4 * unit_deviate(k + 100_000),
                3e-4 + 1e-4 * unit_deviate(k + 200_000),
            );
            let (va, vb) = (vec(k + 1, 0.3), vec(k + 2, 0.7));
            let (wa, wb) = (vec(k + 3, 50.0), vec(k + 4, 80.0));
            let ab = Contact::between(dr, ra, rb, va, vb, wa, wb);
            let ba = Contact::between(-dr, rb, ra, vb, va, wb, wa);
            assert!(negated_vec(ab.n, ba.n), "{i}: {ab:?} {ba:?}");
            assert!(negated_vec(ab.vt, ba.vt), "{i}: {ab:?} {ba:?}");
            assert!(same(ab.overlap, ba.overlap), "{i}: {ab:?} {ba:?}");
            assert!(same(ab.vn, ba.vn), "{i}: {ab:?} {ba:?}");
            // and through the laws: the forces on a and on b are exactly opposite
            let law = Hertz::from_material(1e7, 0.3, 0.6);
            let (m, r) = (reduced(1e-6, 2e-6), reduced(ra, rb));
            let (fa, fb) = (
                law.force(ab.overlap, ab.vn, m, r),
                law.force(ba.overlap, ba.vn, m, r),
            );
            assert!(same(fa, fb));
            assert!(negated_vec(ab.n * fa, ba.n * fb));
            touching += usize::from(fa != 0.0);
        }
        // the inputs exercise both touching pairs and gaps
        assert!((200..800).contains(&touching), "{touching}");
    }

    #[test]
    fn wall_contact() {
        // floor z = 0 (n = (0, 0, 1)), sphere radius 0.5 at height 0.4: δ = 0.1.
        // v − v_wall = (1, 0, −2) − (0.5, 0, 0) = (0.5, 0, −2); R ω = 0.5 (0, 4, 0) = (0, 2, 0),
        // (0, 2, 0) × (0, 0, 1) = (2, 0, 0); v_c = (0.5, 0, −2) − (2, 0, 0) = (−1.5, 0, −2):
        // v_n = −2, v_t = (−1.5, 0, 0) (a backspinning ball sliding backwards at its contact).
        let c = Contact::with_wall(
            DVec3::Z,
            0.1,
            0.5,
            DVec3::new(1.0, 0.0, -2.0),
            DVec3::new(0.0, 4.0, 0.0),
            DVec3::new(0.5, 0.0, 0.0),
        );
        assert_eq!(c.overlap, 0.1);
        assert_eq!(c.vn, -2.0);
        assert_eq!(c.vt, DVec3::new(-1.5, 0.0, 0.0));
    }

    #[test]
    fn wall_is_the_infinite_body_limit() {
        // A sphere on a huge sphere b at rest: the same v_n and v_t as on a wall, up to R_b ω_b = 0.
        let (r, v, w) = (0.5, DVec3::new(0.3, -0.2, -1.0), DVec3::new(1.0, 2.0, 3.0));
        let big = 1e12;
        let pair = Contact::between(
            DVec3::new(0.0, 0.0, big + 0.4),
            r,
            big,
            v,
            DVec3::ZERO,
            w,
            DVec3::ZERO,
        );
        let wall = Contact::with_wall(DVec3::Z, 0.1, r, v, w, DVec3::ZERO);
        assert!((pair.vn - wall.vn).abs() < 1e-12);
        assert!((pair.vt - wall.vt).length() < 1e-12);
    }

    #[test]
    fn reduced_values() {
        // 2·3/(2 + 3) = 1.2; equal values halve: 4·4/8 = 2.
        assert_eq!(reduced(2.0, 3.0), 1.2);
        assert_eq!(reduced(3.0, 2.0), 1.2);
        assert_eq!(reduced(4.0, 4.0), 2.0);
    }
}
