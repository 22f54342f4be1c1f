//! Object models (primitives and meshes), mesh I/O and validation, mass properties, principal
//! axes and oriented box, shape classes, planar facets, face pairs, antipodal pairs and collision
//! queries. The only module that uses parry; its glam types never leave this module. Units are SI
//! (metres, kilograms, radians); points and vectors are nalgebra's, in the model's frame.
//!
//! The planner's path through it (the gripping-position strategy of Bhola Thapa, "Automatic
//! Grasping Techniques Used in Robot or Automatic Machine to Grasp Intricate Solid Object"):
//! 1. [`ObjectModel::from_primitive`] or [`ObjectModel::from_mesh_file`] (warnings on the model),
//!    then [`ObjectModel::facts`] for the rules (class, score, dimensions, mass, ...).
//! 2. Step 1.1: [`ObjectModel::face_pairs`] (flat faces, [`FacePairParams::for_gripper`] gives
//!    psi < 2 atan mu) and [`antipodal_pairs`] (curved surfaces, cone half-angle atan mu).
//! 3. Step 1.2: [`approach_directions`] around each closing direction.
//! 4. Step 1.3: [`FacePair::grip_point`] (closest to the centre of mass, pad margin from
//!    [`ParallelJaw::pad_margin`]), [`FacePair::grip_pose`], and [`interference`] with
//!    [`ParallelJaw::clearance_for`] the pair's psi.
//! 5. Step 3: [`sweep_approach`] from a standoff against a [`Scene`].
//!
//! For three-finger hands, [`contact_triples`] returns contacts for the mechanics layer to rank.
//! Nothing here depends on `mechanics`: friction enters only as the angles passed in.

#![warn(missing_docs)]

mod cache;
mod convert;

pub mod antipodal;
pub mod approach;

pub mod classify;
pub mod error;
pub mod facets;
pub mod frame;
pub mod gripper;
pub mod io;
pub mod mass;
pub mod mesh;
pub mod model;
pub mod pairs;
pub mod ply;
pub mod primitive;
pub mod resting;
pub mod sampling;
pub mod scene;
pub mod silhouette;
pub mod triples;

pub use antipodal::{AntipodalPair, AntipodalParams, antipodal_pairs, antipodal_through};
pub use approach::{approach_directions, approach_directions_every};
pub use classify::{ClassScore, Classification, ShapeClass};
pub use error::{GeometryError, GeometryWarning, MeshError, ParseError, PlyError};
pub use facets::{
    Facet, FacetParams, SCAN_NOISE_ANGLE, SCAN_PLANE_SHARE, SCAN_ROUGH_SHARE, facets,
    facets_min_area, facets_with, rough_share,
};
pub use frame::{BoxFacts, OrientedBox};
pub use gripper::{
    CONTACT_TOLERANCE, GripPose, GripperPart, Interference, ParallelJaw, PlacedBox, interference,
    interfering_parts,
};
pub use io::MeshFormat;
pub use mass::{MassProperties, MassSource, MassSpec};
pub use mesh::{Mesh, MeshReport, RawMesh};
pub use model::{ModelSource, ObjectFacts, ObjectModel};
pub use pairs::{
    FacePair, FacePairParams, FacePairSearch, GripPoint, MAX_PAIR_FACETS, PadContact, PairCensus,
    PairRejection, RejectedPair, face_pair_search, face_pairs, gripper_face_pairs,
    min_pad_facet_area,
};
pub use primitive::Primitive;
pub use resting::{HULL_FACE_TOLERANCE, HULL_PLANE_TOLERANCE, RestingPose, resting_poses};
pub use sampling::{SurfaceSample, surface_samples};
pub use scene::{
    Obstacle, ObstacleShape, Scene, SweepOutcome, SweepParams, SweepTarget, sweep_approach,
    sweep_scene,
};
pub use silhouette::silhouette;
pub use triples::{ContactTriple, SurfaceContact, TripleParams, contact_triples};
