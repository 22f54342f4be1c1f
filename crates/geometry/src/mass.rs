//! Mass properties: volume, centre of mass and inertia tensor.
//!
//! Closed meshes: the divergence theorem over signed tetrahedra (one per triangle, apex at the
//! bounding-box centre to keep the sums well conditioned): for a tetrahedron with apex at the
//! origin and corners a, b, c, the volume is V = a.(b x c)/6, the first moment V (a+b+c)/4 and the
//! second moment V/20 (a a' + b b' + c c' + s s') with s = a+b+c.
//!
//! Fallback: a mesh that is open, non-manifold, not consistently wound, or whose signed volume is
//! not positive has no well-defined inside. Its mass properties are then those of its convex hull
//! (parry's quickhull), and the model carries a [`GeometryWarning::MassPropertiesFallback`]
//! naming the reason. The hull over-estimates the volume of concave objects (a mug's hull includes
//! its cavity); a given mass keeps the total mass right and only the distribution is approximate.

use nalgebra::{Matrix3, Point3, Vector3};
use parry3d_f64::transformation::try_convex_hull;
use serde::Serialize;

use super::convert::{from_pv, to_pv};
use super::error::{GeometryError, GeometryWarning};
use super::mesh::{Mesh, corners};

/// Density of water (kg/m^3), assumed when neither mass nor density is given.
pub const DEFAULT_DENSITY: f64 = 1000.0;
/// Relative disagreement allowed between a given mass and density.
pub const MASS_DENSITY_TOLERANCE: f64 = 0.05;

/// How the mass of an object is known.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MassSpec {
    /// Total mass in kg; the density follows from the volume.
    Mass(f64),
    /// Density in kg/m^3; the mass follows from the volume.
    Density(f64),
    /// Both given: they must agree within [`MASS_DENSITY_TOLERANCE`]; the mass is kept.
    MassAndDensity {
        /// Total mass (kg).
        mass: f64,
        /// Density (kg/m^3).
        density: f64,
    },
    /// Neither given: [`DEFAULT_DENSITY`] with a warning.
    Unspecified,
}

impl MassSpec {
    /// (mass, density) for a solid of this volume, plus a warning when the density was assumed.
    pub fn resolve(
        &self,
        volume: f64,
    ) -> Result<(f64, f64, Option<GeometryWarning>), GeometryError> {
        let check_mass = |m: f64| {
            if m.is_finite() && m > 0.0 {
                Ok(m)
            } else {
                Err(GeometryError::InvalidMass(m))
            }
        };
        let check_density = |d: f64| {
            if d.is_finite() && d > 0.0 {
                Ok(d)
            } else {
                Err(GeometryError::InvalidDensity(d))
            }
        };
        match *self {
            MassSpec::Mass(m) => Ok((check_mass(m)?, m / volume, None)),
            MassSpec::Density(d) => Ok((check_density(d)? * volume, d, None)),
            MassSpec::MassAndDensity { mass, density } => {
                let mass = check_mass(mass)?;
                let density = check_density(density)?;
                let implied = density * volume;
                if (implied - mass).abs() > MASS_DENSITY_TOLERANCE * mass {
                    Err(GeometryError::InconsistentMass {
                        mass,
                        density,
                        volume,
                        implied,
                    })
                } else {
                    Ok((mass, mass / volume, None))
                }
            }
            MassSpec::Unspecified => Ok((
                DEFAULT_DENSITY * volume,
                DEFAULT_DENSITY,
                Some(GeometryWarning::DensityAssumed {
                    density: DEFAULT_DENSITY,
                }),
            )),
        }
    }
}

/// Where a model's mass properties come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MassSource {
    /// Closed-form formulas of a primitive.
    Primitive,
    /// Signed-tetrahedron integrals over a closed mesh.
    ClosedMesh,
    /// The convex hull of an open or inconsistent mesh (see the module documentation).
    ConvexHull,
}

/// Volume, mass, centre of mass and inertia about the centre of mass (model axes).
#[derive(Debug, Clone, PartialEq)]
pub struct MassProperties {
    /// Enclosed volume (m^3).
    pub volume: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Density (kg/m^3).
    pub density: f64,
    /// Centre of mass, model frame (m).
    pub centre_of_mass: Point3<f64>,
    /// Inertia tensor about the centre of mass, in the model's axes (kg m^2).
    pub inertia: Matrix3<f64>,
    /// Where mass and density came from.
    pub source: MassSource,
}

/// Unit-density volume integrals of a mesh: volume, centroid, and the second moment about the
/// centroid (integral of r r' over the solid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Integrals {
    pub volume: f64,
    pub centroid: Point3<f64>,
    pub second_moment: Matrix3<f64>,
}

impl Integrals {
    /// Inertia tensor about the centroid for a given density.
    pub fn inertia(&self, density: f64) -> Matrix3<f64> {
        let c = &self.second_moment;
        (Matrix3::identity() * c.trace() - c) * density
    }
}

/// Signed-tetrahedron integrals over every triangle of the mesh (see the module documentation).
pub(crate) fn mesh_integrals(mesh: &Mesh) -> Integrals {
    let (lo, hi) = mesh.bounds();
    let o = nalgebra::center(&lo, &hi);
    let mut vol = 0.0;
    let mut first = Vector3::zeros();
    let mut second = Matrix3::zeros();
    let verts = mesh.vertices();
    for tri in mesh.triangles() {
        let Some([a, b, c]) = corners(verts, tri) else {
            continue;
        };
        let (a, b, c) = (a - o, b - o, c - o);
        let v = a.dot(&b.cross(&c)) / 6.0;
        let s = a + b + c;
        vol += v;
        first += s * (v / 4.0);
        second += (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose())
            * (v / 20.0);
    }
    if vol.abs() < f64::MIN_POSITIVE {
        return Integrals {
            volume: vol,
            centroid: o,
            second_moment: Matrix3::zeros(),
        };
    }
    let cm = first / vol;
    let about_centroid = second - cm * cm.transpose() * vol;
    Integrals {
        volume: vol,
        centroid: o + cm,
        second_moment: about_centroid,
    }
}

/// Why a mesh's own integrals cannot be trusted, if they cannot.
fn fallback_reason(mesh: &Mesh, ig: &Integrals) -> Option<String> {
    let r = mesh.report();
    if r.open_edges > 0 {
        Some(format!(
            "the mesh is open ({} open edges), so it has no inside",
            r.open_edges
        ))
    } else if r.non_manifold_edges > 0 {
        Some(format!(
            "the mesh has {} non-manifold edges",
            r.non_manifold_edges
        ))
    } else if !r.winding_consistent {
        Some("the triangles cannot be wound consistently".to_string())
    } else {
        let (lo, hi) = mesh.bounds();
        let box_volume = (hi - lo).iter().product::<f64>();
        (ig.volume <= 1e-9 * box_volume)
            .then(|| format!("the signed volume {:.3e} m^3 is not positive", ig.volume))
    }
}

/// The convex hull of the mesh's vertices, as a mesh.
pub(crate) fn convex_hull(mesh: &Mesh) -> Result<Mesh, GeometryError> {
    let points: Vec<_> = mesh.vertices().iter().map(to_pv).collect();
    let (hv, ht) = try_convex_hull(&points).map_err(|e| GeometryError::NoVolume {
        reason: format!("convex hull failed: {e:?}"),
    })?;
    let hv: Vec<Point3<f64>> = hv.into_iter().map(from_pv).collect();
    Mesh::new(hv, ht).map_err(|e| GeometryError::NoVolume {
        reason: format!("convex hull unusable: {e}"),
    })
}

/// Mass properties of a mesh, with the convex-hull fallback and its warning (see the module
/// documentation).
pub fn mesh_mass_properties(
    mesh: &Mesh,
    spec: &MassSpec,
) -> Result<(MassProperties, Vec<GeometryWarning>), GeometryError> {
    let mut warnings = Vec::new();
    let mut ig = mesh_integrals(mesh);
    let mut source = MassSource::ClosedMesh;
    if let Some(reason) = fallback_reason(mesh, &ig) {
        let hull = convex_hull(mesh)?;
        ig = mesh_integrals(&hull);
        source = MassSource::ConvexHull;
        warnings.push(GeometryWarning::MassPropertiesFallback {
            reason,
            fallback: "the convex hull".to_string(),
        });
    }
    if !(ig.volume.is_finite() && ig.volume > 0.0) {
        return Err(GeometryError::NoVolume {
            reason: format!("volume {:.3e} m^3", ig.volume),
        });
    }
    let (mass, density, w) = spec.resolve(ig.volume)?;
    warnings.extend(w);
    Ok((
        MassProperties {
            volume: ig.volume,
            mass,
            density,
            centre_of_mass: ig.centroid,
            inertia: ig.inertia(density),
            source,
        },
        warnings,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mass_spec_rules() {
        assert!(matches!(
            MassSpec::Mass(-1.0).resolve(1.0),
            Err(GeometryError::InvalidMass(_))
        ));
        assert!(matches!(
            MassSpec::Density(f64::NAN).resolve(1.0),
            Err(GeometryError::InvalidDensity(_))
        ));
        let (m, d, w) = MassSpec::Density(500.0).resolve(0.002).unwrap();
        assert!((m - 1.0).abs() < 1e-12 && d == 500.0 && w.is_none());
        assert!(
            MassSpec::MassAndDensity {
                mass: 1.0,
                density: 500.0
            }
            .resolve(0.002)
            .is_ok()
        );
        assert!(matches!(
            MassSpec::MassAndDensity {
                mass: 2.0,
                density: 500.0
            }
            .resolve(0.002),
            Err(GeometryError::InconsistentMass { .. })
        ));
        let (_, d, w) = MassSpec::Unspecified.resolve(1.0).unwrap();
        assert_eq!(d, DEFAULT_DENSITY);
        assert!(w.is_some());
    }
}
