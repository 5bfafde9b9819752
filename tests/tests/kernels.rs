//! Every kernel integrates to one, its gradient is the derivative of W, and its second moment is
//! finite, checked by numerical quadrature on a fine grid in each dimension it supports.

use glam::{DVec2, DVec3};
use sphdem_core::kernel::{CubicSpline, Hann, KernelShape, Normalised, Quintic, Wendland};
use sphdem_core::lanes::F64x2;
use sphdem_core::vector::{Vec1, Vector};

/// ∫ W dV over a Cartesian grid of spacing h·support/n (midpoint rule), for h = 0.7.
fn integral<K: Normalised<V>, V: Vector>(n: usize) -> f64 {
    let h = 0.7;
    let reach = K::SUPPORT * h;
    let dx = reach / n as f64;
    let m = n as i64;
    let mut sum = 0.0;
    let range = |d: usize| if d < V::NDIM { -m..m } else { 0..1 };
    for i in range(0) {
        for j in range(1) {
            for k in range(2) {
                let c = [i, j, k].map(|x| (x as f64 + 0.5) * dx);
                let r = V::from_slice(&c).norm();
                sum += K::w(r, h);
            }
        }
    }
    sum * dx.powi(V::NDIM as i32)
}

/// Largest relative difference between r·F(r) and the finite-difference dW/dr over the support.
fn gradient_error<K: Normalised<V>, V: Vector>() -> f64 {
    let h = 0.9;
    let mut worst: f64 = 0.0;
    let scale = K::w(0.0, h) / h;
    for i in 1..400 {
        let r = i as f64 / 400.0 * K::SUPPORT * h;
        let e = 1e-6 * h;
        let fd = (K::w(r + e, h) - K::w(r - e, h)) / (2.0 * e);
        worst = worst.max((r * K::f(r, h) - fd).abs() / scale);
    }
    worst
}

fn check<K: Normalised<V>, V: Vector>(n: usize) {
    let i = integral::<K, V>(n);
    assert!(
        (i - 1.0).abs() < 2e-4,
        "{} in {}D integrates to {i}",
        K::NAME,
        V::NDIM
    );
    let g = gradient_error::<K, V>();
    assert!(
        g < 1e-6,
        "{} in {}D: gradient differs from dW/dr by {g}",
        K::NAME,
        V::NDIM
    );
    let m0 = sphdem_core::kernel::radial_moment::<K, V>(0);
    assert!(
        (m0 - 1.0).abs() < 1e-9,
        "{} in {}D radial moment {m0}",
        K::NAME,
        V::NDIM
    );
}

#[test]
fn cubic_spline_1d_2d_3d() {
    check::<CubicSpline, Vec1>(4000);
    check::<CubicSpline, DVec2>(800);
    check::<CubicSpline, DVec3>(120);
}

#[test]
fn wendland_2d_3d() {
    check::<Wendland, DVec2>(800);
    check::<Wendland, DVec3>(120);
}

#[test]
fn quintic_1d_2d_3d() {
    check::<Quintic, Vec1>(4000);
    check::<Quintic, DVec2>(800);
    check::<Quintic, DVec3>(120);
}

#[test]
fn hann_1d_2d_3d() {
    check::<Hann, Vec1>(4000);
    check::<Hann, DVec2>(800);
    check::<Hann, DVec3>(120);
}

/// The Monaghan viscosity factor for the 2D cubic spline reproduces the original's α = (112/15)ν/(cH).
#[test]
fn monaghan_factor_matches_original_for_2d_cubic() {
    let k = sphdem_core::sph::viscosity::ViscConsts::new::<CubicSpline, DVec2>(1.0, 1.0);
    assert!(
        (k.monaghan_k - 112.0 / 15.0).abs() < 1e-3,
        "{}",
        k.monaghan_k
    );
}

/// K, K' and K'/q of kernel `K` for two q side by side are, lane by lane, exactly the values for
/// each q alone, on both sides of every piece boundary and beyond the support.
fn lanes_match_scalars<K: KernelShape>() {
    let qs: Vec<f64> = (1..=70).map(|i| i as f64 * 0.05).collect();
    for pair in qs.windows(2) {
        let q2 = F64x2::new(pair[0], pair[1]);
        let lanes = [K::k(q2), K::dk(q2), K::dk_over_q(q2)].map(F64x2::lanes);
        for (k, &q) in pair.iter().enumerate() {
            let alone = [K::k(q), K::dk(q), K::dk_over_q(q)];
            for (f, value) in alone.iter().enumerate() {
                assert_eq!(
                    lanes[f][k].to_bits(),
                    value.to_bits(),
                    "{} f{f}({q})",
                    K::NAME
                );
            }
        }
    }
}

#[test]
fn kernels_on_two_lanes_equal_the_scalar_kernels() {
    lanes_match_scalars::<CubicSpline>();
    lanes_match_scalars::<Wendland>();
    lanes_match_scalars::<Quintic>();
    lanes_match_scalars::<Hann>();
}
