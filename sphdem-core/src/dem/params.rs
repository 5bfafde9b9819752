//! The run-time constants of a DEM scene (seed section 6.2.1: `DEM_K`, `DEMGAMMA`, ...): the
//! normal law's constants, friction, rolling resistance, the DEM time step and gravity. They
//! travel inside every restart file (as field data), so a run and its restarts use the same
//! values.

use super::contact::{Coulomb, Hertz, Linear, Lubrication, NormalLaw, RollingResistance};
use super::restitution;
use glam::DVec3;

/// A normal law whose constants can be stored in a restart and whose collision time bounds the
/// DEM time step.
pub trait LawConstants: NormalLaw {
    /// The constants as (name, numbers) pairs.
    fn to_fields(&self) -> Vec<(&'static str, Vec<f64>)>;
    /// Rebuild from (name, numbers) pairs; `Err(name)` names a missing entry.
    fn from_fields(get: &dyn Fn(&str) -> Option<f64>) -> Result<Self, String>;
    /// The duration of a collision of reduced mass m* and reduced radius R* at impact speed
    /// `v_impact` (None: the contact is overdamped and never rebounds).
    fn collision_time(&self, m_eff: f64, r_eff: f64, v_impact: f64) -> Option<f64>;
    /// The normal force a step of length Δt applies: [`NormalLaw::force`] for a law that is
    /// continuous at first touch (Hertz, lubrication).
    #[inline(always)]
    fn step_force(&self, overlap: f64, vn: f64, m_eff: f64, r_eff: f64, _dt: f64) -> f64 {
        self.force(overlap, vn, m_eff, r_eff)
    }
}

/// The fraction of the kick interval [t − Δt/2, t + Δt/2] during which a contact of overlap δ
/// and normal velocity v_n (δ̇ = −v_n) lasts, with δ linear in time over the interval:
/// w = clamp(½ + δ/(|v_n| Δt), 0, 1). It is 1 once the contact is more than half a step old and
/// more than half a step from its end; at rest (v_n = 0) it is 1 in contact and 0 otherwise.
#[inline(always)]
pub fn contact_fraction(overlap: f64, vn: f64, dt: f64) -> f64 {
    let w = 0.5 + overlap / (vn.abs() * dt);
    // 0/0 at rest and touching exactly: no force either way
    if w.is_nan() {
        0.0
    } else {
        w.clamp(0.0, 1.0)
    }
}

fn need(get: &dyn Fn(&str) -> Option<f64>, name: &'static str) -> Result<f64, String> {
    get(name).ok_or_else(|| name.to_string())
}

impl LawConstants for Linear {
    fn to_fields(&self) -> Vec<(&'static str, Vec<f64>)> {
        vec![
            ("DEM_K", vec![self.k]),
            ("DEMGAMMA", vec![self.gamma]),
            ("DEM_KT", vec![self.kt]),
        ]
    }
    fn from_fields(get: &dyn Fn(&str) -> Option<f64>) -> Result<Self, String> {
        Ok(Linear {
            k: need(get, "DEM_K")?,
            gamma: need(get, "DEMGAMMA")?,
            kt: need(get, "DEM_KT")?,
        })
    }
    /// t_c = π/√(k/m* − (γ/2m*)²), independent of the impact speed (coupling-and-dem.md §3.1).
    fn collision_time(&self, m_eff: f64, _r_eff: f64, _v: f64) -> Option<f64> {
        restitution::collision_time(self.k, self.gamma, m_eff)
    }
    /// The dashpot force −γ v_n jumps from 0 to γ|v_n| at first touch and back at separation,
    /// inside a step, which makes the impulse of the step first-order wrong (at Δt = t_c/50 and
    /// e = 0.1 the rebound gives e = 0.091). The step applies instead the force of the contact
    /// times the fraction of the kick interval it lasts, [`contact_fraction`], with the overlap
    /// taken as max(δ, 0): F = w (k max(δ, 0) + γ (−v_n)), second-order accurate across both
    /// jumps and exactly the law's force wherever w = 1.
    #[inline(always)]
    fn step_force(&self, overlap: f64, vn: f64, _m_eff: f64, _r_eff: f64, dt: f64) -> f64 {
        let w = contact_fraction(overlap, vn, dt);
        if w == 0.0 {
            return 0.0;
        }
        w * (self.k * overlap.max(0.0) - self.gamma * vn)
    }
}

impl LawConstants for Hertz {
    fn to_fields(&self) -> Vec<(&'static str, Vec<f64>)> {
        vec![
            ("HERTZ_YOUNG_EFF", vec![self.young_eff]),
            ("HERTZ_SHEAR_EFF", vec![self.shear_eff]),
            ("HERTZ_BETA", vec![self.beta]),
        ]
    }
    fn from_fields(get: &dyn Fn(&str) -> Option<f64>) -> Result<Self, String> {
        Ok(Hertz {
            young_eff: need(get, "HERTZ_YOUNG_EFF")?,
            shear_eff: need(get, "HERTZ_SHEAR_EFF")?,
            beta: need(get, "HERTZ_BETA")?,
        })
    }
    /// The elastic Hertz time 2.87 (m*²/(R* Y*² v))^(1/5) (it shortens as v grows).
    fn collision_time(&self, m_eff: f64, r_eff: f64, v_impact: f64) -> Option<f64> {
        Some(Hertz::collision_time(self, m_eff, r_eff, v_impact))
    }
}

impl LawConstants for Lubrication {
    fn to_fields(&self) -> Vec<(&'static str, Vec<f64>)> {
        vec![
            ("LUBRICATION_MU", vec![self.mu]),
            ("ROUGHNESS_EPSILON", vec![self.roughness]),
            ("DEM_K", vec![self.k]),
        ]
    }
    fn from_fields(get: &dyn Fn(&str) -> Option<f64>) -> Result<Self, String> {
        Ok(Lubrication {
            mu: need(get, "LUBRICATION_MU")?,
            roughness: need(get, "ROUGHNESS_EPSILON")?,
            k: need(get, "DEM_K")?,
        })
    }
    /// The undamped spring's half period π√(m*/k): the in-contact damping only lengthens it.
    fn collision_time(&self, m_eff: f64, _r_eff: f64, _v: f64) -> Option<f64> {
        Some(std::f64::consts::PI * (m_eff / self.k).sqrt())
    }
}

/// Every run-time constant of a DEM scene.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct DemParams<L: LawConstants> {
    /// The normal contact law.
    pub law: L,
    /// Tangential friction (used with `DemScheme::FRICTION`).
    pub friction: Coulomb,
    /// Rolling resistance (used with `DemScheme::ROLLING`).
    pub rolling: RollingResistance,
    /// The DEM time step (projects set t_c/50 unless a comparison fixes it; above t_c/10 it is
    /// refused).
    pub dt: f64,
    /// Gravity g, added to every grain's acceleration.
    pub gravity: DVec3,
    /// The impact speed at which the collision time of a speed-dependent law (Hertz) is taken
    /// for the time-step check.
    pub v_char: f64,
}

impl<L: LawConstants> DemParams<L> {
    /// The constants as (name, numbers) pairs, for restart files.
    pub fn to_fields(&self) -> Vec<(String, Vec<f64>)> {
        let mut out: Vec<(String, Vec<f64>)> = self
            .law
            .to_fields()
            .into_iter()
            .map(|(n, v)| (n.to_string(), v))
            .collect();
        let g = self.gravity;
        for (name, v) in [
            ("DEM_DT", vec![self.dt]),
            ("DEM_GRAVITY", vec![g.x, g.y, g.z]),
            ("DEM_MU", vec![self.friction.mu]),
            ("DEM_GAMMA_T", vec![self.friction.gamma_t]),
            ("DEM_MU_R", vec![self.rolling.mu_r]),
            ("DEM_V_CHAR", vec![self.v_char]),
        ] {
            out.push((name.to_string(), v));
        }
        out
    }

    /// Rebuild from (name, numbers) pairs; `Err(name)` names a missing entry.
    pub fn from_fields(get: impl Fn(&str) -> Option<Vec<f64>>) -> Result<Self, String> {
        let one = |n: &str| get(n).and_then(|v| v.first().copied());
        let g = get("DEM_GRAVITY")
            .filter(|g| g.len() == 3)
            .ok_or("DEM_GRAVITY")?;
        Ok(DemParams {
            law: L::from_fields(&one)?,
            friction: Coulomb {
                mu: need(&one, "DEM_MU")?,
                gamma_t: need(&one, "DEM_GAMMA_T")?,
            },
            rolling: RollingResistance {
                mu_r: need(&one, "DEM_MU_R")?,
            },
            dt: need(&one, "DEM_DT")?,
            gravity: DVec3::new(g[0], g[1], g[2]),
            v_char: need(&one, "DEM_V_CHAR")?,
        })
    }
}
