//! Collision time and coefficient of restitution of the linear spring–dashpot.
//!
//! During a contact of the [`Linear`](crate::dem::contact::Linear) law the overlap obeys the
//! damped oscillator m* δ̈ + γ δ̇ + k δ = 0 with δ(0) = 0. The contact ends when δ returns to 0,
//! after half a damped period, and the rebound speed is the impact speed times the decay of the
//! envelope over that time (e.g. Luding 2008, Eur. J. Env. Civil Eng. 12, 785):
//!
//! t_c = π/ω, ω = √(k/m* − (γ/(2m*))²), e = exp(−γ t_c/(2m*)).
//!
//! Inverting, for a wanted (t_c, e): k = m*(π² + ln² e)/t_c², γ = −2 m* ln e/t_c.

use std::f64::consts::PI;

/// The collision time t_c = π/√(k/m* − (γ/(2m*))²) of a linear spring–dashpot (stiffness k,
/// damping γ) with reduced mass m*, or `None` if the contact is critically damped or overdamped
/// (k/m* ≤ (γ/(2m*))²: the overlap never returns to zero).
#[inline]
pub fn collision_time(k: f64, gamma: f64, m_eff: f64) -> Option<f64> {
    let decay = gamma / (2.0 * m_eff);
    let omega2 = k / m_eff - decay * decay;
    (omega2 > 0.0).then(|| PI / omega2.sqrt())
}

/// The coefficient of restitution e = exp(−γ t_c/(2m*)) of a linear spring–dashpot, with t_c from
/// [`collision_time`]; 0 if the contact is critically damped or overdamped (no rebound).
#[inline]
pub fn restitution(k: f64, gamma: f64, m_eff: f64) -> f64 {
    match collision_time(k, gamma, m_eff) {
        Some(tc) => (-gamma * tc / (2.0 * m_eff)).exp(),
        None => 0.0,
    }
}

/// The stiffness and damping (k, γ) that give collision time t_c and restitution e ∈ (0, 1] for
/// the reduced mass m*: k = m*(π² + ln² e)/t_c², γ = −2 m* ln e/t_c.
#[inline]
pub fn spring_dashpot(collision_time: f64, restitution: f64, m_eff: f64) -> (f64, f64) {
    let ln_e = restitution.ln();
    let k = m_eff * (PI * PI + ln_e * ln_e) / (collision_time * collision_time);
    let gamma = -2.0 * m_eff * ln_e / collision_time;
    (k, gamma)
}

/// The damping γ that gives restitution e ∈ (0, 1] for stiffness k and reduced mass m*:
/// γ = 2 √(m* k) |ln e|/√(π² + ln² e) (eliminating t_c from [`spring_dashpot`]).
#[inline]
pub fn gamma_for_restitution(k: f64, restitution: f64, m_eff: f64) -> f64 {
    let ln_e = restitution.ln();
    2.0 * (m_eff * k).sqrt() * ln_e.abs() / (PI * PI + ln_e * ln_e).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(x: f64, y: f64, rel: f64) -> bool {
        (x - y).abs() <= rel * y.abs()
    }

    #[test]
    fn hand_values() {
        // m* = 1e-3, t_c = 1e-3, e = 0.5: ln 0.5 = −0.693 147 2, ln² = 0.480 453 0,
        // π² = 9.869 604 4; k = 1e-3·(9.869 604 4 + 0.480 453 0)/1e-6 = 10 350.057 4 N/m;
        // γ = −2·1e-3·(−0.693 147 2)/1e-3 = 1.386 294 4 kg/s.
        let (k, gamma) = spring_dashpot(1e-3, 0.5, 1e-3);
        assert!(close(k, 10_350.057_415_007_56, 1e-14), "{k}");
        assert!(close(gamma, 1.386_294_361_119_890_6, 1e-14), "{gamma}");
        // undamped: k = 1, m* = 1 → t_c = π, e = 1
        assert_eq!(collision_time(1.0, 0.0, 1.0), Some(PI));
        assert_eq!(restitution(1.0, 0.0, 1.0), 1.0);
        // k = 4, γ = 2, m* = 1: ω = √(4 − 1) = √3, t_c = π/√3 = 1.813 799,
        // e = exp(−1·π/√3) = 0.163 033 5
        assert!(close(
            collision_time(4.0, 2.0, 1.0).unwrap(),
            1.813_799_364_234_217_8,
            1e-14
        ));
        assert!(close(
            restitution(4.0, 2.0, 1.0),
            0.163_033_534_821_580_5,
            1e-13
        ));
    }

    #[test]
    fn overdamped_has_no_collision_time() {
        // critical damping γ = 2√(k m*) = 2 for k = m* = 1, and beyond
        assert_eq!(collision_time(1.0, 2.0, 1.0), None);
        assert_eq!(collision_time(1.0, 3.0, 1.0), None);
        assert_eq!(restitution(1.0, 3.0, 1.0), 0.0);
    }

    #[test]
    fn round_trip() {
        let (tc, m) = (2.5e-4, 3e-5);
        for e in [0.1, 0.5, 0.9, 1.0] {
            let (k, gamma) = spring_dashpot(tc, e, m);
            let back_tc = collision_time(k, gamma, m).unwrap();
            let back_e = restitution(k, gamma, m);
            assert!(close(back_tc, tc, 1e-12), "e = {e}: {back_tc}");
            assert!(close(back_e, e, 1e-12), "e = {e}: {back_e}");
            let g = gamma_for_restitution(k, e, m);
            assert!(
                (g - gamma).abs() <= 1e-12 * gamma.max(f64::MIN_POSITIVE),
                "e = {e}: {g} against {gamma}"
            );
            assert!(close(restitution(k, g, m), e, 1e-12));
        }
    }
}
