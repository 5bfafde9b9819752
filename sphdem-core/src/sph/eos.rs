//! The Tait equation of state (Monaghan 1994; Batchelor 1967), seed section 3.1.4.

/// P = B[(ρ/ρ0)^γ − 1] with B = PRB, ρ0 = REFD, γ = GAMMA.
///
/// The original hard-coded γ = 7 (original-behaviour.md section 7, item 11); here GAMMA is honoured.
#[inline(always)]
pub fn tait_pressure(dens: f64, prb: f64, refd: f64, gamma: f64) -> f64 {
    prb * ((dens / refd).powf(gamma) - 1.0)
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
            assert_eq!(tait_pressure(1000.0, b, 1000.0, gamma), 0.0);
        }
    }
}
