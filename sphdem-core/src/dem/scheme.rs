//! The compile-time configuration of a DEM scene: a project's `customConstants.rs` implements
//! [`DemScheme`], and its cargo features (the seed's `LINEAR`, `HERTZ`, `LUBRICATION`,
//! `FIXED_DEM`, `NO_DEM_CONTACTS`, `DEM_BLOCK`, `LIQ_DEM_CUSTOM_WALL_CONTACTS`) choose the law
//! and the switches, so a switch a scene does not use is never compiled into its contact loop.

use super::params::LawConstants;

/// The types and switches of a DEM scene that are fixed when the project is compiled.
pub trait DemScheme: Send + Sync + 'static {
    /// The normal contact law (`Linear` with `LINEAR`, `Hertz` with `HERTZ`, `Lubrication`
    /// with `LUBRICATION`).
    type Law: LawConstants;
    /// Tangential Coulomb friction on a Cundall–Strack spring (off: normal forces only, as the
    /// seed).
    const FRICTION: bool = false;
    /// Rolling resistance (constant directional torque).
    const ROLLING: bool = false;
    /// `FIXED_DEM`: every grain stays where it is.
    const FIXED_DEM: bool = false;
    /// `NO_DEM_CONTACTS`: no grain–grain contacts (walls still act).
    const NO_DEM_CONTACTS: bool = false;
    /// `DEM_BLOCK`: every grain moves with the mean acceleration of all, as one rigid block
    /// that does not rotate.
    const DEM_BLOCK: bool = false;
    /// The grains collide with wall particles (seed section 6.1: "normally the dem particles
    /// collide with any boundary particle boundaries"), through the wall surface reconstructed
    /// from them ([`crate::dem::particle_walls`]), with the law and friction of every other
    /// contact. On by default; the seed's `LIQ_DEM_CUSTOM_WALL_CONTACTS` turns it off
    /// (`const WALL_PARTICLE_CONTACTS: bool = !cfg!(feature = "LIQ_DEM_CUSTOM_WALL_CONTACTS");`),
    /// leaving the grains only the walls the project declares ([`crate::dem::wall`]). A scene
    /// that gives the grains no wall particles runs no part of it.
    const WALL_PARTICLE_CONTACTS: bool = true;
    /// `LIQ_DEM`: the grains feel the fluid, through the acceleration `fluid` of each grain,
    /// which the coupling sets once per fluid step and every DEM sub-step within it adds to both
    /// half kicks ([`crate::coupling::stage`]).
    const COUPLED: bool = false;
}
