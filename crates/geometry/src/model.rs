//! The object model: a primitive or a mesh, with its mass properties, principal box, shape class
//! and the exact surface used for ray casts and collision queries.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::math::Pose;
use parry3d_f64::shape::SharedShape;
use serde::Serialize;

use super::cache::QueryCache;
use super::classify::{ClassScore, Classification, ShapeClass, classify};
use super::convert::{to_pose, to_pv};
use super::error::{GeometryError, GeometryWarning};
use super::facets::{Facet, FacetParams, facets_with};
use super::frame::{BoxFacts, OrientedBox, box_along, principal_box};
use super::io::read_mesh_file;
use super::mass::{MassProperties, MassSource, MassSpec, mesh_mass_properties};
use super::mesh::Mesh;
use super::primitive::Primitive;
use super::resting::{RestingPose, resting_poses};
use super::sampling::surface_samples;

/// Largest extent (m) above which a mesh's scale is suspect.
pub const MAX_PLAUSIBLE_EXTENT: f64 = 5.0;
/// Largest extent (m) below which a mesh's scale is suspect.
pub const MIN_PLAUSIBLE_EXTENT: f64 = 0.001;
/// Surface samples used by the shape classifier.
pub const CLASSIFIER_SAMPLES: usize = 1024;

/// Where a model came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ModelSource {
    /// A primitive shape.
    Primitive {
        /// The shape.
        primitive: Primitive,
    },
    /// A mesh, from a file or built in memory.
    Mesh {
        /// The file, if read from one.
        path: Option<PathBuf>,
        /// Metres per file unit.
        scale: f64,
    },
}

/// A solid object ready for the planner's geometric queries. Units: metres, kilograms, model frame.
#[derive(Debug, Clone)]
pub struct ObjectModel {
    source: ModelSource,
    mesh: Mesh,
    exact: SharedShape,
    /// Pose of `exact` in the model frame.
    exact_pose: Isometry3<f64>,
    /// The rigid motion applied since the model was made (its canonical frame in the world).
    moved: Isometry3<f64>,
    mass: MassProperties,
    obb: OrientedBox,
    classification: Classification,
    warnings: Vec<GeometryWarning>,
    /// Answers to costly queries asked of this model (empty in a clone).
    queries: QueryCache,
}

/// Plain, serialisable facts about an object, for rules and reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObjectFacts {
    /// The shape class.
    pub class: ShapeClass,
    /// Fit score of `class` in [0, 1].
    pub score: f64,
    /// The other classes, best first.
    pub runner_up: Vec<ClassScore>,
    /// Oriented-box side lengths, longest first (m).
    pub extents: [f64; 3],
    /// Longest extent of the principal box (m).
    pub length: f64,
    /// Middle extent (m).
    pub width: f64,
    /// Shortest extent (m).
    pub thickness: f64,
    /// For round classes (cylinder, disk, sphere).
    pub diameter: Option<f64>,
    /// Enclosed volume (m^3).
    pub volume: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Density (kg/m^3).
    pub density: f64,
    /// Centre of mass, model frame (m).
    pub centre_of_mass: [f64; 3],
    /// Unit principal axes (rows), in the order of `extents`.
    pub principal_axes: [[f64; 3]; 3],
    /// Moments of inertia about the principal axes through the centre of mass (kg m^2).
    pub principal_moments: [f64; 3],
    /// The principal box.
    pub oriented_box: BoxFacts,
    /// Whether the mesh is closed.
    pub watertight: bool,
    /// Connected pieces of the mesh.
    pub bodies: usize,
    /// Triangles of the mesh.
    pub triangles: usize,
    /// Where mass and density came from.
    pub mass_source: MassSource,
    /// Where the model came from.
    pub source: ModelSource,
    /// Human-readable warnings.
    pub warnings: Vec<String>,
}

impl ObjectModel {
    /// A model of a primitive: exact mass properties and surface, tessellated for facets.
    pub fn from_primitive(p: Primitive, spec: MassSpec) -> Result<ObjectModel, GeometryError> {
        p.validate()?;
        let volume = p.volume();
        let (mass, density, w) = spec.resolve(volume)?;
        let (v, t) = p.tessellate();
        let mesh = Mesh::new(v, t)?;
        let props = MassProperties {
            volume,
            mass,
            density,
            centre_of_mass: p.centre_of_mass(),
            inertia: p.inertia(mass),
            source: MassSource::Primitive,
        };
        // The frame axes are principal; the exact extents come from the primitive itself.
        let ext = p.extents();
        let corners: Vec<Point3<f64>> = (0..8)
            .map(|i| {
                Point3::new(
                    if i & 1 == 0 { -0.5 } else { 0.5 } * ext[0],
                    if i & 2 == 0 { -0.5 } else { 0.5 } * ext[1],
                    if i & 4 == 0 { -0.5 } else { 0.5 } * ext[2],
                )
            })
            .collect();
        let obb = box_along(
            &[
                nalgebra::Vector3::x(),
                nalgebra::Vector3::y(),
                nalgebra::Vector3::z(),
            ],
            &corners,
        );
        let (shape, pose) = p.parry_shape();
        let samples = surface_samples(&mesh, CLASSIFIER_SAMPLES);
        let classification = classify(&obb, volume, &samples);
        Ok(ObjectModel {
            source: ModelSource::Primitive { primitive: p },
            mesh,
            exact: shape,
            exact_pose: from_pose(&pose),
            moved: Isometry3::identity(),
            mass: props,
            obb,
            classification,
            warnings: w.into_iter().collect(),
            queries: QueryCache::default(),
        })
    }

    /// Loads a mesh file (OBJ, STL or PLY) with `scale` metres per file unit.
    pub fn from_mesh_file(
        path: impl AsRef<Path>,
        scale: f64,
        spec: MassSpec,
    ) -> Result<ObjectModel, GeometryError> {
        let path = path.as_ref();
        check_scale(scale)?;
        let (v, t) = read_mesh_file(path)?;
        let mesh = Mesh::new(v, t).map_err(|source| GeometryError::Mesh {
            path: path.to_path_buf(),
            source,
        })?;
        Self::build_from_mesh(mesh, scale, Some(path.to_path_buf()), spec)
    }

    /// A model from raw vertices (file units) and triangles, `scale` metres per unit.
    pub fn from_raw(
        vertices: Vec<Point3<f64>>,
        triangles: Vec<[u32; 3]>,
        scale: f64,
        spec: MassSpec,
    ) -> Result<ObjectModel, GeometryError> {
        check_scale(scale)?;
        let mesh = Mesh::new(vertices, triangles)?;
        Self::build_from_mesh(mesh, scale, None, spec)
    }

    /// A model from a mesh already in metres.
    pub fn from_mesh(mesh: Mesh, spec: MassSpec) -> Result<ObjectModel, GeometryError> {
        Self::build_from_mesh(mesh, 1.0, None, spec)
    }

    fn build_from_mesh(
        mesh: Mesh,
        scale: f64,
        path: Option<PathBuf>,
        spec: MassSpec,
    ) -> Result<ObjectModel, GeometryError> {
        let mut mesh = if scale == 1.0 {
            mesh
        } else {
            mesh.scaled(scale)
        };
        let (lo, hi) = mesh.bounds();
        let largest = (hi - lo).max();
        if let Some(w) = size_warning(largest, scale) {
            mesh.push_warning(w);
        }
        let (props, mass_warnings) = mesh_mass_properties(&mesh, &spec)?;
        let obb = principal_box(&props.inertia, mesh.vertices());
        let samples = surface_samples(&mesh, CLASSIFIER_SAMPLES);
        let classification = classify(&obb, props.volume, &samples);
        let points: Vec<_> = mesh.vertices().iter().map(to_pv).collect();
        let exact = SharedShape::trimesh(points, mesh.triangles().to_vec()).map_err(|e| {
            GeometryError::NoVolume {
                reason: format!("cannot build the collision mesh: {e:?}"),
            }
        })?;
        let mut warnings = mesh.warnings().to_vec();
        warnings.extend(mass_warnings);
        Ok(ObjectModel {
            source: ModelSource::Mesh { path, scale },
            mesh,
            exact,
            exact_pose: Isometry3::identity(),
            moved: Isometry3::identity(),
            mass: props,
            obb,
            classification,
            warnings,
            queries: QueryCache::default(),
        })
    }

    /// The same object moved rigidly: every property is carried along (the class is unchanged).
    /// A primitive model keeps its [`Primitive`] as its source, but its surface, mesh and mass
    /// properties are no longer in the primitive's canonical frame.
    pub fn transformed(&self, iso: &Isometry3<f64>) -> ObjectModel {
        let mut m = self.clone();
        m.mesh = self.mesh.transformed(iso);
        m.exact_pose = iso * self.exact_pose;
        m.moved = iso * self.moved;
        let r = iso.rotation.to_rotation_matrix();
        m.mass.centre_of_mass = iso * self.mass.centre_of_mass;
        m.mass.inertia = r.matrix() * self.mass.inertia * r.matrix().transpose();
        m.obb.centre = iso * self.obb.centre;
        m.obb.axes = self.obb.axes.map(|a| r * a);
        m
    }

    /// Where the model came from.
    pub fn source(&self) -> &ModelSource {
        &self.source
    }

    /// The primitive this model was made from, if any.
    pub fn primitive(&self) -> Option<Primitive> {
        match &self.source {
            ModelSource::Primitive { primitive } => Some(*primitive),
            ModelSource::Mesh { .. } => None,
        }
    }

    /// The same object turned about the world's fixed x (`roll`), then y (`pitch`), then z
    /// (`yaw`) axes, as URDF's `rpy`, then moved by `at` (radians, metres).
    pub fn posed(&self, roll: f64, pitch: f64, yaw: f64, at: [f64; 3]) -> ObjectModel {
        self.transformed(&Isometry3::from_parts(
            nalgebra::Translation3::new(at[0], at[1], at[2]),
            nalgebra::UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        ))
    }

    /// The rigid motion from the source's own coordinates (a mesh file's, after `scale`; a
    /// primitive's canonical frame, centred, axis along z) to the model frame: every
    /// [`ObjectModel::transformed`], [`ObjectModel::posed`] and resting pose applied since.
    pub fn placement(&self) -> Isometry3<f64> {
        self.moved
    }

    /// The stable resting poses of the object on a horizontal support, most probable first
    /// (see [`super::resting`]); each pose's transform moves this model (its current frame).
    pub fn resting_poses(&self) -> Result<Vec<RestingPose>, GeometryError> {
        resting_poses(&self.mesh, &self.mass.centre_of_mass)
    }

    /// The stable resting poses as motions from the source's own coordinates (see
    /// [`ObjectModel::placement`]) rather than from the model's current frame, with each face's
    /// normal in the source's frame: each can replace the problem's `pose`.
    pub fn resting_poses_from_source(&self) -> Result<Vec<RestingPose>, GeometryError> {
        let from = self.moved;
        let back = from.rotation.inverse();
        Ok(self
            .resting_poses()?
            .into_iter()
            .map(|mut p| {
                p.transform *= from;
                let n = back * Vector3::from(p.normal);
                p.normal = [n.x, n.y, n.z];
                p
            })
            .collect())
    }

    /// The primitive's axis (its canonical z) where the model now stands.
    pub fn primitive_axis(&self) -> Vector3<f64> {
        self.moved.rotation * Vector3::z()
    }

    /// The mesh (for primitives, their tessellation).
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// Volume, mass, centre of mass and inertia.
    pub fn mass_properties(&self) -> &MassProperties {
        &self.mass
    }

    /// The principal-axes box.
    pub fn oriented_box(&self) -> &OrientedBox {
        &self.obb
    }

    /// The shape class and its scores.
    pub fn classification(&self) -> &Classification {
        &self.classification
    }

    /// What was repaired or assumed while building the model.
    pub fn warnings(&self) -> &[GeometryWarning] {
        &self.warnings
    }

    pub(crate) fn queries(&self) -> &QueryCache {
        &self.queries
    }

    /// How many answers to costly queries (gripper face-pair searches, one per distinct set of
    /// parameters) this model keeps for the next asker.
    pub fn kept_answers(&self) -> usize {
        self.queries.len()
    }

    /// The exact surface (the primitive itself, or the mesh) and its pose, in parry's types.
    pub(crate) fn exact_shape(&self) -> (&SharedShape, Pose) {
        (&self.exact, to_pose(&self.exact_pose))
    }

    /// Planar facets of the model's mesh (see [`super::facets::facets`]); `angle_tolerance` in radians.
    /// Primitives use their tessellation: a box gives 6, a cylinder 2 caps and
    /// [`super::primitive::SEGMENTS`] side strips.
    /// A scanned mesh's noisy sides are merged into the faces a person sees
    /// ([`FacetParams::for_mesh`]); a primitive's tessellation is exact.
    pub fn facets(&self, angle_tolerance: f64) -> Vec<Facet> {
        facets_with(&self.mesh, &self.facet_params(angle_tolerance, 0.0))
    }

    /// How this model's facets grow: the exact rule for a primitive, [`FacetParams::for_mesh`]
    /// for a mesh.
    pub fn facet_params(&self, angle_tolerance: f64, min_area: f64) -> FacetParams {
        match self.source {
            ModelSource::Primitive { .. } => FacetParams::exact(angle_tolerance, min_area),
            ModelSource::Mesh { .. } => {
                FacetParams::for_mesh(&self.mesh, angle_tolerance, min_area)
            }
        }
    }

    /// The plain facts about this object.
    pub fn facts(&self) -> ObjectFacts {
        let c = &self.classification;
        let axes = self.obb.axes;
        let moments = axes.map(|a| (a.transpose() * self.mass.inertia * a)[(0, 0)]);
        let com = self.mass.centre_of_mass;
        let r = self.mesh.report();
        ObjectFacts {
            class: c.class,
            score: c.score,
            runner_up: c.runner_up.clone(),
            extents: self.obb.extents,
            length: self.obb.extents[0],
            width: self.obb.extents[1],
            thickness: self.obb.extents[2],
            diameter: c.diameter,
            volume: self.mass.volume,
            mass: self.mass.mass,
            density: self.mass.density,
            centre_of_mass: [com.x, com.y, com.z],
            principal_axes: axes.map(|a| [a.x, a.y, a.z]),
            principal_moments: moments,
            oriented_box: self.obb.facts(),
            watertight: r.watertight,
            bodies: r.bodies,
            triangles: self.mesh.triangles().len(),
            mass_source: self.mass.source,
            source: self.source.clone(),
            warnings: self.warnings.iter().map(|w| w.to_string()).collect(),
        }
    }
}

fn from_pose(p: &Pose) -> Isometry3<f64> {
    let q = p.rotation;
    Isometry3::from_parts(
        nalgebra::Translation3::new(p.translation.x, p.translation.y, p.translation.z),
        nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z)),
    )
}

fn check_scale(scale: f64) -> Result<(), GeometryError> {
    if scale.is_finite() && scale > 0.0 {
        Ok(())
    } else {
        Err(GeometryError::InvalidScale(scale))
    }
}

/// A warning when the largest extent is implausible, with the unit that would make it plausible.
fn size_warning(largest: f64, scale: f64) -> Option<GeometryWarning> {
    if (MIN_PLAUSIBLE_EXTENT..=MAX_PLAUSIBLE_EXTENT).contains(&largest) {
        return None;
    }
    let raw = largest / scale;
    let units = [
        ("1 mm", 0.001),
        ("1 cm", 0.01),
        ("1 in", 0.0254),
        ("1 m", 1.0),
    ];
    let hint = units
        .iter()
        .find(|(_, s)| (0.01..=1.0).contains(&(raw * s)) && (*s - scale).abs() > 1e-12)
        .map(|(name, s)| {
            format!(
                "did you mean scale {name}? (that makes it {:.3} m)",
                raw * s
            )
        })
        .unwrap_or_else(|| "check the unit scale of the file".to_string());
    Some(GeometryWarning::AbsurdSize {
        largest_extent_m: largest,
        scale,
        hint,
    })
}
