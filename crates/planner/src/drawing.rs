//! What a report draws of the plan: the object's silhouette in three orthographic views (from
//! [`geometry::silhouette`]), the support, the obstacles and the gripper at the grip, in the world
//! frame. Computed here, where the geometry is, so that renderers read plain numbers only.

use geo::LineString;
use nalgebra::Point3;

use geometry::{GripPose, ObjectModel, ParallelJaw};
use problem::ObstacleSpec;

use super::collision::Placement;
use super::result::{Drawing, DrawnBox, Grip, Outline, Ring};

/// The drawing of the object and the scene: the object's three silhouettes, its bounds, the
/// support and the obstacles (no gripper yet: see [`with_gripper`]).
pub fn scene_drawing(
    model: &ObjectModel,
    placement: &Placement,
    obstacles: &[ObstacleSpec],
) -> Drawing {
    let world: Vec<[f64; 3]> = model
        .mesh()
        .vertices()
        .iter()
        .map(|v| placement.world(v))
        .collect();
    let (lo, hi) = bounds(&world);
    let triangles = model.mesh().triangles();
    let report = model.mesh().report();
    // A closed, consistently wound mesh is covered, in any view, by its faces turned towards the
    // viewer alone: half the triangles, and half the work of the union.
    let closed = report.watertight && report.winding_consistent;
    Drawing {
        top: outline(&world, triangles, 0, 1, closed),
        front: outline(&world, triangles, 0, 2, closed),
        side: outline(&world, triangles, 1, 2, closed),
        bounds: [lo, hi],
        support: placement.support,
        obstacles: obstacles
            .iter()
            .map(|o| DrawnBox {
                name: o.name.clone(),
                centre: o.position,
                axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                half_extents: o.size.map(|s| 0.5 * s),
            })
            .collect(),
        gripper: Vec::new(),
    }
}

/// Adds the jaw's fingers and palm at the grip (world frame). A pose the jaw cannot be placed
/// at (degenerate directions) leaves the drawing without a gripper.
pub fn with_gripper(drawing: &mut Drawing, jaw: &ParallelJaw, grip: &Grip) {
    let v = |a: [f64; 3]| nalgebra::Vector3::new(a[0], a[1], a[2]);
    let pose = GripPose {
        point: Point3::new(grip.position[0], grip.position[1], grip.position[2]),
        approach: v(grip.approach),
        closing: v(grip.closing),
        opening: grip.width,
    };
    let Ok(boxes) = jaw.boxes(&pose, 0.0) else {
        return;
    };
    drawing.gripper = boxes
        .iter()
        .map(|b| {
            let r = b.pose.rotation.to_rotation_matrix();
            let m = r.matrix();
            let axis = |i: usize| [m[(0, i)], m[(1, i)], m[(2, i)]];
            let t = b.pose.translation.vector;
            DrawnBox {
                name: match b.part {
                    geometry::GripperPart::FingerA => "finger a",
                    geometry::GripperPart::FingerB => "finger b",
                    geometry::GripperPart::Palm => "palm",
                }
                .to_string(),
                centre: [t.x, t.y, t.z],
                axes: [axis(0), axis(1), axis(2)],
                half_extents: [b.half_extents.x, b.half_extents.y, b.half_extents.z],
            }
        })
        .collect();
}

fn bounds(points: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if lo.iter().any(|x| !x.is_finite()) {
        return ([0.0; 3], [0.0; 3]);
    }
    (lo, hi)
}

/// The silhouette of the triangles projected on axes `u` and `v` as the drawing's rings; with
/// `front_only`, of those whose outward normal points along u x v (enough for a closed mesh).
fn outline(
    points: &[[f64; 3]],
    triangles: &[[u32; 3]],
    u: usize,
    v: usize,
    front_only: bool,
) -> Outline {
    let mut rings = Vec::new();
    for poly in &geometry::silhouette(points, triangles, u, v, front_only).0 {
        rings.push(ring(poly.exterior(), false));
        for hole in poly.interiors() {
            rings.push(ring(hole, true));
        }
    }
    Outline { rings }
}

fn ring(ls: &LineString<f64>, hole: bool) -> Ring {
    let mut points: Vec<[f64; 2]> = ls.0.iter().map(|c| [c.x, c.y]).collect();
    // A closed ring repeats its first point; the drawing closes it itself.
    if points.len() > 1 && points.first() == points.last() {
        points.pop();
    }
    Ring { hole, points }
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::{MassSpec, Mesh, Primitive};

    fn area(r: &Ring) -> f64 {
        let n = r.points.len();
        (0..n)
            .map(|i| {
                let (a, b) = (r.points[i], r.points[(i + 1) % n]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum::<f64>()
            * 0.5
    }

    #[test]
    fn a_box_projects_to_its_three_rectangles() {
        let model = ObjectModel::from_primitive(
            Primitive::Box {
                size: [0.06, 0.08, 0.15],
            },
            MassSpec::Mass(0.4),
        )
        .expect("box");
        let placement = Placement {
            offset: nalgebra::Vector3::new(0.0, 0.0, 0.075),
            support: Some(0.0),
        };
        let d = scene_drawing(&model, &placement, &[]);
        for (o, want) in [
            (&d.top, 0.06 * 0.08),
            (&d.front, 0.06 * 0.15),
            (&d.side, 0.08 * 0.15),
        ] {
            assert_eq!(o.rings.len(), 1, "one ring: {o:?}");
            assert!((area(&o.rings[0]).abs() - want).abs() < 1e-9, "{o:?}");
            assert_eq!(o.rings[0].points.len(), 4, "a rectangle: {o:?}");
        }
        assert!((d.bounds[0][2]).abs() < 1e-12 && (d.bounds[1][2] - 0.15).abs() < 1e-12);
    }

    #[test]
    fn a_frame_keeps_its_hole() {
        // A square frame in the xy plane: outer 3 x 3, inner 1 x 1, as eight triangles.
        let v = |x: f64, y: f64| Point3::new(x, y, 0.0);
        let vertices = vec![
            v(0.0, 0.0),
            v(3.0, 0.0),
            v(3.0, 3.0),
            v(0.0, 3.0),
            v(1.0, 1.0),
            v(2.0, 1.0),
            v(2.0, 2.0),
            v(1.0, 2.0),
        ];
        let triangles = vec![
            [0, 1, 5],
            [0, 5, 4],
            [1, 2, 6],
            [1, 6, 5],
            [2, 3, 7],
            [2, 7, 6],
            [3, 0, 4],
            [3, 4, 7],
        ];
        let mesh = Mesh::new(vertices.clone(), triangles.clone()).expect("mesh");
        let world: Vec<[f64; 3]> = mesh.vertices().iter().map(|p| [p.x, p.y, p.z]).collect();
        let o = outline(&world, mesh.triangles(), 0, 1, false);
        assert_eq!(o.rings.iter().filter(|r| r.hole).count(), 1, "{o:?}");
        let total: f64 = o
            .rings
            .iter()
            .map(|r| area(r).abs() * if r.hole { -1.0 } else { 1.0 })
            .sum();
        assert!((total - 8.0).abs() < 1e-9, "{o:?}");
    }
}
