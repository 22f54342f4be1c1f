//! The grasp wrench space volume (GraspIt!'s second metric) against hand-derived closed forms,
//! its scaling laws and its invariance under rigid motion.

use nalgebra::{Point2, Point3, Rotation3, SVector, Vector2, Vector3};
use prehensile::mechanics::contact::ContactModel;
use prehensile::mechanics::volume::{hull_volume, volume_l1};
use prehensile::mechanics::wrench::{planar_wrenches, primitive_wrenches};
use prehensile::mechanics::{Contact, PlanarContact, PlanarQualityParams, QualityParams};

fn close(got: f64, want: f64, rel: f64, what: &str) {
    assert!(
        (got - want).abs() <= rel * want.abs(),
        "{what}: got {got}, want {want} (relative tolerance {rel})"
    );
}

#[test]
fn planar_antipodal_pair_is_eight_mu_squared_over_three() {
    // DOMAIN.md 4: contacts at (+-a, 0), lambda = 1/a: the four planar wrenches
    // (-+1, +-mu, +-mu) span a tetrahedron of volume 8 mu^2 / 3 in (fx, fy, tz).
    for mu in [0.2, 0.5, 1.0] {
        for a in [0.5, 1.0, 3.0] {
            let contacts = [
                PlanarContact::new(Point2::new(a, 0.0), Vector2::new(-1.0, 0.0)),
                PlanarContact::new(Point2::new(-a, 0.0), Vector2::new(1.0, 0.0)),
            ];
            let params = PlanarQualityParams {
                mu,
                torque_scale: 1.0 / a,
                ..PlanarQualityParams::default()
            };
            let v = volume_l1(&planar_wrenches(&contacts, &params).unwrap());
            assert_eq!(v.status, "converged");
            assert_eq!(v.vertices, 4);
            close(v.volume, 8.0 * mu * mu / 3.0, 1e-12, "planar pair");
        }
    }
}

fn axis<const D: usize>(k: usize, s: f64) -> SVector<f64, D> {
    let mut e = SVector::<f64, D>::zeros();
    e[k] = s;
    e
}

#[test]
fn six_dimensional_cube_and_cross_polytope() {
    let mut cube = Vec::new();
    for bits in 0..64u32 {
        let mut v = SVector::<f64, 6>::zeros();
        for k in 0..6 {
            v[k] = if bits >> k & 1 == 1 { 1.0 } else { -1.0 };
        }
        cube.push(v);
    }
    let v = hull_volume(&cube);
    assert_eq!(v.status, "converged");
    close(v.volume, 64.0, 1e-9, "[-1, 1]^6");
    let cross: Vec<SVector<f64, 6>> = (0..6).flat_map(|k| [axis(k, 1.0), axis(k, -1.0)]).collect();
    // conv(+-e_k): 2^6 / 6!.
    close(
        hull_volume(&cross).volume,
        64.0 / 720.0,
        1e-12,
        "cross-polytope",
    );
}

fn twelve_offset_contacts() -> Vec<Contact> {
    let mut c = Vec::new();
    for k in 0..3 {
        for s in [1.0, -1.0] {
            for o in [0.5, -0.5] {
                let mut p = Vector3::zeros();
                p[k] = s;
                let n = -p;
                p[(k + 1) % 3] = o;
                c.push(Contact::new(Point3::from(p), n));
            }
        }
    }
    c
}

#[test]
fn frictionless_cube_with_twelve_contacts() {
    // The x faces' wrenches are (-+1, 0, 0, 0, 0, +-1/2): a 2 x 1 rectangle in the (fx, tz)
    // plane; the y and z faces give the same in (fy, tx) and (fz, ty). The hull is the free sum
    // of three rectangles of area 2, whose volume is 2^3 (2!)^3 / 6! = 4/45.
    let params = QualityParams {
        mu: 0.0,
        model: ContactModel::Frictionless,
        ..QualityParams::default()
    };
    let set = primitive_wrenches(&twelve_offset_contacts(), &params).unwrap();
    let v = volume_l1(&set);
    assert_eq!(v.status, "converged");
    assert_eq!(v.vertices, 12);
    close(v.volume, 4.0 / 45.0, 1e-12, "twelve contacts");
    // Doubling the torque scale stretches the three torque axes: volume times 2^3.
    let doubled = QualityParams {
        torque_scale: 2.0,
        ..params.clone()
    };
    let v2 = volume_l1(&primitive_wrenches(&twelve_offset_contacts(), &doubled).unwrap());
    close(v2.volume, 8.0 * 4.0 / 45.0, 1e-12, "torque scale 2");
}

fn three_soft_fingers() -> (Vec<Contact>, QualityParams) {
    let contacts = (0..3)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 3.0 + 0.3;
            let p = Point3::new(0.04 * t.cos(), 0.04 * t.sin(), 0.01 * k as f64);
            let n = Vector3::new(-t.cos(), -t.sin(), 0.1 * (k as f64 - 1.0));
            Contact::new(p, n).with_tangent(Vector3::z())
        })
        .collect();
    let params = QualityParams {
        mu: 0.6,
        edges: 6,
        torque_scale: 25.0,
        center: Point3::new(0.001, -0.002, 0.003),
        model: ContactModel::Soft,
        patch_radius: Some(0.005),
    };
    (contacts, params)
}

#[test]
fn wrenches_scaled_by_s_scale_the_volume_by_s_to_the_sixth() {
    let (contacts, params) = three_soft_fingers();
    let set = primitive_wrenches(&contacts, &params).unwrap();
    let v = volume_l1(&set);
    assert_eq!(v.status, "converged");
    assert!(v.volume > 0.0);
    for s in [0.5, 3.0] {
        let scaled: Vec<SVector<f64, 6>> = set.wrenches().iter().map(|w| w * s).collect();
        close(
            hull_volume(&scaled).volume,
            v.volume * s.powi(6),
            1e-9,
            "s^6",
        );
    }
}

#[test]
fn a_rigid_motion_of_the_grasp_keeps_the_volume() {
    let (contacts, params) = three_soft_fingers();
    let v = volume_l1(&primitive_wrenches(&contacts, &params).unwrap()).volume;
    for (axis, angle, shift) in [
        (
            Vector3::new(1.0, 2.0, 3.0),
            0.7,
            Vector3::new(0.1, -0.2, 0.05),
        ),
        (
            Vector3::new(-1.0, 0.0, 0.5),
            2.5,
            Vector3::new(-1.0, 0.0, 3.0),
        ),
    ] {
        let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
        let moved: Vec<Contact> = contacts
            .iter()
            .map(|c| {
                Contact::new(r * c.point + shift, r * c.normal)
                    .with_tangent(r * c.tangent.unwrap_or_else(Vector3::z))
            })
            .collect();
        let p = QualityParams {
            center: r * params.center + shift,
            ..params.clone()
        };
        let w = volume_l1(&primitive_wrenches(&moved, &p).unwrap()).volume;
        close(w, v, 1e-9, "rigid motion");
    }
}

#[test]
fn two_hard_contacts_have_no_volume() {
    // Rank 5: no torque about the line joining them, so the hull is flat in 6-D.
    let contacts = [
        Contact::new(Point3::new(1.0, 0.0, 0.0), Vector3::new(-1.0, 0.0, 0.0)),
        Contact::new(Point3::new(-1.0, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0)),
    ];
    let v = volume_l1(&primitive_wrenches(&contacts, &QualityParams::default()).unwrap());
    assert_eq!((v.volume, v.status), (0.0, "flat"));
}
