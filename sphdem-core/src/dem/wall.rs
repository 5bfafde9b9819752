//! Wall primitives a project declares (the seed's `LIQ_DEM_CUSTOM_WALL_CONTACTS` route): planes
//! and cylinders, and their contact with a sphere.
//!
//! [`Wall::touch`] gives the unit normal n from the wall to the sphere centre and the overlap
//! δ = R − d, d the signed distance from the wall surface to the centre on the particles' side
//! (negative once the centre has crossed the wall, which then gives a large overlap that pushes
//! it back). With [`Wall::velocity`] these feed
//! [`Contact::with_wall`](crate::dem::contact::Contact::with_wall); the contact laws take R* = R
//! and m* = m for a wall.
//!
//! A wall is stateless: its velocity enters the contact kinematics only, and moving its `point`
//! over time is the caller's business.

use glam::DVec3;

/// A wall: an infinite plane or an infinite circular cylinder.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Wall {
    /// The plane through `point` with unit `normal`, pointing into the region where the particles
    /// live; the surface moves at `velocity`.
    Plane {
        /// A point of the plane.
        point: DVec3,
        /// Unit normal, pointing into the particles' region.
        normal: DVec3,
        /// Velocity of the wall surface.
        velocity: DVec3,
    },
    /// The cylinder of `radius` about the axis through `point` along the unit `axis`; the
    /// particles live inside it if `inside`, else outside; the surface moves at `velocity`.
    Cylinder {
        /// A point on the axis.
        point: DVec3,
        /// Unit direction of the axis.
        axis: DVec3,
        /// Radius of the cylinder.
        radius: f64,
        /// Whether the particles live inside the cylinder (a pipe) or outside (a post).
        inside: bool,
        /// Velocity of the wall surface.
        velocity: DVec3,
    },
}

impl Wall {
    /// The fixed plane through `point` with normal `normal` (normalised here), pointing into the
    /// particles' region.
    ///
    /// # Panics
    /// If `normal` is zero or not finite.
    pub fn plane(point: DVec3, normal: DVec3) -> Wall {
        Wall::Plane {
            point,
            normal: unit(normal, "plane normal"),
            velocity: DVec3::ZERO,
        }
    }

    /// The fixed cylinder of `radius` about the axis through `point` along `axis` (normalised
    /// here), with the particles inside.
    ///
    /// # Panics
    /// If `axis` is zero or not finite, or `radius` is not positive.
    pub fn cylinder_inside(point: DVec3, axis: DVec3, radius: f64) -> Wall {
        Self::cylinder(point, axis, radius, true)
    }

    /// The fixed cylinder of `radius` about the axis through `point` along `axis` (normalised
    /// here), with the particles outside.
    ///
    /// # Panics
    /// If `axis` is zero or not finite, or `radius` is not positive.
    pub fn cylinder_outside(point: DVec3, axis: DVec3, radius: f64) -> Wall {
        Self::cylinder(point, axis, radius, false)
    }

    fn cylinder(point: DVec3, axis: DVec3, radius: f64, inside: bool) -> Wall {
        assert!(
            radius > 0.0,
            "cylinder wall: the radius must be positive, got {radius}"
        );
        Wall::Cylinder {
            point,
            axis: unit(axis, "cylinder axis"),
            radius,
            inside,
            velocity: DVec3::ZERO,
        }
    }

    /// The same wall with its surface moving at `velocity`.
    pub fn moving(self, velocity: DVec3) -> Wall {
        match self {
            Wall::Plane { point, normal, .. } => Wall::Plane {
                point,
                normal,
                velocity,
            },
            Wall::Cylinder {
                point,
                axis,
                radius,
                inside,
                ..
            } => Wall::Cylinder {
                point,
                axis,
                radius,
                inside,
                velocity,
            },
        }
    }

    /// (n, δ) for a sphere of `radius` centred at `r`: n the unit normal from the wall to the
    /// centre, δ = radius − d the overlap (negative = a gap), d the signed distance from the wall
    /// surface to the centre, positive on the particles' side:
    ///
    /// - plane: d = (r − p)·n̂, n = n̂;
    /// - cylinder: with ρ = r − p − ((r − p)·â) â the radial offset from the axis,
    ///   inside d = R_c − |ρ|, n = −ρ/|ρ|; outside d = |ρ| − R_c, n = ρ/|ρ|
    ///   (on the axis, ρ = 0, n is an arbitrary unit vector normal to the axis).
    #[inline]
    pub fn touch(&self, r: DVec3, radius: f64) -> (DVec3, f64) {
        match *self {
            Wall::Plane { point, normal, .. } => (normal, radius - (r - point).dot(normal)),
            Wall::Cylinder {
                point,
                axis,
                radius: rc,
                inside,
                ..
            } => {
                let rel = r - point;
                let radial = rel - axis * rel.dot(axis);
                let rho = radial.length();
                let out = if rho > 0.0 {
                    radial / rho
                } else {
                    axis.any_orthonormal_vector()
                };
                if inside {
                    (-out, radius - (rc - rho))
                } else {
                    (out, radius - (rho - rc))
                }
            }
        }
    }

    /// Whether a sphere of `radius` at `r` can enter the contact band ([`in_band`]) by moving
    /// less than `margin`: δ + margin > −R (δ changes by at most the displacement, the distance
    /// to a plane or to a cylinder's axis being 1-Lipschitz in r).
    #[inline]
    pub fn within_reach(&self, r: DVec3, radius: f64, margin: f64) -> bool {
        in_band(self.touch(r, radius).1 + margin, radius)
    }

    /// The velocity of the wall surface.
    #[inline]
    pub fn velocity(&self) -> DVec3 {
        match *self {
            Wall::Plane { velocity, .. } | Wall::Cylinder { velocity, .. } => velocity,
        }
    }

    /// A description for error messages, e.g. "plane through (0, 0, 0) with normal (0, 0, 1)".
    pub fn name(&self) -> String {
        let moving = |v: DVec3| {
            if v == DVec3::ZERO {
                String::new()
            } else {
                format!(", moving at {}", triple(v))
            }
        };
        match *self {
            Wall::Plane {
                point,
                normal,
                velocity,
            } => format!(
                "plane through {} with normal {}{}",
                triple(point),
                triple(normal),
                moving(velocity)
            ),
            Wall::Cylinder {
                point,
                axis,
                radius,
                inside,
                velocity,
            } => format!(
                "cylinder of radius {radius} about the axis through {} along {}, particles {}{}",
                triple(point),
                triple(axis),
                if inside { "inside" } else { "outside" },
                moving(velocity)
            ),
        }
    }
}

/// Whether a sphere of `radius` with overlap `delta` ([`Wall::touch`]) is in the wall's contact
/// band, δ > −R (its centre nearer the surface than 2R): where the contact sum evaluates the
/// wall, whose laws reach at most a radius beyond touching (lubrication).
#[inline]
pub fn in_band(delta: f64, radius: f64) -> bool {
    delta > -radius
}

/// `v` normalised, or a panic naming `what` if it has no direction.
fn unit(v: DVec3, what: &str) -> DVec3 {
    let len = v.length();
    assert!(
        len > 0.0 && len.is_finite(),
        "{what} must be a non-zero finite vector, got {}",
        triple(v)
    );
    v / len
}

/// "(x, y, z)".
fn triple(v: DVec3) -> String {
    format!("({}, {}, {})", v.x, v.y, v.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(x: f64, y: f64) -> bool {
        (x - y).abs() < 1e-14
    }

    #[test]
    fn sphere_above_and_below_a_plane() {
        // floor z = 1 with normal given as (0, 0, 2) → (0, 0, 1); sphere radius 0.5.
        let floor = Wall::plane(DVec3::new(3.0, -1.0, 1.0), DVec3::new(0.0, 0.0, 2.0));
        // centre at z = 1.3: d = 0.3, δ = 0.5 − 0.3 = 0.2
        let (n, d) = floor.touch(DVec3::new(0.0, 0.0, 1.3), 0.5);
        assert_eq!(n, DVec3::Z);
        assert!(close(d, 0.2));
        // centre at z = 2: d = 1, δ = −0.5 (a gap)
        assert!(close(floor.touch(DVec3::new(7.0, 5.0, 2.0), 0.5).1, -0.5));
        // centre below the plane, z = 0.9: d = −0.1, δ = 0.6, n still pushes it up
        let (n, d) = floor.touch(DVec3::new(0.0, 0.0, 0.9), 0.5);
        assert_eq!(n, DVec3::Z);
        assert!(close(d, 0.6));
    }

    #[test]
    fn oblique_plane() {
        // plane through the origin, normal (1, 1, 0)/√2; centre (1, 1, 5): d = 2/√2 = √2,
        // radius 2: δ = 2 − √2.
        let wall = Wall::plane(DVec3::ZERO, DVec3::new(1.0, 1.0, 0.0));
        let (n, d) = wall.touch(DVec3::new(1.0, 1.0, 5.0), 2.0);
        assert!((n - DVec3::new(1.0, 1.0, 0.0) / 2f64.sqrt()).length() < 1e-15);
        assert!(close(d, 2.0 - 2f64.sqrt()));
    }

    #[test]
    fn sphere_inside_a_cylinder() {
        // pipe of radius 1 about the z axis through (1, 0, 0); sphere radius 0.1.
        let pipe = Wall::cylinder_inside(DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 0.0, 3.0), 1.0);
        // centre (1, 0.95, 7): ρ = (0, 0.95, 0), d = 1 − 0.95 = 0.05, δ = 0.1 − 0.05 = 0.05,
        // n = −(0, 1, 0) (from the wall towards the axis)
        let (n, d) = pipe.touch(DVec3::new(1.0, 0.95, 7.0), 0.1);
        assert_eq!(n, -DVec3::Y);
        assert!(close(d, 0.05));
        // near the surface at 45°: centre (1 + 0.8/√2, 0.8/√2, 0), |ρ| = 0.8, δ = 0.1 − 0.2 = −0.1
        let c = 0.8 / 2f64.sqrt();
        let (n, d) = pipe.touch(DVec3::new(1.0 + c, c, -4.0), 0.1);
        assert!((n + DVec3::new(1.0, 1.0, 0.0) / 2f64.sqrt()).length() < 1e-15);
        assert!(close(d, -0.1));
        // on the axis: δ = 0.1 − 1 = −0.9, n some unit vector normal to the axis
        let (n, d) = pipe.touch(DVec3::new(1.0, 0.0, 2.0), 0.1);
        assert!(close(d, -0.9));
        assert!(close(n.length(), 1.0) && close(n.dot(DVec3::Z), 0.0));
    }

    #[test]
    fn sphere_outside_a_cylinder() {
        // post of radius 0.5 about the x axis; centre (0, 0, 0.7), radius 0.3:
        // d = 0.7 − 0.5 = 0.2, δ = 0.1, n = (0, 0, 1) (outwards)
        let post = Wall::cylinder_outside(DVec3::ZERO, DVec3::X, 0.5);
        let (n, d) = post.touch(DVec3::new(4.0, 0.0, 0.7), 0.3);
        assert_eq!(n, DVec3::Z);
        assert!(close(d, 0.1));
    }

    #[test]
    fn velocity_and_names() {
        let floor = Wall::plane(DVec3::ZERO, DVec3::Z);
        assert_eq!(floor.velocity(), DVec3::ZERO);
        assert_eq!(
            floor.name(),
            "plane through (0, 0, 0) with normal (0, 0, 1)"
        );
        let belt = floor.moving(DVec3::new(0.5, 0.0, 0.0));
        assert_eq!(belt.velocity(), DVec3::new(0.5, 0.0, 0.0));
        assert_eq!(
            belt.name(),
            "plane through (0, 0, 0) with normal (0, 0, 1), moving at (0.5, 0, 0)"
        );
        let pipe = Wall::cylinder_inside(DVec3::ZERO, DVec3::Y, 0.25);
        assert_eq!(
            pipe.name(),
            "cylinder of radius 0.25 about the axis through (0, 0, 0) along (0, 1, 0), particles inside"
        );
    }

    #[test]
    #[should_panic(expected = "plane normal must be a non-zero finite vector")]
    fn zero_normal_is_refused() {
        Wall::plane(DVec3::ZERO, DVec3::ZERO);
    }
}
