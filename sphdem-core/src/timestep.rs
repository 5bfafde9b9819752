//! Timestep limits of the original (original-behaviour.md section 2.6).

/// CFL limit: dt ≤ CFL·h̄/v_sig (CFL = 0.6 in the original), here with the smallest h̄ and the
/// largest v_sig of a particle's pairs (at least as strict as the per-pair minimum).
#[inline(always)]
pub fn cfl(cfl_factor: f64, hbar: f64, vsig: f64) -> f64 {
    if vsig > 0.0 {
        cfl_factor * hbar / vsig
    } else {
        f64::INFINITY
    }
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
