//! The compile-time configuration of a simulation (DESIGN.md, "Compile-time options, zero cost").
//!
//! A project's `customConstants.rs` implements [`Scheme`]; its cargo features (the seed's
//! `#define`s) choose the associated types. Every formula is generic over the scheme, so an option
//! a scene does not use is never compiled into its loops.

use crate::kernel::Normalised;
use crate::sph::viscosity::Viscosity;
use crate::vector::Vector;

/// The types and switches that are fixed when a project is compiled.
pub trait Scheme: Send + Sync + 'static {
    /// The vector type, hence NDIM (`DVec2` for `NDIM 2`, ...).
    type V: Vector;
    /// The smoothing kernel (`CubicSpline`, or `Wendland` with `WENDLAND`, ...).
    type Kernel: Normalised<Self::V>;
    /// The viscosity term (`Monaghan` with `VISC_MONAGHAN`, `Morris` with `VISC_MORRIS`,
    /// `Cleary` with `VISC_CLEARY`; `Additive<Morris, Artificial>` adds `VISC_ARTIFICIAL`).
    type Viscosity: Viscosity<Self::V>;
    /// ALPHA_ARTIFICIAL: α of the artificial viscosity, used only by a scheme whose viscosity
    /// includes [`crate::sph::viscosity::Artificial`] (the seed's example value 0.1).
    const ALPHA_ARTIFICIAL: f64 = 0.1;
    /// Monaghan's anti-clumping term in the pressure force (off with `NO_ANTICLUMPING`).
    const ANTICLUMPING: bool;
    /// Fickian particle shifting after each step (`PARTICLE_SHIFTING`, strength `SHIFTING`
    /// of [`crate::params::Params`]); see [`crate::sph::shifting`].
    const PARTICLE_SHIFTING: bool = false;
    /// `LIQ_DEM`: the fluid in superficial-density form (seed section 6.2.2; Robinson et al.
    /// 2014, `coupling-and-dem.md` §1.1): `dens` holds ρ̂ = ερ, whose continuity and momentum
    /// equations are the plain SPH ones, and the pressure comes from the intrinsic density
    /// ρ = ρ̂/ε, with ε each particle's `porosity`. The pressure force takes the density-ratio
    /// form (P_a + P_b)/(ρ̂_a ρ̂_b), stable where ε varies ([`crate::sph::pressure`]).
    const LIQ_DEM: bool = false;
    /// sphBoundary particles as dummy walls: before the force sums each takes its pressure and
    /// velocity from the fluid around it (Adami, Hu & Adams 2012; [`crate::boundary::dummy`])
    /// instead of evolving its density by continuity, as the seed's do.
    const DUMMY_WALLS: bool = false;
    /// The seed's `boundary` particles push the fluid away with Monaghan & Kajtar's force (K, β)
    /// ([`crate::boundary::repulsive`]) or with the seed's force along their wall normals
    /// ([`crate::boundary::normal_repulsion`]); `None`: no such particles, no such sum.
    const REPULSIVE_WALLS: Option<crate::boundary::BoundaryForce> = None;
    /// CORRECTED_GRADIENT: Bonet and Lok's corrected kernel gradient in the continuity
    /// equation ([`crate::sph::corrected_gradient`]; an extra sweep per step).
    const CORRECTED_GRADIENT: bool = false;
    /// DELTA_SPH: δ of the δ-SPH density diffusion in the continuity equation (Molteni &
    /// Colagrossi 2009, [`crate::sph::density_diffusion`]; typically 0.1), `None`: none.
    const DELTA_SPH: Option<f64> = None;
    /// VAR_H: each particle's smoothing length follows its density, h = HFAC (m/ρ)^{1/d}, set
    /// after every half update of ρ, with the grad-h factor
    /// Ω_a = 1 + h_a/(dρ_a) Σ_b m_b ∂W_ab(h_a)/∂h (b = a included) in the pressure force,
    /// a_a = −Σ_b m_b [P_a/(Ω_a ρ_a²) ∇_a W_ab(h_a) + P_b/(Ω_b ρ_b²) ∇_a W_ab(h_b)], and the
    /// continuity equation, dρ_a/dt = (1/Ω_a) Σ_b m_b v̂_ab·∇_a W_ab(h_a) (Springel & Hernquist
    /// 2002; Price 2012, J. Comput. Phys. 231, 759; [`crate::sph::grad_h`]; original-behaviour.md
    /// section 2.5, whose b term wrongly used Ω_a). Off: h stays as set up (constant h).
    /// Not with `LIQ_DEM`, whose superficial density does not set a particle's volume.
    const VAR_H: bool = false;
    /// REINIT_DENS_EVERY_N_STEPS: reinitialise the density at the start of every n-th step
    /// ([`crate::sph::reinit`]; `None`: never).
    const REINIT_DENS_EVERY_N_STEPS: Option<u64> = None;
    /// REINIT_DENS_AT_N_STEPS: reinitialise the density once, at the start of the step after n
    /// completed steps (`Some(0)`: the first step of a run).
    const REINIT_DENS_AT_N_STEPS: Option<u64> = None;
    /// REINIT_DENS_MLS: reinitialise with the first-order moving-least-squares interpolation
    /// instead of Shepard's.
    const REINIT_DENS_MLS: bool = false;
    /// TIME_OVERIDE / START_TIME: the time a run starts from, instead of the restart's.
    const TIME_OVERIDE: Option<f64> = None;
    /// NSTEP_OVERIDE / START_NSTEP: the step number a run starts from, instead of the restart's.
    const NSTEP_OVERIDE: Option<u64> = None;
}
