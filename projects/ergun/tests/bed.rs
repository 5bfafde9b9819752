//! The fixed bed against Ergun's equation (`cargo test -p ergun`): water driven through the
//! periodic bed of ε = 0.8 by the pressure drop of Re = 0.1.

#[cfg(not(feature = "DI_FELICE"))]
use ergun::ergun_gradient;
use ergun::{driving_gradient, flow, setup, Case, Drag};
use sphdem_mpi::driver::{DriverError, SetupArgs};

/// The superficial velocity reaches the target that the imposed pressure drop was set for, and
/// the pressure gradient in the fluid is the bed's balance with this build's drag law at that
/// velocity, each within 1 %; with the default Ergun drag that balance is Ergun's equation (and
/// Darcy's law within 1.5 % at Re = 0.1).
#[test]
fn the_bed_obeys_its_balance() {
    let dir = std::env::temp_dir().join(format!("ergun_test_{}", std::process::id()));
    let case = Case::default();
    let run = flow(&case, &dir).expect("the bed runs");
    let model = driving_gradient(&Drag::default(), case.eps(), run.velocity);
    let velocity = run.velocity / case.target_velocity() - 1.0;
    let gradient = run.gradient / model - 1.0;
    println!("velocity {velocity:+.4e}, balance {gradient:+.4e}");
    assert!(
        velocity.abs() < 0.01,
        "superficial velocity off by {velocity:+.4}"
    );
    assert!(
        gradient.abs() < 0.01,
        "pressure gradient off the balance by {gradient:+.4}"
    );
    #[cfg(not(feature = "DI_FELICE"))]
    {
        let (ergun, darcy) = ergun_gradient(case.eps(), run.velocity);
        assert!((run.gradient / ergun - 1.0).abs() < 0.01);
        assert!((run.gradient / darcy - 1.0).abs() < 0.015);
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A Reynolds number, porosity or resolution the case cannot use is refused in one line naming
/// the value.
#[test]
fn bad_cases_are_refused() {
    let dir = std::env::temp_dir().join(format!("ergun_bad_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let args = SetupArgs {
        name: dir.join("bed").to_string_lossy().into_owned(),
        force: true,
    };
    for (case, needle) in [
        (
            Case {
                re: -1.0,
                ..Case::default()
            },
            "--re -1",
        ),
        (
            Case {
                porosity: 0.3,
                ..Case::default()
            },
            "--porosity 0.3",
        ),
        (
            Case {
                nx: 3,
                ..Case::default()
            },
            "--nx 3",
        ),
    ] {
        match setup(&args, &case) {
            Err(DriverError::Usage(m)) => {
                assert!(m.contains(needle) && !m.contains('\n'), "{m}")
            }
            other => panic!("{needle}: {:?}", other.err()),
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
