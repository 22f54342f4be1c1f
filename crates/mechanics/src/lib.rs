//! Pure mathematics on contacts: friction cones, wrenches, force closure, Ferrari-Canny quality,
//! graspability, force angles, slip models, force distribution and third-finger regrasp. Knows no
//! meshes: callers hand it contacts (points with inward normals).
//!
//! Map:
//! - [`contact`]: [`Contact`], [`PlanarContact`], [`ContactModel`] (frictionless, hard, soft
//!   with the elliptic torsion model), default tangents.
//! - [`cone`], [`wrench`]: linearised cones (Ferrari and Canny's edges) and primitive wrenches
//!   `[f; lambda (p - c) x f]`, in 6-D (spatial) or 3-D (planar) wrench spaces.
//! - [`mod@quality`]: [`quality()`] / [`quality_planar()`]
//!   give rank, force closure, epsilon (L1, L-infinity) and the distance to the hull;
//!   [`is_force_closure`](quality::is_force_closure) and [`epsilon`](quality::epsilon) are the
//!   fast paths. Built on [`support_function`] (support functions), [`epa`] (expanding
//!   polytope) and [`minnorm`] (Wolfe's nearest point).
//! - [`closure`]: Nguyen's two-finger test, and a linear-programme force-closure check.
//! - [`graspability`]: the face-pair limit `|psi| <= 2 atan mu` of Bhola Thapa, "Automatic
//!   Grasping Techniques Used in Robot or Automatic Machine to Grasp Intricate Solid Object",
//!   and the least friction.
//! - [`force_angle`]: Fearing's force angles as the part turns, stick/slip, stable window.
//! - [`slip`]: grip force against translational and rotational slip; the twisting measure.
//! - [`distribution`]: contact forces against an external wrench: optimal SOCP (clarabel) and
//!   Kumar & Waldron's fast method, with their gap.
//! - [`stability`]: Fearing's three conditions, each with its figure (equilibrium residual,
//!   worst cone margin, force closure with the force reserve), and both distributions.
//! - [`regrasp`]: where, in which directions and how hard a third finger restores a planar
//!   two-finger grip.
//! - [`volume`]: the grasp wrench space volume (GraspIt!'s second metric), from the whole hull
//!   that [`epa::hull`] expands.
//! - [`robust`]: the probability of force closure under contact-pose and friction noise (Monte
//!   Carlo, fixed seed), Dex-Net's robust force closure and robust epsilon.
//! - [`quality_json`]: the JSON of `prehensile quality`.
//!
//! Units: SI (metres, newtons, kilograms) wherever a quantity has them; angles in radians.
//! Every fallible entry point returns [`MechanicsError`] naming the contact and field; no input
//! panics, and every iterative method has a cap.

#![warn(missing_docs)]

pub mod closure;
pub mod cone;
pub mod contact;
pub mod distribution;
pub mod epa;
pub mod error;
pub mod force_angle;
pub mod graspability;
mod linalg;
pub mod minnorm;
pub mod quality;
pub mod quality_json;
pub mod regrasp;
pub mod robust;
pub mod slip;
pub mod stability;
pub mod support_function;
pub mod volume;
pub mod wrench;

pub use contact::{Contact, ContactModel, PlanarContact};
pub use error::MechanicsError;
pub use quality::{QualityReport, quality, quality_planar};
pub use wrench::{PlanarQualityParams, QualityParams};
