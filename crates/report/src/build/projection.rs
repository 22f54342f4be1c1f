//! The object drawn in three orthographic views: the plan's silhouettes, support, obstacles and
//! gripper boxes, with the contacts, their friction cones and the approach and closing
//! directions projected onto each view. All three views share one window size, so they are
//! drawn at one scale.

use geo::{ConvexHull, MultiPoint, Point};

use planner::result::{Drawing, DrawnBox, Grip, Outline, Plan};

use crate::model::{Arrow, ConeMark, P2, Shape, View, Views};

/// One view: the world axes to the right and up, and the axis (with its sign) that points
/// towards the viewer.
struct Axes {
    name: &'static str,
    title: &'static str,
    right: usize,
    up: usize,
    towards: (usize, f64),
    labels: [&'static str; 2],
}

const VIEWS: [Axes; 3] = [
    Axes {
        name: "top",
        title: "Top (looking down)",
        right: 0,
        up: 1,
        towards: (2, 1.0),
        labels: ["x", "y"],
    },
    Axes {
        name: "front",
        title: "Front (looking along +y)",
        right: 0,
        up: 2,
        towards: (1, -1.0),
        labels: ["x", "z"],
    },
    Axes {
        name: "side",
        title: "Side (looking along -x)",
        right: 1,
        up: 2,
        towards: (0, 1.0),
        labels: ["y", "z"],
    },
];

/// Margin around the drawn content, as a fraction of its size.
const PAD: f64 = 0.12;
/// A direction whose projection is shorter than this fraction of its length is drawn end-on.
const END_ON: f64 = 0.2;
/// Points on a friction cone's base circle.
const CONE_POINTS: usize = 32;

impl Axes {
    fn p(&self, v: &[f64; 3]) -> P2 {
        [
            v.get(self.right).copied().unwrap_or(0.0),
            v.get(self.up).copied().unwrap_or(0.0),
        ]
    }

    fn towards_viewer(&self, v: &[f64; 3]) -> f64 {
        v.get(self.towards.0).copied().unwrap_or(0.0) * self.towards.1
    }

    /// The arrow of `len` along `d` starting at `from` (world).
    fn arrow(&self, from: &[f64; 3], d: &[f64; 3], len: f64) -> Arrow {
        let to = add(from, &scale(d, len));
        let (a, b) = (self.p(from), self.p(&to));
        let shown = (b[0] - a[0]).hypot(b[1] - a[1]);
        if shown < END_ON * len {
            Arrow::EndOn {
                at: a,
                towards_viewer: self.towards_viewer(d) > 0.0,
            }
        } else {
            Arrow::InPlane { from: a, to: b }
        }
    }
}

fn add(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(a: &[f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

fn norm(a: &[f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: &[f64; 3]) -> Option<[f64; 3]> {
    let n = norm(a);
    (n.is_finite() && n > 1e-12).then(|| scale(a, 1.0 / n))
}

/// The convex outline of projected points, counter-clockwise, without the closing repeat.
fn hull(points: &[P2]) -> Vec<P2> {
    let mp: MultiPoint<f64> = points.iter().map(|p| Point::new(p[0], p[1])).collect();
    let h = mp.convex_hull();
    let mut out: Vec<P2> = h.exterior().0.iter().map(|c| [c.x, c.y]).collect();
    if out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    out
}

fn corners(b: &DrawnBox) -> Vec<[f64; 3]> {
    let mut out = Vec::with_capacity(8);
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                let mut p = b.centre;
                for (k, s) in [sx, sy, sz].into_iter().enumerate() {
                    let (Some(axis), Some(h)) = (b.axes.get(k), b.half_extents.get(k)) else {
                        continue;
                    };
                    p = add(&p, &scale(axis, s * h));
                }
                out.push(p);
            }
        }
    }
    out
}

/// The box's outline in the view; `nearest` is the object's nearest depth towards the viewer.
fn shape(ax: &Axes, b: &DrawnBox, nearest: Option<f64>) -> Shape {
    let cs = corners(b);
    let pts: Vec<P2> = cs.iter().map(|c| ax.p(c)).collect();
    let farthest = cs
        .iter()
        .map(|c| ax.towards_viewer(c))
        .fold(f64::INFINITY, f64::min);
    Shape {
        name: b.name.clone(),
        points: hull(&pts),
        in_front: nearest.is_some_and(|n| farthest >= n),
    }
}

/// The friction cone at `point` around the inward `normal`: apex at the contact, opening into
/// the object, its sides `len` long, projected and outlined.
fn cone(ax: &Axes, point: &[f64; 3], normal: &[f64; 3], half_angle: f64, len: f64) -> Vec<P2> {
    let Some(n) = unit(normal) else {
        return Vec::new();
    };
    let seed = if n[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let (Some(e1), Some(e2)) = (unit(&cross(&n, &seed)), unit(&cross(&n, &cross(&n, &seed))))
    else {
        return Vec::new();
    };
    // `len` is the slant length, so that a wide cone (high friction) stays as long as a
    // narrow one instead of spreading over the view.
    let a = half_angle.clamp(0.0, 1.5);
    let base = add(point, &scale(&n, len * a.cos()));
    let r = len * a.sin();
    let mut pts = vec![ax.p(point)];
    for i in 0..CONE_POINTS {
        let t = std::f64::consts::TAU * i as f64 / CONE_POINTS as f64;
        let q = add(
            &base,
            &add(&scale(&e1, r * t.cos()), &scale(&e2, r * t.sin())),
        );
        pts.push(ax.p(&q));
    }
    hull(&pts)
}

fn rings(o: &Outline) -> Vec<(bool, Vec<P2>)> {
    o.rings.iter().map(|r| (r.hole, r.points.clone())).collect()
}

/// Content bounds of one view: [min right, min up, max right, max up].
fn extent(points: impl IntoIterator<Item = P2>) -> Option<[f64; 4]> {
    let mut b = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for p in points {
        if !(p[0].is_finite() && p[1].is_finite()) {
            continue;
        }
        b = [
            b[0].min(p[0]),
            b[1].min(p[1]),
            b[2].max(p[0]),
            b[3].max(p[1]),
        ];
    }
    b.iter().all(|v| v.is_finite()).then_some(b)
}

fn view(ax: &Axes, d: &Drawing, plan: &Plan, half_angle: f64) -> View {
    let outline = match ax.name {
        "top" => &d.top,
        "front" => &d.front,
        _ => &d.side,
    };
    let grip: Option<&Grip> = plan.grip.as_ref();
    let size = {
        let [lo, hi] = d.bounds;
        (0..3)
            .map(|k| hi.get(k).copied().unwrap_or(0.0) - lo.get(k).copied().unwrap_or(0.0))
            .fold(0.0, f64::max)
            .max(1e-3)
    };
    let [lo, hi] = d.bounds;
    let nearest = ax.towards_viewer(&lo).max(ax.towards_viewer(&hi));
    let cone_len = 0.35 * grip.map_or(size, |g| g.width.clamp(0.2 * size, size));
    let arrow_len = 0.45 * size;
    View {
        name: ax.name.to_string(),
        title: ax.title.to_string(),
        axes: [ax.labels[0].to_string(), ax.labels[1].to_string()],
        window: [0.0; 4],
        object: rings(outline),
        support: d.support.filter(|_| ax.up == 2),
        obstacles: d
            .obstacles
            .iter()
            .map(|b| shape(ax, b, Some(nearest)))
            .collect(),
        gripper: d.gripper.iter().map(|b| shape(ax, b, None)).collect(),
        cones: grip
            .map(|g| {
                g.contacts
                    .iter()
                    .map(|c| ConeMark {
                        finger: c.finger.clone(),
                        contact: ax.p(&c.point),
                        outline: cone(ax, &c.point, &c.normal, half_angle, cone_len),
                    })
                    .collect()
            })
            .unwrap_or_default(),
        centre_of_mass: ax.p(&plan.object.centre_of_mass),
        grip_point: grip.map(|g| ax.p(&g.position)),
        approach: grip.map(|g| {
            let from = add(&g.position, &scale(&g.approach, -arrow_len));
            match ax.arrow(&from, &g.approach, arrow_len) {
                // End-on, the approach is marked at g itself.
                Arrow::EndOn { towards_viewer, .. } => Arrow::EndOn {
                    at: ax.p(&g.position),
                    towards_viewer,
                },
                a => a,
            }
        }),
        closing: grip.map(|g| ax.arrow(&g.position, &g.closing, 0.6 * arrow_len)),
    }
}

fn arrow_points(a: &Option<Arrow>) -> Vec<P2> {
    match a {
        Some(Arrow::InPlane { from, to }) => vec![*from, *to],
        Some(Arrow::EndOn { at, .. }) => vec![*at],
        None => Vec::new(),
    }
}

/// The views of a plan with a drawing; the windows frame the object, the gripper and the
/// arrows, each padded, all of one size.
pub(super) fn views(plan: &Plan) -> Option<Views> {
    let d = plan.drawing.as_ref()?;
    let half_angle = plan.hand.friction.max(0.0).atan();
    let mut views: Vec<View> = VIEWS
        .iter()
        .map(|ax| view(ax, d, plan, half_angle))
        .collect();
    let mut side: f64 = 0.0;
    let mut bounds = Vec::with_capacity(views.len());
    for v in &views {
        let pts = v
            .object
            .iter()
            .flat_map(|(_, r)| r.iter().copied())
            .chain(v.gripper.iter().flat_map(|s| s.points.iter().copied()))
            .chain(v.cones.iter().flat_map(|c| c.outline.iter().copied()))
            .chain(arrow_points(&v.approach))
            .chain(arrow_points(&v.closing))
            .chain(std::iter::once(v.centre_of_mass));
        let b = extent(pts).unwrap_or([-0.05, -0.05, 0.05, 0.05]);
        side = side.max(b[2] - b[0]).max(b[3] - b[1]);
        bounds.push(b);
    }
    let side = (side * (1.0 + 2.0 * PAD)).max(1e-3);
    for (v, b) in views.iter_mut().zip(bounds) {
        let (cx, cy) = (0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3]));
        v.window = [
            cx - 0.5 * side,
            cy - 0.5 * side,
            cx + 0.5 * side,
            cy + 0.5 * side,
        ];
    }
    Some(Views {
        views,
        cone_half_angle: half_angle,
    })
}
