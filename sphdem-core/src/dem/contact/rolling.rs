//! Rolling resistance by a constant directional torque (Ai, Chen, Rotter & Ooi 2011,
//! "Assessment of rolling resistance models in discrete element simulations", Powder Technol.
//! 206, 269: model A).
//!
//! The torque has the constant magnitude μ_r R* F_n and opposes the relative rotation. Being
//! constant, it does not bring a rotation exactly to rest: once ω_rel is smaller than the change
//! the torque makes in one step, the torque flips sign from step to step.

use glam::DVec3;

/// Constant directional rolling torque on a: M_r = −μ_r R* max(F_n, 0) ω_rel/|ω_rel|,
/// ω_rel = ω_a − ω_b, and M_r = 0 when ω_rel = 0 (Ai et al. 2011, model A). The torque on b is
/// −M_r.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct RollingResistance {
    /// Rolling friction coefficient μ_r (dimensionless; the lever arm is μ_r R*).
    pub mu_r: f64,
}

impl RollingResistance {
    /// M_r = −μ_r R* max(F_n, 0) ω_rel/|ω_rel| with ω_rel = ω_a − ω_b (zero if |ω_rel| = 0), for
    /// the reduced radius R* (R against a wall, with ω_b = 0) and the normal force F_n.
    #[inline]
    pub fn torque(&self, omega_a: DVec3, omega_b: DVec3, r_eff: f64, fn_mag: f64) -> DVec3 {
        let rel = omega_a - omega_b;
        let len = rel.length();
        if len > 0.0 {
            rel * (-self.mu_r * r_eff * fn_mag.max(0.0) / len)
        } else {
            DVec3::ZERO
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LAW: RollingResistance = RollingResistance { mu_r: 0.1 };

    #[test]
    fn hand_value() {
        // ω_rel = (3, 0, 4) − (0, 0, 0), |ω_rel| = 5, R* = 1e-3, F_n = 2:
        // |M_r| = 0.1·1e-3·2 = 2e-4, along −(0.6, 0, 0.8): M_r = (−1.2e-4, 0, −1.6e-4).
        let m = LAW.torque(DVec3::new(3.0, 0.0, 4.0), DVec3::ZERO, 1e-3, 2.0);
        assert!((m - DVec3::new(-1.2e-4, 0.0, -1.6e-4)).length() < 1e-19);
    }

    #[test]
    fn opposes_the_relative_rotation_with_constant_magnitude() {
        let (wa, wb) = (DVec3::new(1.0, -2.0, 0.5), DVec3::new(-0.3, 0.4, 2.0));
        for scale in [1e-6, 1.0, 1e6] {
            let m = LAW.torque(wa * scale, wb * scale, 2e-3, 3.0);
            // anti-parallel to ω_rel
            let rel = (wa - wb) * scale;
            assert!((m.normalize() + rel.normalize()).length() < 1e-15);
            // magnitude μ_r R* F_n = 0.1·2e-3·3 = 6e-4 whatever |ω_rel|
            assert!((m.length() - 6e-4).abs() < 1e-18);
        }
        // from b's side: exactly the opposite torque
        assert_eq!(
            LAW.torque(wb, wa, 2e-3, 3.0),
            -LAW.torque(wa, wb, 2e-3, 3.0)
        );
    }

    #[test]
    fn zero_at_rest_and_without_load() {
        let w = DVec3::new(1.0, 2.0, 3.0);
        assert_eq!(LAW.torque(w, w, 1e-3, 2.0), DVec3::ZERO);
        assert_eq!(LAW.torque(DVec3::ZERO, DVec3::ZERO, 1e-3, 2.0), DVec3::ZERO);
        assert_eq!(LAW.torque(w, DVec3::ZERO, 1e-3, 0.0).length(), 0.0);
        assert_eq!(LAW.torque(w, DVec3::ZERO, 1e-3, -5.0).length(), 0.0);
    }
}
