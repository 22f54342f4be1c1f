//! Contact triples for three-finger hands: points on the surface with inward normals, for the
//! mechanics layer's quality measures to rank (nothing is ranked here).
//!
//! Each triple lies in a plane perpendicular to one principal axis: from a centre on that axis
//! (through the centre of mass, at `levels` heights spread over the middle half of the extent),
//! three rays 120 degrees apart run outward; the surface point each meets first from outside, and
//! its normal, make one contact. The triple is turned about the axis in `rotations` even steps of
//! 120/rotations degrees. Contacts whose inward normal is more than `max_incidence` from the ray's
//! inward direction (grazing contacts) discard the triple.

use nalgebra::{Point3, Vector3};
use parry3d_f64::query::Ray;

use super::convert::{from_pv, from_vv, orthonormal_basis, to_pv, to_vv};
use super::error::GeometryError;
use super::model::ObjectModel;

/// A point contact: position and inward unit normal (into the object).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceContact {
    /// Where the fingertip touches (model frame).
    pub point: Point3<f64>,
    /// The surface's inward unit normal there.
    pub inward_normal: Vector3<f64>,
}

/// Three contacts around one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactTriple {
    /// The three contacts.
    pub contacts: [SurfaceContact; 3],
    /// The principal axis the triple surrounds (0 = longest).
    pub axis_index: usize,
    /// Their centroid, where the hand is centred.
    pub centre: Point3<f64>,
}

/// How many triples to synthesise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TripleParams {
    /// Heights of the cross-sections tried along each axis.
    pub levels: usize,
    /// Rotations of the three-finger star tried in each section.
    pub rotations: usize,
    /// Largest angle between a contact's inward normal and the inward ray (rad).
    pub max_incidence: f64,
}

impl Default for TripleParams {
    fn default() -> Self {
        TripleParams {
            levels: 3,
            rotations: 4,
            max_incidence: 60f64.to_radians(),
        }
    }
}

/// Contact triples around each principal axis of the model (see the module documentation).
pub fn contact_triples(
    model: &ObjectModel,
    params: &TripleParams,
) -> Result<Vec<ContactTriple>, GeometryError> {
    if params.levels == 0 || params.rotations == 0 || params.levels * params.rotations > 100_000 {
        return Err(GeometryError::InvalidParameter {
            name: "levels * rotations",
            value: (params.levels * params.rotations) as f64,
            expected: "between 1 and 100,000 triples per axis",
        });
    }
    if !(params.max_incidence.is_finite() && params.max_incidence >= 0.0) {
        return Err(GeometryError::InvalidParameter {
            name: "max_incidence",
            value: params.max_incidence,
            expected: "an angle >= 0 rad",
        });
    }
    let (shape, pose) = model.exact_shape();
    let obb = model.oriented_box();
    let com = model.mass_properties().centre_of_mass;
    let far = 2.0
        * obb
            .extents
            .iter()
            .map(|e| e * e)
            .sum::<f64>()
            .sqrt()
            .max(1e-9);
    let cos_inc = params.max_incidence.cos();
    let mut out = Vec::new();
    for (axis_index, axis) in obb.axes.iter().enumerate() {
        let (e1, e2) = orthonormal_basis(axis);
        let half = 0.25 * obb.extents[axis_index];
        for l in 0..params.levels {
            let h = if params.levels == 1 {
                0.0
            } else {
                -half + 2.0 * half * l as f64 / (params.levels - 1) as f64
            };
            let centre = com + axis * h;
            for r in 0..params.rotations {
                let base = std::f64::consts::TAU / 3.0 * r as f64 / params.rotations as f64;
                let mut contacts = Vec::with_capacity(3);
                for k in 0..3 {
                    let a = base + std::f64::consts::TAU / 3.0 * k as f64;
                    let out_dir: Vector3<f64> = e1 * a.cos() + e2 * a.sin();
                    let ray = Ray::new(to_pv(&(centre + out_dir * far)), to_vv(&(-out_dir)));
                    let Some(hit) = shape.cast_ray_and_get_normal(&pose, &ray, far, false) else {
                        break;
                    };
                    let mut n = from_vv(hit.normal);
                    if n.dot(&out_dir) < 0.0 {
                        n = -n;
                    }
                    let inward = -n;
                    if inward.dot(&(-out_dir)) < cos_inc {
                        break;
                    }
                    contacts.push(SurfaceContact {
                        point: from_pv(ray.point_at(hit.time_of_impact)),
                        inward_normal: inward,
                    });
                }
                if let [a, b, c] = contacts[..] {
                    out.push(ContactTriple {
                        contacts: [a, b, c],
                        axis_index,
                        centre,
                    });
                }
            }
        }
    }
    Ok(out)
}
