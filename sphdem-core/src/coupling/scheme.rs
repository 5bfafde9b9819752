//! The compile-time configuration of a coupled scene (seed section 6.2.2): a project's
//! `customConstants.rs` implements [`CouplingScheme`], and its cargo features (`LIQ_DEM`,
//! `LIQ_DEM_ONE_WAY_COUPLE`, `LIQ_DEM_VARIABLE_TIMESTEP`, `LIQ_DEM_SEPARATE_DRAGS`, one per drag
//! law) choose the fluid
//! and DEM schemes, the drag law and the switches.

use super::drag::DragLaw;
use crate::dem::scheme::DemScheme;
use crate::scheme::Scheme;
use glam::DVec3;

/// The types and switches of a coupled scene.
pub trait CouplingScheme: Send + Sync + 'static {
    /// The fluid's scheme, with `LIQ_DEM` (superficial density).
    type Fluid: Scheme<V = DVec3>;
    /// The grains' scheme, with `COUPLED` (they feel the fluid).
    type Dem: DemScheme;
    /// The drag law (`DiFelice` by default; `Stokes`, `Ergun`, `Gidaspow`, `WenYu`).
    type Drag: DragLaw;
    /// `LIQ_DEM_ONE_WAY_COUPLE`: the grains feel the fluid, the fluid does not feel the grains'
    /// reaction (it still sees their porosity).
    const ONE_WAY: bool = false;
    /// `LIQ_DEM_VARIABLE_TIMESTEP`: instead of τ_p/5, the step is held to
    /// 0.1 |u − v|/|a_drag| over the coupled grains (`coupling-and-dem.md` §1.4).
    const VARIABLE_TIMESTEP: bool = false;
    /// `LIQ_DEM_SEPARATE_DRAGS`: instead of the grains' reaction, each fluid particle takes the
    /// drag of the solids around it and ε times its pressure and viscous forces
    /// ([`super::separate_drags`]).
    const SEPARATE_DRAGS: bool = false;
}
