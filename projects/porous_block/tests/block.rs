//! The porous block: the fluid starts at rest at its superficial density (ρ̂/ε the hydrostatic
//! intrinsic density), the grains move as one rigid block once released, and the porosity
//! stays within [floor, 1].

use glam::DVec3;
use porous_block::{initial_fluid, Case};
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::particle::Particle;
use sphdem_io::restart::read_restart_all;

#[test]
fn the_fluid_starts_at_its_superficial_density_at_rest() {
    let case = Case::default();
    let column = case.column();
    let plain = sediment::initial_fluid(&column);
    let fluid = initial_fluid(&case).unwrap();
    let inside = fluid.iter().filter(|p| p.porosity < 0.85).count();
    assert!(inside > 100, "{inside} fluid particles inside the block");
    for (p, q) in fluid.iter().zip(&plain) {
        assert!((0.37..=1.0).contains(&p.porosity));
        // the intrinsic density is the hydrostatic one, the mass the superficial one's
        assert!((p.dens / p.porosity / q.dens - 1.0).abs() < 1e-14);
        assert!((p.mass / p.porosity / q.mass - 1.0).abs() < 1e-14);
    }
}

#[test]
fn the_block_moves_rigidly_and_the_porosity_stays_bounded() {
    let dir = std::env::temp_dir().join(format!("sphdem-block-{}", std::process::id()));
    // the paper's block at NX = 10
    let case = Case {
        maxtime: Some(porous_block::custom_constants::RELEASE_TIME + 0.002),
        outstep: 14,
        nx: 10,
        bottom: 3.6e-3,
        ..Default::default()
    };
    let s = porous_block::sink(&case, &dir).unwrap();
    assert!(
        s.samples.iter().all(|(_, v)| *v > 0.0),
        "it sinks from the release on"
    );
    let out = dir.join("out").to_string_lossy().into_owned();
    let grains = read_restart_all::<DVec3, DemParticle>(&format!("{out}Dem"), 14)
        .unwrap()
        .particles;
    assert_eq!(grains.len(), porous_block::grains(&case).len());
    let v = grains[0].v;
    assert!(v.z < -1e-3, "the block sinks: {v}");
    assert!(
        grains.iter().all(|g| g.v == v),
        "one velocity for the block"
    );
    let fluid = read_restart_all::<DVec3, Particle<DVec3>>(&out, 14)
        .unwrap()
        .particles;
    assert!(fluid.iter().all(|p| (0.37..=1.0).contains(&p.porosity)));
    assert!(fluid.iter().any(|p| p.porosity < 0.85));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The steady value is recovered from under an oscillation that a plain mean over 2.3 periods
/// misses.
#[test]
fn steady_value_sees_through_an_oscillation() {
    let samples: Vec<(f64, f64)> = (0..40)
        .map(|k| {
            let t = 2e-4 * k as f64;
            (
                t,
                3e-3 * (1.0 + 0.08 * (2.0 * std::f64::consts::PI * t / 3.3e-3 + 0.7).sin()),
            )
        })
        .collect();
    let mean = samples.iter().map(|s| s.1).sum::<f64>() / 40.0;
    assert!((mean / 3e-3 - 1.0).abs() > 3e-3, "mean {mean}");
    let fit = porous_block::steady_value(&samples);
    assert!((fit / 3e-3 - 1.0).abs() < 1e-4, "fit {fit}");
}

/// The homogeneous block (grains and fluid filling a periodic cube, the mixture's weight carried
/// by DENS_DROP) sinks through the fluid at the superficial slip of the Di Felice force balance
/// C_d Re² = (4/3) Ar ε^(1+χ), within 2 % at both ends of the range, ε = 0.6 and 0.95 (NX = 10).
#[test]
fn the_homogeneous_block_slips_at_the_table_speed() {
    for porosity in [0.6, 0.95] {
        let dir = std::env::temp_dir().join(format!(
            "sphdem-block-periodic-{porosity}-{}",
            std::process::id()
        ));
        let case = Case {
            porosity,
            periodic: true,
            nx: 10,
            maxtime: Some(0.01),
            outstep: 20,
            ..Default::default()
        };
        let s = porous_block::sink(&case, &dir).unwrap();
        let reference = porous_block::reference_velocity(&case, case.lattice().2);
        let error = s.terminal / reference - 1.0;
        println!(
            "ε = {porosity}: slip {:.5e} against {reference:.5e}: {error:+.4}",
            s.terminal
        );
        assert!(error.abs() < 0.02, "ε = {porosity}: {error:+.4}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// With LIQ_DEM_SEPARATE_DRAGS (the fluid's own drag from the solids' velocity, ε times its
/// pressure force) the homogeneous block reaches the same force balance: its slip within 2 % of
/// the table at ε = 0.8 (NX = 10).
#[test]
fn separate_drags_keep_the_homogeneous_balance() {
    let dir = std::env::temp_dir().join(format!("sphdem-block-separate-{}", std::process::id()));
    let case = Case {
        periodic: true,
        nx: 10,
        maxtime: Some(0.01),
        outstep: 20,
        ..Default::default()
    };
    let s = porous_block::sink_with::<
        porous_block::BlockSceneWith<sphdem_core::coupling::drag::DiFelice, true>,
    >(&case, &dir)
    .unwrap();
    let reference = porous_block::reference_velocity(&case, case.lattice().2);
    let error = s.terminal / reference - 1.0;
    println!(
        "separate drags: slip {:.5e} against {reference:.5e}: {error:+.4}",
        s.terminal
    );
    assert!(error.abs() < 0.02, "{error:+.4}");
    let _ = std::fs::remove_dir_all(&dir);
}
