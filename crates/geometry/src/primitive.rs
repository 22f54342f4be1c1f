//! Primitive solids: exact dimensions, exact mass properties, a tessellation for facets and
//! sampling, and the exact parry shape for ray casts and collision.
//!
//! Frame: every primitive is centred on its bounding-box centre with its axis along z. The cone's
//! apex is at +z (so its centre of mass is at z = -length/4). A capsule's `length` is tip to tip.
//!
//! Tessellation: [`SEGMENTS`] segments around every round shape, [`SPHERE_STACKS`] stacks from
//! pole to pole on the sphere and [`CAP_STACKS`] on each capsule hemisphere. Caps are fans around a
//! centre vertex, so each flat cap is one planar facet.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Point3, Vector3};
use parry3d_f64::math::{Pose, Rotation};
use parry3d_f64::shape::SharedShape;
use serde::Serialize;

use super::error::GeometryError;

/// Segments around the axis of every round primitive's tessellation.
pub const SEGMENTS: usize = 64;
/// Stacks from pole to pole of the sphere's tessellation.
pub const SPHERE_STACKS: usize = 32;
/// Stacks on each hemisphere of the capsule's tessellation.
pub const CAP_STACKS: usize = 16;

/// A primitive solid, dimensions in metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
pub enum Primitive {
    /// A box with full side lengths along x, y, z.
    Box {
        /// Side lengths (m).
        size: [f64; 3],
    },
    /// A circular cylinder along z.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length along z (m).
        length: f64,
    },
    /// A sphere about the origin.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A circular cone along z, apex at +z.
    Cone {
        /// Base radius (m).
        radius: f64,
        /// Height along z (m).
        length: f64,
    },
    /// A capsule along z; `length` is tip to tip and at least the diameter.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Length tip to tip (m).
        length: f64,
    },
}

impl Primitive {
    /// The shape's name as the grasp language writes it.
    pub fn name(&self) -> &'static str {
        match self {
            Primitive::Box { .. } => "box",
            Primitive::Cylinder { .. } => "cylinder",
            Primitive::Sphere { .. } => "sphere",
            Primitive::Cone { .. } => "cone",
            Primitive::Capsule { .. } => "capsule",
        }
    }

    /// Checks every dimension is positive and finite (and the capsule long enough).
    pub fn validate(&self) -> Result<(), GeometryError> {
        let shape = self.name();
        let check = |field: &'static str, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(GeometryError::InvalidDimension {
                    shape,
                    field,
                    value,
                })
            }
        };
        match *self {
            Primitive::Box { size } => {
                check("size x", size[0])?;
                check("size y", size[1])?;
                check("size z", size[2])
            }
            Primitive::Cylinder { radius, length } | Primitive::Cone { radius, length } => {
                check("radius", radius)?;
                check("length", length)
            }
            Primitive::Sphere { radius } => check("radius", radius),
            Primitive::Capsule { radius, length } => {
                check("radius", radius)?;
                check("length", length)?;
                if length < 2.0 * radius {
                    Err(GeometryError::CapsuleTooShort {
                        length,
                        diameter: 2.0 * radius,
                    })
                } else {
                    Ok(())
                }
            }
        }
    }

    /// Exact volume (m^3).
    pub fn volume(&self) -> f64 {
        match *self {
            Primitive::Box { size } => size[0] * size[1] * size[2],
            Primitive::Cylinder { radius, length } => PI * radius * radius * length,
            Primitive::Sphere { radius } => 4.0 / 3.0 * PI * radius.powi(3),
            Primitive::Cone { radius, length } => PI * radius * radius * length / 3.0,
            Primitive::Capsule { radius, length } => {
                let h = length - 2.0 * radius;
                PI * radius * radius * h + 4.0 / 3.0 * PI * radius.powi(3)
            }
        }
    }

    /// Full extents of the bounding box along x, y, z.
    pub fn extents(&self) -> [f64; 3] {
        match *self {
            Primitive::Box { size } => size,
            Primitive::Cylinder { radius, length }
            | Primitive::Cone { radius, length }
            | Primitive::Capsule { radius, length } => [2.0 * radius, 2.0 * radius, length],
            Primitive::Sphere { radius } => [2.0 * radius; 3],
        }
    }

    /// Exact centre of mass (uniform density) in the primitive's frame.
    pub fn centre_of_mass(&self) -> Point3<f64> {
        match *self {
            Primitive::Cone { length, .. } => Point3::new(0.0, 0.0, -length / 4.0),
            _ => Point3::origin(),
        }
    }

    /// Exact inertia tensor about the centre of mass for a given mass (kg m^2), frame axes.
    pub fn inertia(&self, mass: f64) -> Matrix3<f64> {
        let d = match *self {
            Primitive::Box { size: [a, b, c] } => [
                mass * (b * b + c * c) / 12.0,
                mass * (a * a + c * c) / 12.0,
                mass * (a * a + b * b) / 12.0,
            ],
            Primitive::Cylinder {
                radius: r,
                length: h,
            } => {
                let t = mass * (3.0 * r * r + h * h) / 12.0;
                [t, t, mass * r * r / 2.0]
            }
            Primitive::Sphere { radius: r } => [0.4 * mass * r * r; 3],
            Primitive::Cone {
                radius: r,
                length: h,
            } => {
                let t = mass * (3.0 / 20.0 * r * r + 3.0 / 80.0 * h * h);
                [t, t, 0.3 * mass * r * r]
            }
            Primitive::Capsule { radius: r, length } => {
                let h = length - 2.0 * r;
                let vc = PI * r * r * h;
                let vs = 4.0 / 3.0 * PI * r.powi(3);
                let mc = mass * vc / (vc + vs);
                let ms = mass * vs / (vc + vs);
                let t = mc * (h * h / 12.0 + r * r / 4.0)
                    + ms * (0.4 * r * r + h * h / 4.0 + 3.0 * h * r / 8.0);
                [t, t, mc * r * r / 2.0 + ms * 0.4 * r * r]
            }
        };
        Matrix3::from_diagonal(&Vector3::new(d[0], d[1], d[2]))
    }

    /// The exact parry shape and its pose in the primitive's frame.
    pub(crate) fn parry_shape(&self) -> (SharedShape, Pose) {
        // parry's round shapes run along y; a quarter turn about x takes y to z.
        let y_to_z = Pose::from_rotation(Rotation::from_rotation_x(PI / 2.0));
        match *self {
            Primitive::Box { size } => (
                SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0),
                Pose::IDENTITY,
            ),
            Primitive::Cylinder { radius, length } => {
                (SharedShape::cylinder(length / 2.0, radius), y_to_z)
            }
            Primitive::Sphere { radius } => (SharedShape::ball(radius), Pose::IDENTITY),
            Primitive::Cone { radius, length } => (SharedShape::cone(length / 2.0, radius), y_to_z),
            Primitive::Capsule { radius, length } => (
                SharedShape::capsule_z((length - 2.0 * radius) / 2.0, radius),
                Pose::IDENTITY,
            ),
        }
    }

    /// A closed, outward-wound tessellation (see the module documentation for its resolution).
    pub fn tessellate(&self) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
        match *self {
            Primitive::Box { size } => box_mesh(size),
            Primitive::Cylinder { radius, length } => {
                let h = length / 2.0;
                revolve(&[(0.0, -h), (radius, -h), (radius, h), (0.0, h)], SEGMENTS)
            }
            Primitive::Cone { radius, length } => {
                let h = length / 2.0;
                revolve(&[(0.0, -h), (radius, -h), (0.0, h)], SEGMENTS)
            }
            Primitive::Sphere { radius } => {
                let profile: Vec<(f64, f64)> = (0..=SPHERE_STACKS)
                    .map(|i| {
                        let a = -PI / 2.0 + PI * i as f64 / SPHERE_STACKS as f64;
                        (radius * a.cos(), radius * a.sin())
                    })
                    .collect();
                revolve(&profile, SEGMENTS)
            }
            Primitive::Capsule { radius, length } => {
                let h = (length - 2.0 * radius) / 2.0;
                let mut profile = Vec::new();
                for i in 0..=CAP_STACKS {
                    let a = -PI / 2.0 + PI / 2.0 * i as f64 / CAP_STACKS as f64;
                    profile.push((radius * a.cos(), -h + radius * a.sin()));
                }
                for i in 0..=CAP_STACKS {
                    let a = PI / 2.0 * i as f64 / CAP_STACKS as f64;
                    profile.push((radius * a.cos(), h + radius * a.sin()));
                }
                revolve(&profile, SEGMENTS)
            }
        }
    }
}

fn box_mesh(size: [f64; 3]) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    let [hx, hy, hz] = size.map(|s| s / 2.0);
    let mut v = Vec::with_capacity(8);
    for i in 0..8 {
        v.push(Point3::new(
            if i & 1 == 0 { -hx } else { hx },
            if i & 2 == 0 { -hy } else { hy },
            if i & 4 == 0 { -hz } else { hz },
        ));
    }
    let t = vec![
        [0, 2, 1],
        [1, 2, 3], // -z
        [4, 5, 6],
        [5, 7, 6], // +z
        [0, 1, 4],
        [1, 5, 4], // -y
        [2, 6, 3],
        [3, 6, 7], // +y
        [0, 4, 2],
        [2, 4, 6], // -x
        [1, 3, 5],
        [3, 7, 5], // +x
    ];
    (v, t)
}

/// Revolves a profile of (radius, z) points, bottom to top, about z. Profile points with radius 0
/// become a single pole vertex.
fn revolve(profile: &[(f64, f64)], segments: usize) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    let mut vertices = Vec::new();
    // Per profile point: either one pole vertex or a ring of `segments` vertices.
    let mut rings: Vec<(u32, bool)> = Vec::with_capacity(profile.len());
    for &(r, z) in profile {
        let start = vertices.len() as u32;
        if r <= 0.0 {
            vertices.push(Point3::new(0.0, 0.0, z));
            rings.push((start, true));
        } else {
            for s in 0..segments {
                let a = 2.0 * PI * s as f64 / segments as f64;
                vertices.push(Point3::new(r * a.cos(), r * a.sin(), z));
            }
            rings.push((start, false));
        }
    }
    let seg = segments as u32;
    let mut tris = Vec::new();
    for w in rings.windows(2) {
        let (a0, a_pole) = w[0];
        let (b0, b_pole) = w[1];
        for s in 0..seg {
            let s1 = (s + 1) % seg;
            match (a_pole, b_pole) {
                (true, true) => {}
                (true, false) => tris.push([a0, b0 + s1, b0 + s]),
                (false, true) => tris.push([a0 + s, a0 + s1, b0]),
                (false, false) => {
                    tris.push([a0 + s, a0 + s1, b0 + s1]);
                    tris.push([a0 + s, b0 + s1, b0 + s]);
                }
            }
        }
    }
    (vertices, tris)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mass::mesh_integrals;
    use crate::mesh::Mesh;

    fn check(p: Primitive, rel: f64) {
        let (v, t) = p.tessellate();
        let mesh = Mesh::new(v, t).unwrap();
        assert!(mesh.report().watertight, "{p:?}");
        assert_eq!(mesh.report().inverted_bodies_flipped, 0, "{p:?} winding");
        let ig = mesh_integrals(&mesh);
        let vol = p.volume();
        assert!(
            (ig.volume - vol).abs() / vol < rel,
            "{p:?}: {} vs {vol}",
            ig.volume
        );
    }

    #[test]
    fn tessellations_are_closed_and_outward() {
        check(
            Primitive::Box {
                size: [1.0, 2.0, 3.0],
            },
            1e-12,
        );
        check(
            Primitive::Cylinder {
                radius: 1.0,
                length: 2.0,
            },
            2e-3,
        );
        check(
            Primitive::Cone {
                radius: 1.0,
                length: 2.0,
            },
            2e-3,
        );
        check(Primitive::Sphere { radius: 1.0 }, 1e-2);
        check(
            Primitive::Capsule {
                radius: 1.0,
                length: 5.0,
            },
            5e-3,
        );
    }
}
