//! Lubrication between two spheres in a viscous fluid, regularised by a surface roughness, with a
//! linear spring once the roughness is in contact.
//!
//! At leading order the squeeze-film force between two spheres at a small gap g is
//! F = −6π μ R*² v_n/g (Reynolds lubrication; e.g. Kim & Karrila 1991, "Microhydrodynamics",
//! chapter 9). Here the gap is offset by the roughness ε_r R* (so the force stays finite at
//! contact) and the value at g = R* is subtracted (so the force vanishes continuously where the
//! law stops acting):
//!
//! F = −6π μ R*² [1/(g + ε_r R*) − 1/((1 + ε_r) R*)] v_n for 0 < g < R*, 0 for g ≥ R*;
//!
//! in contact (δ = −g ≥ 0) a spring plus the g → 0 limit of the damping,
//! F = k δ − Γ v_n, Γ = 6π μ R*/(ε_r (1 + ε_r)).
//!
//! The force is repulsive on approach (v_n < 0) and attractive on separation, and continuous both
//! at contact and at g = R*. The original code had the opposite sign (it pulled approaching
//! spheres together) and a jump at contact; both are fixed here.

use super::{reduced, NormalLaw};
use std::f64::consts::PI;

/// The default roughness ε_r of [`Lubrication`]: the gap offset in units of R*.
pub const ROUGHNESS_EPSILON: f64 = 0.01;

/// Lubrication force with roughness regularisation. With R* the reduced radius and the gap
/// g = −δ:
///
/// - δ ≥ 0: F_n = k δ − Γ v_n, Γ = 6π μ R*/(ε_r (1 + ε_r));
/// - 0 < g < R*: F_n = −6π μ R*² [1/(g + ε_r R*) − 1/((1 + ε_r) R*)] v_n;
/// - g ≥ R*: F_n = 0.
///
/// It acts up to the centre distance R_a + R_b + R*. Against a wall use R* = R.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Lubrication {
    /// Dynamic viscosity μ of the fluid (Pa s).
    pub mu: f64,
    /// Roughness ε_r, the gap offset in units of R* (default [`ROUGHNESS_EPSILON`]).
    pub roughness: f64,
    /// Stiffness k of the contact spring (N/m).
    pub k: f64,
}

impl Lubrication {
    /// The law for viscosity μ and contact stiffness k, with the default roughness
    /// ε_r = [`ROUGHNESS_EPSILON`].
    pub fn new(mu: f64, k: f64) -> Lubrication {
        Lubrication {
            mu,
            roughness: ROUGHNESS_EPSILON,
            k,
        }
    }
}

impl NormalLaw for Lubrication {
    /// k δ − Γ v_n in contact; −6π μ R*² [1/(g + ε_r R*) − 1/((1 + ε_r) R*)] v_n across a gap
    /// g < R*; 0 beyond.
    #[inline]
    fn force(&self, overlap: f64, vn: f64, _m_eff: f64, r_eff: f64) -> f64 {
        let eps = self.roughness;
        if overlap >= 0.0 {
            let gamma = 6.0 * PI * self.mu * r_eff / (eps * (1.0 + eps));
            self.k * overlap - gamma * vn
        } else {
            let gap = -overlap;
            if gap < r_eff {
                let film = 1.0 / (gap + eps * r_eff) - 1.0 / ((1.0 + eps) * r_eff);
                -6.0 * PI * self.mu * r_eff * r_eff * film * vn
            } else {
                0.0
            }
        }
    }

    /// R_a + R_b + R*, R* = R_a R_b/(R_a + R_b).
    #[inline]
    fn reach(&self, radius_a: f64, radius_b: f64) -> f64 {
        radius_a + radius_b + reduced(radius_a, radius_b)
    }

    /// 2R: the film acts across gaps up to R* = R.
    #[inline]
    fn wall_reach(&self, radius: f64) -> f64 {
        2.0 * radius
    }

    /// 2/7 k.
    #[inline]
    fn tangential_stiffness(&self, _overlap: f64, _r_eff: f64) -> f64 {
        2.0 / 7.0 * self.k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // water, R_a = R_b = 2 mm (R* = 1 mm), k = 1000 N/m
    const LAW: Lubrication = Lubrication {
        mu: 1e-3,
        roughness: ROUGHNESS_EPSILON,
        k: 1e3,
    };
    const R: f64 = 1e-3;

    fn close(x: f64, y: f64, rel: f64) -> bool {
        (x - y).abs() <= rel * y.abs()
    }

    #[test]
    fn hand_values() {
        // gap g = 1e-4 = 0.1 R*, v_n = −0.1: 1/(1e-4 + 1e-5) − 1/(1.01e-3)
        // = 9090.909 − 990.099 = 8100.810; 6π μ R*² = 1.884 956e-8;
        // F = 1.884 956e-8 · 8100.810 · 0.1 = 1.526 967e-5.
        assert!(close(
            LAW.force(-1e-4, -0.1, 1.0, R),
            1.526_966_726_317_271e-5,
            1e-12
        ));
        // contact δ = 1e-5: Γ = 6π·1e-3·1e-3/(0.01·1.01) = 1.866 293e-3;
        // F = 1e3·1e-5 + 1.866 293e-4 = 1.018 663e-2.
        assert!(close(
            LAW.force(1e-5, -0.1, 1.0, R),
            1.018_662_926_654_988_9e-2,
            1e-12
        ));
        // beyond g = R*: nothing
        assert_eq!(LAW.force(-1.5 * R, -0.1, 1.0, R), 0.0);
        // reach: 2e-3 + 2e-3 + 1e-3; k_t = 2/7 k
        assert!(close(LAW.reach(2e-3, 2e-3), 5e-3, 1e-15));
        assert_eq!(LAW.tangential_stiffness(0.0, R), 2.0 / 7.0 * 1e3);
    }

    #[test]
    fn repulsive_on_approach_attractive_on_separation() {
        for g in [0.0, 1e-6, 1e-5, 1e-4, 5e-4, 0.99e-3] {
            assert!(LAW.force(-g, -0.1, 1.0, R) > 0.0, "g = {g}");
            assert!(LAW.force(-g, 0.1, 1.0, R) < 0.0, "g = {g}");
        }
        // and stronger the closer the spheres are
        assert!(LAW.force(-1e-5, -0.1, 1.0, R) > LAW.force(-1e-4, -0.1, 1.0, R));
    }

    #[test]
    fn continuous_at_contact() {
        // either side of g = 0 by 1e-15 R*: within 1e-9 relative
        let (d, vn) = (1e-15 * R, -0.1);
        let inside = LAW.force(d, vn, 1.0, R);
        let outside = LAW.force(-d, vn, 1.0, R);
        assert!(close(outside, inside, 1e-9), "{outside} against {inside}");
        // the gap formula at g = 0 is Γ
        let gamma = 6.0 * PI * LAW.mu * R / (LAW.roughness * (1.0 + LAW.roughness));
        assert!(close(outside, -gamma * vn, 1e-9));
    }

    #[test]
    fn continuous_at_the_cutoff() {
        // either side of g = R*: both within 1e-9 of the force scale Γ |v_n| at contact
        let vn = -0.1;
        let scale = LAW.force(0.0, vn, 1.0, R);
        let below = LAW.force(-R * (1.0 - 1e-12), vn, 1.0, R);
        let above = LAW.force(-R * (1.0 + 1e-12), vn, 1.0, R);
        assert_eq!(above, 0.0);
        assert!(
            below >= 0.0 && below <= 1e-9 * scale,
            "{below} against {scale}"
        );
    }
}
