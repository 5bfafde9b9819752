//! customConstants for the porous block (Robinson et al. 2014, section 4.2;
//! `coupling-and-dem.md` §2.2): grains on a cubic lattice filling the column's cross-section,
//! moving as one rigid block (DEM_BLOCK), in the column of projects/sediment. `./setup NAME
//! --porosity E --nx N --fluid F --bottom Z --top Z` overrides the run-time ones. The paper's
//! block is `--bottom 0.0036 --top 0.0052 --nx 10`: its faces then lie within the coupling radius
//! of each other's fluid and the fluid sees ε ≈ 0.83 in a nominal 0.8 block.

#![allow(dead_code)]

pub const POROSITY: f64 = 0.8; // the block's nominal porosity ε (lattice spacing d (π/(6(1−ε)))^(1/3))
pub const NX: usize = 20; // fluid particles across L: the coupling radius 2h = 0.6 mm, a seventh of the block
pub const BOTTOM: f64 = 1.0e-3; // lowest lattice plane (the paper's block: 3.6e-3, L − PSEP at NX = 10)
pub const TOP: f64 = 5.2e-3; // highest lattice plane at most: 1.5 L − 2 PSEP at NX = 10, as the paper
pub const RELEASE_TIME: f64 = 0.005; // the column settles around the held block (DAMPTIME)
pub const SETTLING_TIME: f64 = 0.015; // the block falls this long after its release
pub const OUTSTEP: u64 = 40; // outputs over [0, MAXTIME]
