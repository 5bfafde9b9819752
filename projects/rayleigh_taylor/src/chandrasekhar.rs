//! The growth rate of the Rayleigh–Taylor instability of a heavy fluid above a light one, both
//! viscous, without surface tension (Chandrasekhar 1961, "Hydrodynamic and hydromagnetic
//! stability", §94): the estimates of the repo's scripts for the grain layer (`coupling-and-dem.md`
//! §2.3), which treat the suspension as a fluid of the mixture's density and a Krieger–Dougherty
//! viscosity.

use sphdem_core::coupling::drag::Fluid;

/// The suspension of grains of density `rho_p` at porosity `eps` in `fluid` as one fluid: density
/// ερ_f + (1 − ε)ρ_p, viscosity μ (1 − (1 − ε)/0.63)^(−2.5·0.63) (Krieger & Dougherty 1959, with
/// the maximum packing fraction 0.63 and intrinsic viscosity 2.5).
pub fn suspension(fluid: &Fluid, eps: f64, rho_p: f64) -> Fluid {
    Fluid {
        density: eps * fluid.density + (1.0 - eps) * rho_p,
        viscosity: fluid.viscosity * (1.0 - (1.0 - eps) / 0.63).powf(-2.5 * 0.63),
    }
}

/// The inviscid growth rate √(A g k), A = (ρ_upper − ρ_lower)/(ρ_upper + ρ_lower).
pub fn inviscid_growth_rate(lower: &Fluid, upper: &Fluid, g: f64, k: f64) -> f64 {
    let atwood = (upper.density - lower.density) / (upper.density + lower.density);
    (atwood * g * k).sqrt()
}

/// The viscous growth rate n > 0 of wavenumber k: the root below √(Agk) of Chandrasekhar's
/// dispersion relation
///
/// −[(gk/n²)(α₁ − α₂) + 1](α₂q₁ + α₁q₂ − k) − 4kα₁α₂ + (4k²/n)(α₁ν₁ − α₂ν₂)[α₂q₁ − α₁q₂ + k(α₁ − α₂)]
/// + (4k³/n²)(α₁ν₁ − α₂ν₂)²(q₁ − k)(q₂ − k) = 0,
///
/// with 1 the lower fluid, 2 the upper, α_i = ρ_i/(ρ₁ + ρ₂) and q_i = √(k² + n/ν_i), found by
/// bisection (the left side is positive at small n and negative at √(Agk)); NaN if it does not
/// change sign there (a light fluid above: no growth).
pub fn viscous_growth_rate(lower: &Fluid, upper: &Fluid, g: f64, k: f64) -> f64 {
    let (nu1, nu2) = (
        lower.viscosity / lower.density,
        upper.viscosity / upper.density,
    );
    let total = lower.density + upper.density;
    let (a1, a2) = (lower.density / total, upper.density / total);
    let d = a1 * nu1 - a2 * nu2;
    let relation = |n: f64| {
        let (q1, q2) = ((k * k + n / nu1).sqrt(), (k * k + n / nu2).sqrt());
        -((g * k / (n * n)) * (a1 - a2) + 1.0) * (a2 * q1 + a1 * q2 - k) - 4.0 * k * a1 * a2
            + (4.0 * k * k / n) * d * (a2 * q1 - a1 * q2 + k * (a1 - a2))
            + (4.0 * k.powi(3) / (n * n)) * d * d * (q1 - k) * (q2 - k)
    };
    let (mut lo, mut hi) = (1e-9, inviscid_growth_rate(lower, upper, g, k));
    if !(relation(lo) > 0.0 && relation(hi) < 0.0) {
        return f64::NAN;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if relation(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}
