//! The Tait equation of state (Monaghan 1994; Batchelor 1967), seed section 3.1.4.

/// The exponent γ of a run, so that x^γ is a few multiplications (`powi`) for an integer γ such
/// as the usual 7 instead of a general `powf` (exp and log).
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Exponent {
    /// An integer γ.
    Integer(i32),
    /// Any other γ.
    Real(f64),
}

impl Exponent {
    /// The exponent γ.
    pub fn new(gamma: f64) -> Self {
        if gamma.fract() == 0.0 && gamma.abs() <= 64.0 {
            Exponent::Integer(gamma as i32)
        } else {
            Exponent::Real(gamma)
        }
    }

    /// x^γ.
    #[inline(always)]
    pub fn pow(self, x: f64) -> f64 {
        match self {
            Exponent::Integer(n) => x.powi(n),
            Exponent::Real(g) => x.powf(g),
        }
    }
}

/// P = B[(ρ/ρ0)^γ − 1] with B = PRB, ρ0 = REFD, γ = GAMMA.
///
/// The original hard-coded γ = 7 (original-behaviour.md section 7, item 11); here GAMMA is honoured.
#[inline(always)]
pub fn tait_pressure(dens: f64, prb: f64, refd: f64, gamma: Exponent) -> f64 {
    prb * (gamma.pow(dens / refd) - 1.0)
}

/// The density of pressure P by the Tait equation, its inverse: ρ = ρ0 (1 + P/B)^(1/γ).
pub fn tait_density(pressure: f64, prb: f64, refd: f64, gamma: f64) -> f64 {
    refd * (1.0 + pressure / prb).powf(1.0 / gamma)
}

/// Sound speed of the Tait equation, c² = dP/dρ = γB/ρ0 (ρ/ρ0)^{γ−1}.
pub fn tait_sound_speed(dens: f64, prb: f64, refd: f64, gamma: f64) -> f64 {
    (gamma * prb / refd * (dens / refd).powf(gamma - 1.0)).sqrt()
}

/// The B that gives sound speed c at the rest density DENS: B = ρ0 c² (ρ0/DENS)^{γ−1}/γ
/// (the seed's `PRB = pow(REFD/DENS,6)*pow(SPSOUND,2)*REFD/7.0` for γ = 7).
pub fn prb_for_sound_speed(spsound: f64, refd: f64, dens: f64, gamma: f64) -> f64 {
    (refd / dens).powf(gamma - 1.0) * spsound * spsound * refd / gamma
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sound_speed_matches_prb() {
        for gamma in [1.4, 7.0] {
            let b = prb_for_sound_speed(10.0, 1000.0, 1000.0, gamma);
            assert!((tait_sound_speed(1000.0, b, 1000.0, gamma) - 10.0).abs() < 1e-12);
            assert_eq!(tait_pressure(1000.0, b, 1000.0, Exponent::new(gamma)), 0.0);
        }
    }

    #[test]
    fn integer_exponents_multiply_and_agree_with_powf() {
        assert_eq!(Exponent::new(7.0), Exponent::Integer(7));
        assert_eq!(Exponent::new(1.4), Exponent::Real(1.4));
        for x in [0.9, 0.999, 1.0, 1.003, 1.1] {
            let (fast, general) = (Exponent::new(7.0).pow(x), x.powf(7.0));
            assert!(
                (fast - general).abs() <= 4.0 * f64::EPSILON * general,
                "{x}^7"
            );
        }
    }
}
