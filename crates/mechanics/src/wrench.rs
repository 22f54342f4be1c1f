//! Primitive wrenches.
//!
//! The primitive wrench of a cone edge `f` at contact point `p`, about the reference point `c`
//! with torque scale `lambda` (1/length; it makes force and torque commensurable) is
//! `w = [f ; lambda (p - c) x f]`. Spatial grasps live in the 6-D wrench space
//! `(fx, fy, fz, tx, ty, tz)`, planar grasps in the 3-D space `(fx, fy, tz)`: the solvers are
//! generic over the dimension `D`, so planar closed forms are checked as planar problems.

use nalgebra::{Point2, Point3, SVector, Vector2, Vector3};

use super::cone::{cone_edges, planar_cone_edges};
use super::contact::{
    ContactFrame, ContactModel, PlanarFrame, contact_frame, cross2, planar_frame,
    torsion_coefficient,
};
use super::error::MechanicsError;
use super::{Contact, PlanarContact};

/// The most cone edges a contact may have.
pub const MAX_EDGES: usize = 256;

/// Conventions of a 3-D grasp's wrenches.
#[derive(Clone, Debug, PartialEq)]
pub struct QualityParams {
    /// Coulomb friction coefficient (>= 0).
    pub mu: f64,
    /// Edges of each linearised cone, 3..=[`MAX_EDGES`].
    pub edges: usize,
    /// `lambda` in `w = [f; lambda (p - c) x f]`, in 1/length (> 0).
    pub torque_scale: f64,
    /// The reference point `c` of the torques (usually the centre of mass).
    pub center: Point3<f64>,
    /// Contact model.
    pub model: ContactModel,
    /// Contact patch radius (length) for soft contacts.
    pub patch_radius: Option<f64>,
}

impl Default for QualityParams {
    /// Dex-Net's defaults: `mu = 0.5`, 8 edges, `lambda = 1`, torques about the origin, hard.
    fn default() -> Self {
        QualityParams {
            mu: 0.5,
            edges: 8,
            torque_scale: 1.0,
            center: Point3::origin(),
            model: ContactModel::Hard,
            patch_radius: None,
        }
    }
}

/// Conventions of a planar grasp's wrenches (cones are exact: two edges `n +- mu t`).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarQualityParams {
    /// Coulomb friction coefficient (>= 0).
    pub mu: f64,
    /// `lambda` in `w = [f; lambda (p - c) x f]`, in 1/length (> 0).
    pub torque_scale: f64,
    /// The reference point `c` of the torques.
    pub center: Point2<f64>,
    /// `Hard` or `Frictionless` (soft contacts are spatial only).
    pub model: ContactModel,
}

impl Default for PlanarQualityParams {
    fn default() -> Self {
        PlanarQualityParams {
            mu: 0.5,
            torque_scale: 1.0,
            center: Point2::origin(),
            model: ContactModel::Hard,
        }
    }
}

/// The primitive wrenches of a grasp, grouped by contact.
#[derive(Clone, Debug, PartialEq)]
pub struct WrenchSet<const D: usize> {
    wrenches: Vec<SVector<f64, D>>,
    /// Contact `i` owns `wrenches[starts[i]..starts[i + 1]]`.
    starts: Vec<usize>,
}

impl<const D: usize> WrenchSet<D> {
    /// A set from per-contact groups of wrenches (each group one contact).
    pub fn from_groups(groups: Vec<Vec<SVector<f64, D>>>) -> WrenchSet<D> {
        let mut wrenches = Vec::new();
        let mut starts = vec![0];
        for g in groups {
            wrenches.extend(g);
            starts.push(wrenches.len());
        }
        WrenchSet { wrenches, starts }
    }

    /// Every primitive wrench, contact by contact.
    pub fn wrenches(&self) -> &[SVector<f64, D>] {
        &self.wrenches
    }

    /// The number of contacts.
    pub fn contacts(&self) -> usize {
        self.starts.len().saturating_sub(1)
    }

    /// The wrenches of contact `i` (empty when out of range).
    pub fn group(&self, i: usize) -> &[SVector<f64, D>] {
        match (self.starts.get(i), self.starts.get(i + 1)) {
            (Some(&a), Some(&b)) => self.wrenches.get(a..b).unwrap_or(&[]),
            _ => &[],
        }
    }

    /// The groups, contact by contact.
    pub fn groups(&self) -> impl Iterator<Item = &[SVector<f64, D>]> {
        (0..self.contacts()).map(move |i| self.group(i))
    }

    /// True when there are no wrenches at all.
    pub fn is_empty(&self) -> bool {
        self.wrenches.is_empty()
    }
}

/// Which cone edges each contact contributes, in its own frame, before the torque is taken.
pub(crate) struct ContactEdges {
    /// Forces of the edges (world frame).
    pub forces: Vec<Vector3<f64>>,
    /// Torsion about the normal carried by each edge (soft fingers), as a signed length `gamma`:
    /// the torque is `gamma n` per unit normal force.
    pub torsion: Vec<f64>,
}

/// The edges of one 3-D contact under `params` (see [`cone`](super::cone)).
pub(crate) fn contact_edges(frame: &ContactFrame, params: &QualityParams) -> ContactEdges {
    let mu = params.mu;
    match params.model {
        ContactModel::Frictionless => ContactEdges {
            forces: vec![frame.normal],
            torsion: vec![0.0],
        },
        // Without friction every edge collapses onto the normal: keep one copy.
        ContactModel::Hard if mu == 0.0 => ContactEdges {
            forces: vec![frame.normal],
            torsion: vec![0.0],
        },
        ContactModel::Hard => {
            let forces = cone_edges(frame, mu, params.edges);
            let torsion = vec![0.0; forces.len()];
            ContactEdges { forces, torsion }
        }
        ContactModel::Soft => {
            let gamma = torsion_coefficient(mu, params.patch_radius.unwrap_or(0.0));
            let mut forces = if mu == 0.0 {
                vec![frame.normal]
            } else {
                cone_edges(frame, mu, params.edges)
            };
            let mut torsion = vec![0.0; forces.len()];
            if gamma > 0.0 {
                forces.push(frame.normal);
                torsion.push(gamma);
                forces.push(frame.normal);
                torsion.push(-gamma);
            }
            ContactEdges { forces, torsion }
        }
    }
}

/// Checks what spatial and planar parameters share: friction, torque scale and the reference
/// point.
fn check_shared(mu: f64, torque_scale: f64, center: &[f64]) -> Result<(), MechanicsError> {
    super::error::non_negative("mu", mu)?;
    super::error::positive("torque_scale", torque_scale)?;
    if !center.iter().all(|v| v.is_finite()) {
        return Err(MechanicsError::parameter(
            "center",
            "coordinates must be finite numbers",
        ));
    }
    Ok(())
}

/// Checks the grasp-wide parameters shared by both dimensions.
pub(crate) fn check_params(params: &QualityParams) -> Result<(), MechanicsError> {
    check_shared(
        params.mu,
        params.torque_scale,
        params.center.coords.as_slice(),
    )?;
    if !(3..=MAX_EDGES).contains(&params.edges) {
        return Err(MechanicsError::parameter(
            "edges",
            format!("must be between 3 and {}, got {}", MAX_EDGES, params.edges),
        ));
    }
    match (params.model, params.patch_radius) {
        (ContactModel::Soft, None) => Err(MechanicsError::parameter(
            "patch_radius",
            "a soft contact needs the contact patch radius (metres)",
        )),
        (_, Some(a)) => super::error::positive("patch_radius", a).map(|_| ()),
        _ => Ok(()),
    }
}

/// The validated frames of a 3-D grasp.
pub fn contact_frames(contacts: &[Contact]) -> Result<Vec<ContactFrame>, MechanicsError> {
    frames_of(contacts, contact_frame)
}

/// Each contact's frame, numbered from 0 for the errors; a grasp needs at least one contact.
fn frames_of<C, F>(
    contacts: &[C],
    frame: fn(usize, &C) -> Result<F, MechanicsError>,
) -> Result<Vec<F>, MechanicsError> {
    if contacts.is_empty() {
        return Err(MechanicsError::NoContacts);
    }
    contacts
        .iter()
        .enumerate()
        .map(|(i, c)| frame(i, c))
        .collect()
}

/// The primitive wrenches of a 3-D grasp (6-D wrench space).
pub fn primitive_wrenches(
    contacts: &[Contact],
    params: &QualityParams,
) -> Result<WrenchSet<6>, MechanicsError> {
    check_params(params)?;
    let frames = contact_frames(contacts)?;
    Ok(wrenches_from_frames(&frames, params))
}

/// The primitive wrenches of already validated frames.
pub(crate) fn wrenches_from_frames(
    frames: &[ContactFrame],
    params: &QualityParams,
) -> WrenchSet<6> {
    let lambda = params.torque_scale;
    let groups = frames
        .iter()
        .map(|f| {
            let r = (f.point - params.center) * lambda;
            let edges = contact_edges(f, params);
            edges
                .forces
                .iter()
                .zip(&edges.torsion)
                .map(|(force, &gamma)| {
                    let tau = r.cross(force) + f.normal * (gamma * lambda);
                    SVector::<f64, 6>::new(force.x, force.y, force.z, tau.x, tau.y, tau.z)
                })
                .collect()
        })
        .collect();
    WrenchSet::from_groups(groups)
}

/// The validated frames of a planar grasp.
pub fn planar_frames(contacts: &[PlanarContact]) -> Result<Vec<PlanarFrame>, MechanicsError> {
    frames_of(contacts, planar_frame)
}

/// Checks planar parameters.
pub(crate) fn check_planar_params(params: &PlanarQualityParams) -> Result<(), MechanicsError> {
    check_shared(
        params.mu,
        params.torque_scale,
        params.center.coords.as_slice(),
    )?;
    if params.model == ContactModel::Soft {
        return Err(MechanicsError::parameter(
            "contact",
            "soft contacts (torsion about the normal) exist only in 3-D grasps",
        ));
    }
    Ok(())
}

/// The primitive wrenches of a planar grasp (3-D wrench space `(fx, fy, tz)`).
pub fn planar_wrenches(
    contacts: &[PlanarContact],
    params: &PlanarQualityParams,
) -> Result<WrenchSet<3>, MechanicsError> {
    check_planar_params(params)?;
    let frames = planar_frames(contacts)?;
    Ok(planar_wrenches_from_frames(&frames, params))
}

pub(crate) fn planar_wrenches_from_frames(
    frames: &[PlanarFrame],
    params: &PlanarQualityParams,
) -> WrenchSet<3> {
    let lambda = params.torque_scale;
    let groups = frames
        .iter()
        .map(|f| {
            let r: Vector2<f64> = (f.point - params.center) * lambda;
            let forces: Vec<Vector2<f64>> =
                if params.model == ContactModel::Frictionless || params.mu == 0.0 {
                    vec![f.normal]
                } else {
                    planar_cone_edges(f, params.mu).to_vec()
                };
            forces
                .iter()
                .map(|force| SVector::<f64, 3>::new(force.x, force.y, cross2(&r, force)))
                .collect()
        })
        .collect();
    WrenchSet::from_groups(groups)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point2, Point3};

    #[test]
    fn planar_antipodal_wrenches() {
        let a = 2.0;
        let contacts = [
            PlanarContact::new(Point2::new(a, 0.0), Vector2::new(-1.0, 0.0)),
            PlanarContact::new(Point2::new(-a, 0.0), Vector2::new(1.0, 0.0)),
        ];
        let params = PlanarQualityParams {
            mu: 0.5,
            torque_scale: 1.0 / a,
            ..PlanarQualityParams::default()
        };
        let ws = planar_wrenches(&contacts, &params).unwrap();
        assert_eq!(ws.contacts(), 2);
        // Edge n - mu t with n = -x, t = rot90(n) = -y: (-1, 0.5), torque (1/a) (a * 0.5) = 0.5.
        let w = ws.group(0)[0];
        assert!((w - SVector::<f64, 3>::new(-1.0, 0.5, 0.5)).norm() < 1e-15);
    }

    #[test]
    fn soft_contacts_add_torsion_edges() {
        let params = QualityParams {
            model: ContactModel::Soft,
            patch_radius: Some(0.01),
            ..QualityParams::default()
        };
        let c = [Contact::new(Point3::new(0.0, 0.0, 1.0), -Vector3::z())];
        let ws = primitive_wrenches(&c, &params).unwrap();
        assert_eq!(ws.group(0).len(), params.edges + 2);
        let gamma = torsion_coefficient(0.5, 0.01);
        let last = ws.group(0)[params.edges + 1];
        // Torsion -gamma about n = -z is +gamma about z; the contact is on the z axis.
        assert!((last[5] - gamma).abs() < 1e-15);
        let missing = QualityParams {
            model: ContactModel::Soft,
            ..QualityParams::default()
        };
        assert!(matches!(
            primitive_wrenches(&c, &missing),
            Err(MechanicsError::Parameter {
                field: "patch_radius",
                ..
            })
        ));
    }

    #[test]
    fn parameters_are_checked() {
        let c = [Contact::new(Point3::origin(), Vector3::z())];
        let bad_mu = QualityParams {
            mu: -0.1,
            ..QualityParams::default()
        };
        assert!(matches!(
            primitive_wrenches(&c, &bad_mu),
            Err(MechanicsError::Parameter { field: "mu", .. })
        ));
        let bad_edges = QualityParams {
            edges: 2,
            ..QualityParams::default()
        };
        assert!(primitive_wrenches(&c, &bad_edges).is_err());
        assert_eq!(
            primitive_wrenches(&[], &QualityParams::default()),
            Err(MechanicsError::NoContacts)
        );
    }
}
