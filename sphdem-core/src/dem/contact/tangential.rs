//! The Cundall–Strack tangential spring with Coulomb friction.
//!
//! Each contact carries a spring s, the tangential displacement accumulated since the contact
//! began (its storage, and its reset to zero when the contact ends, belong to the caller). Every
//! step the spring is turned into the current tangent plane, stretched by v_t dt, and gives the
//! force −k_t s − γ_t v_t, capped at μ F_n; when the cap acts (sliding) the spring is shortened to
//! the length that gives exactly the capped force (Cundall & Strack 1979, Géotechnique 29, 47;
//! the rotation and slip rules as in Luding 2008, Eur. J. Env. Civil Eng. 12, 785).

use glam::DVec3;

/// Coulomb friction on a tangential spring–dashpot.
///
/// 1. s ← s − (s·n) n, rescaled to the old |s| (not if the new length is 0);
/// 2. s ← s + v_t dt;
/// 3. F_t = −k_t s − γ_t v_t;
/// 4. if |F_t| > μ max(F_n, 0): F_t ← μ max(F_n, 0) F_t/|F_t| and s ← −(F_t + γ_t v_t)/k_t.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Coulomb {
    /// Coulomb friction coefficient μ.
    pub mu: f64,
    /// Tangential dashpot coefficient γ_t (kg/s).
    pub gamma_t: f64,
}

impl Coulomb {
    /// The tangential force on a, updating the contact's spring s in place (steps 1–4 of
    /// [`Coulomb`]): n is the contact normal, v_t the tangential velocity of the contact point,
    /// k_t the spring stiffness ([`NormalLaw::tangential_stiffness`](super::NormalLaw)) and F_n
    /// the normal force magnitude.
    ///
    /// Seen from b (n, v_t and s negated) the result and the new spring are exactly negated.
    /// If k_t = 0 the spring is set to zero on slip (it has no length that gives the force).
    #[inline]
    pub fn force(
        &self,
        spring: &mut DVec3,
        n: DVec3,
        vt: DVec3,
        dt: f64,
        kt: f64,
        fn_mag: f64,
    ) -> DVec3 {
        // 1. into the current tangent plane, keeping the length
        let old = spring.length();
        let mut s = *spring - n * spring.dot(n);
        let new = s.length();
        if new > 0.0 {
            s *= old / new;
        }
        // 2. stretch
        s += vt * dt;
        // 3. spring and dashpot
        let mut f = -(s * kt) - vt * self.gamma_t;
        // 4. Coulomb cap
        let cap = self.mu * fn_mag.max(0.0);
        let len = f.length();
        if len > cap {
            f *= cap / len;
            s = if kt > 0.0 {
                -(f + vt * self.gamma_t) / kt
            } else {
                DVec3::ZERO
            };
        }
        *spring = s;
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::unit_deviate;

    fn negated(x: DVec3, y: DVec3) -> bool {
        let one = |a: f64, b: f64| a.to_bits() == (-b).to_bits() || (a == 0.0 && b == 0.0);
        one(x.x, y.x) && one(x.y, y.y) && one(x.z, y.z)
    }

    #[test]
    fn sticking_is_the_bare_spring() {
        // fresh spring, no dashpot, far from the cap: s = v_t dt, F_t = −k_t v_t dt exactly.
        // v_t = (0.1, −0.2, 0), dt = 1e-4, k_t = 500: F_t = (−5e-3, 1e-2, 0), well under
        // μ F_n = 0.5·1 = 0.5.
        let law = Coulomb {
            mu: 0.5,
            gamma_t: 0.0,
        };
        let (vt, dt, kt) = (DVec3::new(0.1, -0.2, 0.0), 1e-4, 500.0);
        let mut s = DVec3::ZERO;
        let f = law.force(&mut s, DVec3::Z, vt, dt, kt, 1.0);
        assert_eq!(f, -(vt * dt) * kt);
        assert_eq!(s, vt * dt);
        // a second step stretches further: s = 2 v_t dt
        let f = law.force(&mut s, DVec3::Z, vt, dt, kt, 1.0);
        assert_eq!(s, vt * dt + vt * dt);
        assert_eq!(f, -(s * kt));
    }

    #[test]
    fn dashpot_adds_to_the_spring() {
        // s = 0 → v_t dt = (1e-4, 0, 0); F_t = −1000·(1e-4, 0, 0) − 2·(1, 0, 0) = (−2.1, 0, 0),
        // under μ F_n = 1·10.
        let law = Coulomb {
            mu: 1.0,
            gamma_t: 2.0,
        };
        let mut s = DVec3::ZERO;
        let f = law.force(&mut s, DVec3::Z, DVec3::X, 1e-4, 1000.0, 10.0);
        assert!((f - DVec3::new(-2.1, 0.0, 0.0)).length() < 1e-15);
    }

    #[test]
    fn sliding_is_capped_and_resets_the_spring() {
        // v_t = (1, 0, 0), dt = 1e-2, k_t = 1000, γ_t = 0.5: trial F_t = −1000·(0.01, 0, 0)
        // − 0.5·(1, 0, 0) = (−10.5, 0, 0); μ F_n = 0.4·5 = 2 → F_t = (−2, 0, 0) and
        // s = −((−2, 0, 0) + (0.5, 0, 0))/1000 = (1.5e-3, 0, 0).
        let law = Coulomb {
            mu: 0.4,
            gamma_t: 0.5,
        };
        let mut s = DVec3::ZERO;
        let f = law.force(&mut s, DVec3::Z, DVec3::X, 1e-2, 1000.0, 5.0);
        assert!((f - DVec3::new(-2.0, 0.0, 0.0)).length() < 1e-15);
        assert!((f.length() - 2.0).abs() < 1e-15);
        assert!((s - DVec3::new(1.5e-3, 0.0, 0.0)).length() < 1e-18);
        // the reset spring reproduces the capped force: −k_t s − γ_t v_t = F_t
        assert!((-(s * 1000.0) - DVec3::X * 0.5 - f).length() < 1e-14);
    }

    #[test]
    fn no_normal_force_no_friction() {
        let law = Coulomb {
            mu: 0.4,
            gamma_t: 0.0,
        };
        let mut s = DVec3::new(1e-3, 0.0, 0.0);
        for fn_mag in [0.0, -3.0] {
            let f = law.force(&mut s, DVec3::Z, DVec3::X, 1e-3, 1000.0, fn_mag);
            assert_eq!(f.length(), 0.0);
            assert_eq!(s.length(), 0.0);
        }
    }

    #[test]
    fn rotation_keeps_the_length() {
        // spring (3e-3, 0, 4e-3) (length 5e-3) and a normal turned to (0, 0, 1): the projection
        // (3e-3, 0, 0) is rescaled to (5e-3, 0, 0); no motion, F_t = −k_t s = (−5, 0, 0).
        let law = Coulomb {
            mu: 10.0,
            gamma_t: 0.0,
        };
        let mut s = DVec3::new(3e-3, 0.0, 4e-3);
        let f = law.force(&mut s, DVec3::Z, DVec3::ZERO, 1e-3, 1000.0, 1.0);
        assert!((s - DVec3::new(5e-3, 0.0, 0.0)).length() < 1e-18);
        assert!((f - DVec3::new(-5.0, 0.0, 0.0)).length() < 1e-14);
        // a spring along the new normal has no tangential part: it becomes zero
        let mut s = DVec3::new(0.0, 0.0, 2e-3);
        law.force(&mut s, DVec3::Z, DVec3::ZERO, 1e-3, 1000.0, 1.0);
        assert_eq!(s, DVec3::ZERO);
        // an oblique normal: s ⟂ n afterwards, |s| unchanged
        let n = DVec3::new(1.0, 2.0, 2.0) / 3.0;
        let mut s = DVec3::new(1e-3, -2e-3, 0.5e-3);
        let before = s.length();
        law.force(&mut s, n, DVec3::ZERO, 1e-3, 1000.0, 1.0);
        assert!(s.dot(n).abs() < 1e-18);
        assert!((s.length() - before).abs() < 1e-18);
    }

    #[test]
    fn seen_from_b_is_exactly_negated() {
        let v = |k: u64, scale: f64| {
            DVec3::new(
                unit_deviate(3 * k),
                unit_deviate(3 * k + 1),
                unit_deviate(3 * k + 2),
            ) * scale
        };
        let law = Coulomb {
            mu: 0.3,
            gamma_t: 0.02,
        };
        for i in 0..1000u64 {
            let k = 4 * i;
            let n = v(k, 1.0).normalize();
            let vt = v(k + 1, 0.5).reject_from_normalized(n);
            let mut sa = v(k + 2, 1e-4);
            let mut sb = -sa;
            // F_n from −1 to 3 so that both sticking and sliding (and no friction) occur
            let fn_mag = 1.0 + 2.0 * unit_deviate(k + 3);
            for _ in 0..3 {
                let fa = law.force(&mut sa, n, vt, 1e-4, 2000.0, fn_mag);
                let fb = law.force(&mut sb, -n, -vt, 1e-4, 2000.0, fn_mag);
                assert!(negated(fa, fb), "{i}: {fa} {fb}");
                assert!(negated(sa, sb), "{i}: {sa} {sb}");
            }
        }
    }
}
