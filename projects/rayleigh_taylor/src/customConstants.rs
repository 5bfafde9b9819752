//! customConstants for the Rayleigh–Taylor-like instability of a grain layer (Robinson et al.
//! 2014, section 4.3; `coupling-and-dem.md` §2.3): free grains on a cubic lattice in the upper
//! half of the column of projects/sediment, their lower face shifted down by one mode in x and y.
//! `./setup NAME --porosity E --nx N --fluid F --maxtime T --outstep K` overrides the run-time
//! ones.

#![allow(dead_code)]

pub const POROSITY: f64 = 0.8; // the layer's nominal porosity ε (lattice spacing d (π/(6(1−ε)))^(1/3))
pub const LAYER_BOTTOM: f64 = 3.0e-3; // lowest lattice plane: half the water's depth
pub const LAYER_TOP: f64 = 5.2e-3; // highest lattice plane at most: 1.5 L − 2 PSEP at NX = 10
pub const SHIFT: f64 = 0.25; // dz = SHIFT·R (1 − cos 2πx/L)(1 − cos 2πy/L), downwards
pub const RELEASE_TIME: f64 = 0.01; // the column settles around the held layer (DAMPTIME)
pub const GROWTH_E_FOLDS: f64 = 4.0; // the run lasts 4 e-folds of the viscous estimate after the release
pub const LINEAR_AMPLITUDE: f64 = 0.5; // the growth is fitted while the amplitude is below 0.5/k
pub const OUTSTEP: u64 = 100; // outputs over [0, MAXTIME]
