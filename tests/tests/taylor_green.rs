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
