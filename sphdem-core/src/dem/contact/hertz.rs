//! The Hertz–Mindlin normal law with the damping of LIGGGHTS' `hertz` model.
//!
//! Elastic Hertz force (4/3) Y* √(R* δ) δ, a dashpot whose coefficient grows with the contact
//! stiffness S_n = 2 Y* √(R* δ) (Tsuji, Tanaka & Ishida 1992, Powder Technol. 71, 239), with the
//! coefficient chosen from the restitution e as in LIGGGHTS (β = ln e/√(ln² e + π²), the linear
//! spring–dashpot relation applied to the Hertz stiffness; documented in the LIGGGHTS
//! `gran model hertz` manual page), and the Mindlin tangential stiffness k_t = 8 G* √(R* δ).
//!
//! The restitution this damping produces is close to, not exactly, the e given; the force is not
//! clamped to be repulsive at the end of a contact.

use super::NormalLaw;

/// Hertz–Mindlin contact for two bodies of one material:
///
/// S_n = 2 Y* √(R* δ), F_n = (4/3) Y* √(R* δ) δ − γ_n v_n, γ_n = −2 √(5/6) β √(S_n m*) ≥ 0,
/// for δ > 0, zero for δ ≤ 0; k_t = 8 G* √(R* δ).
///
/// Against a wall (a body of infinite radius and mass) use R* = R and m* = m of the sphere.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Hertz {
    /// Effective Young's modulus Y* (Pa): 1/Y* = (1 − ν_a²)/E_a + (1 − ν_b²)/E_b.
    pub young_eff: f64,
    /// Effective shear modulus G* (Pa): 1/G* = 2(2 − ν_a)(1 + ν_a)/E_a + 2(2 − ν_b)(1 + ν_b)/E_b.
    pub shear_eff: f64,
    /// Damping parameter β = ln e/√(ln² e + π²) ∈ (−1, 0] (0 for e = 1).
    pub beta: f64,
}

impl Hertz {
    /// The law for two bodies of the same material, of Young's modulus E, Poisson ratio ν and
    /// coefficient of restitution e ∈ (0, 1]:
    ///
    /// Y* = E/(2(1 − ν²)), G* = E/(4(2 − ν)(1 + ν)), β = ln e/√(ln² e + π²)
    /// (the LIGGGHTS `hertz` model definitions with equal materials).
    ///
    /// # Panics
    /// If e is not in (0, 1] (e = 0 has no finite β).
    pub fn from_material(young: f64, poisson: f64, restitution: f64) -> Hertz {
        assert!(
            restitution > 0.0 && restitution <= 1.0,
            "Hertz: the coefficient of restitution must be in (0, 1], got {restitution}"
        );
        let ln_e = restitution.ln();
        Hertz {
            young_eff: young / (2.0 * (1.0 - poisson * poisson)),
            shear_eff: young / (4.0 * (2.0 - poisson) * (1.0 + poisson)),
            beta: ln_e / (ln_e * ln_e + std::f64::consts::PI * std::f64::consts::PI).sqrt(),
        }
    }

    /// The approximate duration of an elastic Hertz collision at impact speed v:
    /// t_c ≈ 2.87 (m*²/(R* Y*² v))^(1/5) (Hertz's theory, e.g. Johnson 1985, "Contact
    /// mechanics", chapter 11; damping ignored).
    pub fn collision_time(&self, m_eff: f64, r_eff: f64, v_impact: f64) -> f64 {
        2.87 * (m_eff * m_eff / (r_eff * self.young_eff * self.young_eff * v_impact)).powf(0.2)
    }
}

impl NormalLaw for Hertz {
    /// F_n = (4/3) Y* √(R* δ) δ − γ_n v_n, γ_n = −2 √(5/6) β √(2 Y* √(R* δ) m*), for δ > 0.
    #[inline]
    fn force(&self, overlap: f64, vn: f64, m_eff: f64, r_eff: f64) -> f64 {
        if overlap > 0.0 {
            let root = (r_eff * overlap).sqrt();
            let stiffness = 2.0 * self.young_eff * root;
            let gamma = -2.0 * (5.0f64 / 6.0).sqrt() * self.beta * (stiffness * m_eff).sqrt();
            4.0 / 3.0 * self.young_eff * root * overlap - gamma * vn
        } else {
            0.0
        }
    }

    /// R_a + R_b.
    #[inline]
    fn reach(&self, radius_a: f64, radius_b: f64) -> f64 {
        radius_a + radius_b
    }

    /// k_t = 8 G* √(R* δ) for δ > 0, else 0.
    #[inline]
    fn tangential_stiffness(&self, overlap: f64, r_eff: f64) -> f64 {
        if overlap > 0.0 {
            8.0 * self.shear_eff * (r_eff * overlap).sqrt()
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(x: f64, y: f64, rel: f64) -> bool {
        (x - y).abs() <= rel * y.abs()
    }

    #[test]
    fn moduli_and_beta() {
        // E = 9e6, ν = 0.5: Y* = 9e6/(2·0.75) = 6e6, G* = 9e6/(4·1.5·1.5) = 1e6.
        // e = exp(−π): β = −π/√(π² + π²) = −1/√2.
        let h = Hertz::from_material(9e6, 0.5, (-std::f64::consts::PI).exp());
        assert!(close(h.young_eff, 6e6, 1e-15));
        assert!(close(h.shear_eff, 1e6, 1e-15));
        assert!(close(h.beta, -std::f64::consts::FRAC_1_SQRT_2, 1e-15));
        // e = 1: no damping
        assert_eq!(Hertz::from_material(9e6, 0.5, 1.0).beta, 0.0);
    }

    #[test]
    fn hand_values() {
        // Y* = 6e6, G* = 1e6, β = −1/√2; R* = 1e-3, δ = 1e-5 → √(R* δ) = 1e-4;
        // S_n = 2·6e6·1e-4 = 1200; elastic (4/3)·6e6·1e-4·1e-5 = 8e-3;
        // m* = 1e-6: γ_n = 2 √(5/6) (1/√2) √(1200·1e-6) = √(5/3) √(1.2e-3) = √(2e-3)
        // = 0.044 721 36; v_n = −0.1: F_n = 8e-3 + 4.472 136e-3 = 0.012 472 136.
        // k_t = 8·1e6·1e-4 = 800.
        let h = Hertz::from_material(9e6, 0.5, (-std::f64::consts::PI).exp());
        assert!(close(h.force(1e-5, 0.0, 1e-6, 1e-3), 8e-3, 1e-14));
        assert!(close(
            h.force(1e-5, -0.1, 1e-6, 1e-3),
            0.012_472_135_954_999_58,
            1e-14
        ));
        assert!(close(h.tangential_stiffness(1e-5, 1e-3), 800.0, 1e-14));
        // out of contact
        assert_eq!(h.force(0.0, -0.1, 1e-6, 1e-3), 0.0);
        assert_eq!(h.force(-1e-5, -0.1, 1e-6, 1e-3), 0.0);
        assert_eq!(h.tangential_stiffness(-1e-5, 1e-3), 0.0);
        assert_eq!(h.reach(1e-3, 2e-3), 3e-3);
    }

    #[test]
    fn damping_opposes_the_normal_motion() {
        let h = Hertz::from_material(1e7, 0.3, 0.5);
        let elastic = h.force(1e-5, 0.0, 1e-6, 1e-3);
        assert!(h.force(1e-5, -0.1, 1e-6, 1e-3) > elastic); // approaching: more repulsion
        assert!(h.force(1e-5, 0.1, 1e-6, 1e-3) < elastic); // separating: less
    }

    #[test]
    fn collision_time_hand_value() {
        // m* = 1e-6, R* = 1e-3, Y* = 6e6, v = 1: m*²/(R* Y*² v) = 1e-12/(1e-3·3.6e13)
        // = 2.7778e-23; its fifth root is 3.0813e-5, so t_c = 2.87·3.0813e-5 = 8.8434e-5.
        let h = Hertz::from_material(9e6, 0.5, 1.0);
        assert!(close(h.collision_time(1e-6, 1e-3, 1.0), 8.843_443e-5, 1e-6));
    }

    #[test]
    fn integrated_elastic_collision_lasts_the_hertz_time() {
        // m* δ̈ = −F_n(δ), δ(0) = 0, δ̇(0) = v, e = 1, until δ < 0; symplectic Euler. The
        // exact constant is 2.868 (2.9432 (15/16)^(2/5)), so 2.87 is within 0.1 %.
        let h = Hertz::from_material(9e6, 0.5, 1.0);
        let (m, r, v) = (1e-6, 1e-3, 1.0);
        let tc = h.collision_time(m, r, v);
        let dt = tc / 200_000.0;
        let (mut delta, mut rate, mut t) = (0.0f64, v, 0.0f64);
        loop {
            rate -= h.force(delta, -rate, m, r) / m * dt;
            delta += rate * dt;
            t += dt;
            if delta < 0.0 {
                break;
            }
        }
        assert!(close(t, tc, 2e-3), "{t} against {tc}");
        assert!(close(-rate, v, 1e-4), "{} against {v}", -rate);
    }
}
