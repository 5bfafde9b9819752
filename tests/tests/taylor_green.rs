//! Taylor–Green vortex at CI resolution: max|v| follows the analytic decay e^{−8π²νt}.

use taylor_green::{decay, Case};

/// nx = 40, Re = 100, t = 2 (max|v| falls to 21 % of its start): the error bound is the README's
/// 2 %, which the default scheme (Wendland, HFAC 2, Monaghan viscosity, particle shifting) meets
/// with a measured error of about 0.4 %.
#[test]
fn max_velocity_decays_as_analytic_solution() {
    let case = Case {
        nx: 40,
        ..Default::default()
    };
    let d = decay(&case, 10).unwrap();
    for i in 1..d.time.len() {
        let e = d.max_v_error(i);
        assert!(
            e.abs() < 0.02,
            "t = {:.3}: max|v| error {:.4}",
            d.time[i],
            e
        );
    }
    // the kinetic energy, a smoother measure, within 5 %
    let e = d.energy_error(d.time.len() - 1);
    assert!(e.abs() < 0.05, "kinetic energy error {e:.4}");
    assert!((d.time.last().unwrap() - 2.0).abs() < 0.01);
}

/// The vortex extruded along z in the unit cube (`decay_3d`, nx = 12: 1 728 particles, 6 per
/// vortex side), to t = 1: the 3D sums follow the exact decay of max|v| to within the coarse
/// resolution's error (measured 8.9 %, bound 12 %), and the 2D run of the same lattice to within
/// a quarter of it (measured 2.3 %, bound 4 %): the flow does not vary along z; only the
/// kernel's reach across the layers differs.
#[test]
fn extruded_vortex_decays_in_3d_as_in_2d() {
    let case = Case {
        nx: 12,
        maxtime: 1.0,
        ..Default::default()
    };
    let d3 = taylor_green::decay_3d(&case, 5).unwrap();
    let d2 = decay(&case, 5).unwrap();
    assert_eq!(d3.particles, 12 * 12 * 12);
    let exact = (1..d3.time.len()).map(|i| d3.max_v_error(i).abs());
    let worst = exact.fold(0.0, f64::max);
    let apart = (1..d3.time.len())
        .map(|i| (d3.max_v[i] / d2.max_v[i] - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(worst < 0.12, "3D: max|v| error {worst:.4} (measured 0.089)");
    assert!(apart < 0.04, "3D against 2D: {apart:.4} (measured 0.023)");
}
