//! Timestep limits of the original (original-behaviour.md section 2.6).

/// CFL limit of one pair: dt ≤ CFL·h̄/v_sig (CFL = 0.6 in the original).
#[inline(always)]
pub fn cfl(cfl_factor: f64, hbar: f64, vsig: f64) -> f64 {
    cfl_factor * hbar / vsig
}

/// Viscous diffusion limit: dt ≤ factor·h²/ν (factor 0.06 for Monaghan, 0.125 otherwise).
#[inline(always)]
pub fn viscous(factor: f64, h: f64, nu: f64) -> f64 {
    if nu > 0.0 {
        factor * h * h / nu
    } else {
        f64::INFINITY
    }
}

/// Acceleration limit: dt ≤ 0.25·√(h/|f|).
#[inline(always)]
pub fn acceleration(h: f64, f: f64) -> f64 {
    if f > 0.0 {
        0.25 * (h / f).sqrt()
    } else {
        f64::INFINITY
    }
}
