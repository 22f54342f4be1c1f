//! What a report draws of the plan: the object's silhouette in three orthographic views, the
//! support, the obstacles and the gripper at the grip, in the world frame. Computed here, where
//! the geometry is, so that renderers read plain numbers only.
//!
//! A silhouette is the union of the projected triangles (so a mug's handle keeps its hole),
//! simplified (Ramer-Douglas-Peucker) to a tolerance of a fraction of the view's size: a
//! 16k-triangle mesh gives a few hundred points per view, not its triangles.

use geo::{Area, Coord, LineString, MultiPolygon, Polygon, Simplify};
use nalgebra::Point3;

use crate::geometry::{GripPose, ObjectModel, ParallelJaw};
use crate::problem::ObstacleSpec;

use super::collision::Placement;
use super::result::{Drawing, DrawnBox, Grip, Outline, Ring};

/// Simplification tolerance as a fraction of the view's larger side.
const SIMPLIFY: f64 = 2e-3;
/// Rings smaller than this fraction of the view's bounding area are dropped (slivers).
const MIN_RING_AREA: f64 = 1e-5;
/// Triangles whose projection is smaller than this fraction of the view's bounding area are
/// seen edge-on and add nothing to the union.
const MIN_TRIANGLE_AREA: f64 = 1e-12;

/// The drawing of the object and the scene (no gripper yet: see [`with_gripper`]).
pub fn of(model: &ObjectModel, placement: &Placement, obstacles: &[ObstacleSpec]) -> Drawing {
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
                    crate::geometry::GripperPart::FingerA => "finger a",
                    crate::geometry::GripperPart::FingerB => "finger b",
                    crate::geometry::GripperPart::Palm => "palm",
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

/// The silhouette of the triangles projected on axes `u` and `v`; with `front_only`, of those
/// whose outward normal points along u x v (enough for a closed mesh).
fn outline(
    points: &[[f64; 3]],
    triangles: &[[u32; 3]],
    u: usize,
    v: usize,
    front_only: bool,
) -> Outline {
    let at = |i: u32| {
        points.get(i as usize).map(|p| Coord {
            x: p.get(u).copied().unwrap_or(0.0),
            y: p.get(v).copied().unwrap_or(0.0),
        })
    };
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        let (x, y) = (
            p.get(u).copied().unwrap_or(0.0),
            p.get(v).copied().unwrap_or(0.0),
        );
        lo = [lo[0].min(x), lo[1].min(y)];
        hi = [hi[0].max(x), hi[1].max(y)];
    }
    let size = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    if !(size.is_finite() && size > 0.0) {
        return Outline { rings: Vec::new() };
    }
    let view_area = size * size;
    let polygons: Vec<Polygon<f64>> = triangles
        .iter()
        .filter_map(|t| {
            let (a, b, c) = (at(t[0])?, at(t[1])?, at(t[2])?);
            let cross = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
            if cross.abs() * 0.5 <= MIN_TRIANGLE_AREA * view_area || (front_only && cross < 0.0) {
                return None;
            }
            // The union's fill rule counts windings: every triangle counter-clockwise.
            let ring = if cross > 0.0 {
                vec![a, b, c, a]
            } else {
                vec![a, c, b, a]
            };
            Some(Polygon::new(LineString::new(ring), Vec::new()))
        })
        .collect();
    let union: MultiPolygon<f64> = geo::unary_union(&polygons);
    let simple = union.simplify(SIMPLIFY * size);
    let mut rings = Vec::new();
    for poly in simple.0.iter() {
        if poly.unsigned_area() < MIN_RING_AREA * view_area {
            continue;
        }
        rings.push(ring(poly.exterior(), false));
        for hole in poly.interiors() {
            let hp = Polygon::new(hole.clone(), Vec::new());
            if hp.unsigned_area() >= MIN_RING_AREA * view_area {
                rings.push(ring(hole, true));
            }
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
    use crate::geometry::{MassSpec, Mesh, Primitive};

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
        let d = of(&model, &placement, &[]);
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

    #[test]
    fn a_closed_mesh_seen_by_its_front_faces_has_the_whole_silhouette() {
        // A torus-like closed mesh is not at hand; a cylinder turned off its axes is closed and
        // shows an ellipse-capped band in each view.
        let model = ObjectModel::from_primitive(
            Primitive::Cylinder {
                radius: 0.02,
                length: 0.1,
            },
            MassSpec::Mass(0.2),
        )
        .expect("cylinder")
        .transformed(&nalgebra::Isometry3::rotation(nalgebra::Vector3::new(
            0.4, 0.7, 0.1,
        )));
        let r = model.mesh().report();
        assert!(r.watertight && r.winding_consistent);
        let world: Vec<[f64; 3]> = model
            .mesh()
            .vertices()
            .iter()
            .map(|p| [p.x, p.y, p.z])
            .collect();
        let signed = |o: &Outline| -> f64 {
            o.rings
                .iter()
                .map(|r| area(r).abs() * if r.hole { -1.0 } else { 1.0 })
                .sum()
        };
        for (u, v) in [(0, 1), (0, 2), (1, 2)] {
            let all = outline(&world, model.mesh().triangles(), u, v, false);
            let front = outline(&world, model.mesh().triangles(), u, v, true);
            let (a, f) = (signed(&all), signed(&front));
            assert!(
                a > 0.0 && (a - f).abs() < 1e-3 * a,
                "view {u}{v}: {a} vs {f}"
            );
        }
    }
}
