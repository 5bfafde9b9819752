//! The linear spring–dashpot normal law (the seed's `LINEAR`): F = (k δ + γ dδ/dt) n.
//!
//! With dδ/dt = −v_n, F_n = k δ − γ v_n in contact and zero outside. The force is not clamped to
//! be repulsive at the end of a contact (where the dashpot can make it briefly attractive), so the
//! motion during contact is exactly the damped harmonic oscillator
//! m* δ̈ + γ δ̇ + k δ = 0 and the collision time and restitution of
//! [`crate::dem::restitution`] hold exactly.

use super::NormalLaw;
use crate::dem::restitution::spring_dashpot;

/// Linear spring–dashpot: F_n = k δ − γ v_n for δ > 0, 0 for δ ≤ 0 (Cundall & Strack 1979,
/// "A discrete numerical model for granular assemblies", Géotechnique 29, 47), with a constant
/// tangential stiffness k_t.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Linear {
    /// Normal spring stiffness k (N/m).
    pub k: f64,
    /// Normal dashpot coefficient γ (kg/s).
    pub gamma: f64,
    /// Tangential spring stiffness k_t (N/m). A common choice is k_t = 2/7 k: a solid sphere
    /// (I = 2/5 m R²) responds to a tangential force at its surface with the effective mass
    /// 1/(1/m + R²/I) = 2/7 m, so k_t = 2/7 k gives the tangential oscillation the frequency of
    /// the normal one.
    pub kt: f64,
}

impl Linear {
    /// The law with collision time t_c and restitution e for the reduced mass m* (from
    /// [`spring_dashpot`]: k = m*(π² + ln² e)/t_c², γ = −2 m* ln e/t_c), and k_t = 2/7 k.
    pub fn from_collision(collision_time: f64, restitution: f64, m_eff: f64) -> Linear {
        let (k, gamma) = spring_dashpot(collision_time, restitution, m_eff);
        Linear {
            k,
            gamma,
            kt: 2.0 / 7.0 * k,
        }
    }
}

impl NormalLaw for Linear {
    /// F_n = k δ − γ v_n for δ > 0, else 0.
    #[inline]
    fn force(&self, overlap: f64, vn: f64, _m_eff: f64, _r_eff: f64) -> f64 {
        if overlap > 0.0 {
            self.k * overlap - self.gamma * vn
        } else {
            0.0
        }
    }

    /// R_a + R_b.
    #[inline]
    fn reach(&self, radius_a: f64, radius_b: f64) -> f64 {
        radius_a + radius_b
    }

    /// The constant k_t.
    #[inline]
    fn tangential_stiffness(&self, _overlap: f64, _r_eff: f64) -> f64 {
        self.kt
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::restitution::{collision_time, restitution};

    const LAW: Linear = Linear {
        k: 1000.0,
        gamma: 0.5,
        kt: 2000.0 / 7.0,
    };

    #[test]
    fn hand_values() {
        // δ = 1e-3, v_n = −0.2 (approaching): F = 1000·1e-3 − 0.5·(−0.2) = 1 + 0.1 = 1.1
        assert!((LAW.force(1e-3, -0.2, 1.0, 1.0) - 1.1).abs() < 1e-15);
        // separating fast at small overlap: F = 1000·1e-4 − 0.5·0.4 = 0.1 − 0.2 = −0.1 (not
        // clamped)
        assert!((LAW.force(1e-4, 0.4, 1.0, 1.0) + 0.1).abs() < 1e-15);
        // out of contact: nothing, whatever v_n
        assert_eq!(LAW.force(0.0, -1.0, 1.0, 1.0), 0.0);
        assert_eq!(LAW.force(-1e-3, -1.0, 1.0, 1.0), 0.0);
        assert_eq!(LAW.reach(1.0, 2.0), 3.0);
        assert_eq!(LAW.tangential_stiffness(1e-3, 1.0), 2000.0 / 7.0);
    }

    #[test]
    fn from_collision_matches_restitution() {
        // m* = 1e-3, t_c = 1e-3, e = 0.5: k = 1e-3 (π² + ln² 0.5)/1e-6 = 10 350.057…,
        // γ = −2·1e-3·ln 0.5/1e-3 = 1.386 294…, k_t = 2/7 k = 2 957.159…
        let law = Linear::from_collision(1e-3, 0.5, 1e-3);
        assert!((law.k - 10_350.057_415_007_56).abs() < 1e-8);
        assert!((law.gamma - 1.386_294_361_119_89).abs() < 1e-12);
        assert!((law.kt - 2.0 / 7.0 * law.k).abs() < 1e-9);
    }

    #[test]
    fn integrated_collision_has_the_predicted_restitution_and_duration() {
        // m* δ̈ = −F_n(δ, v_n = −δ̇), δ(0) = 0, δ̇(0) = v0, until δ < 0 again; symplectic Euler
        // with t_c/200 000 steps. The outgoing speed is e v0 and the duration t_c.
        let m = 2e-3;
        let law = Linear {
            k: 5000.0,
            gamma: 0.8,
            kt: 0.0,
        };
        let tc = collision_time(law.k, law.gamma, m).unwrap();
        let e = restitution(law.k, law.gamma, m);
        let dt = tc / 200_000.0;
        let (mut delta, mut rate, mut t) = (0.0f64, 1.0f64, 0.0f64);
        loop {
            let f = law.force(delta, -rate, m, 1.0);
            rate -= f / m * dt;
            delta += rate * dt;
            t += dt;
            if delta < 0.0 {
                break;
            }
        }
        assert!((-rate - e).abs() < 1e-4, "{} against {e}", -rate);
        assert!((t - tc).abs() < 1e-4 * tc, "{t} against {tc}");
    }
}
