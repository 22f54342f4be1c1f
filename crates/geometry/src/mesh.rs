//! The plain triangle mesh every model is reduced to: welded, validated and consistently wound.
//!
//! Construction ([`Mesh::new`]) runs, in this order: empty and non-finite checks (errors), index
//! checks (error), welding of vertices closer than [`WELD_TOLERANCE`] times the bounding-box
//! diagonal (deterministic: the first vertex of a cluster wins, in input order), dropping of
//! degenerate and duplicate triangles, edge topology (open and non-manifold edges), bodies
//! (triangles joined through shared vertices), and winding repair within each patch of triangles
//! joined through manifold edges (neighbours made to agree; patches with negative signed volume
//! turned outward). Each repair is reported as a
//! [`GeometryWarning`].

use std::collections::HashMap;

use foldhash::fast::FixedState;

use nalgebra::{Isometry3, Point3, Vector3};

use super::error::{GeometryWarning, MeshError};

/// Vertices closer than this fraction of the bounding-box diagonal are merged.
pub const WELD_TOLERANCE: f64 = 1e-6;
/// Triangles whose area is below this fraction of the squared diagonal are degenerate.
pub const DEGENERATE_AREA: f64 = 1e-14;

/// Marks "no neighbour" in [`Mesh::adjacency`].
pub const NO_NEIGHBOUR: u32 = u32::MAX;

/// Raw vertices (file units) and triangles as read from a file, before [`Mesh::new`] validates
/// them.
pub type RawMesh = (Vec<Point3<f64>>, Vec<[u32; 3]>);

/// Topology and repair counts found while building a mesh.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeshReport {
    /// Vertices as read.
    pub input_vertices: usize,
    /// Triangles as read.
    pub input_triangles: usize,
    /// Vertices welded onto another within the weld tolerance.
    pub merged_vertices: usize,
    /// Triangles of zero area dropped.
    pub degenerate_dropped: usize,
    /// Triangles repeating another's vertices dropped.
    pub duplicates_dropped: usize,
    /// Edges used by one triangle only.
    pub open_edges: usize,
    /// Edges shared by more than two triangles.
    pub non_manifold_edges: usize,
    /// Connected pieces.
    pub bodies: usize,
    /// Every edge is shared by exactly two triangles.
    pub watertight: bool,
    /// After repair, every manifold edge is used in opposite directions by its two triangles.
    pub winding_consistent: bool,
    /// Triangles flipped to agree with their neighbours.
    pub winding_flipped: usize,
    /// Surface patches turned inside out because their normals pointed inward.
    pub inverted_bodies_flipped: usize,
}

/// A triangle mesh: vertices (metres, model frame) and counter-clockwise triangles (outward normals
/// by the right-hand rule once repaired).
#[derive(Debug, Clone)]
pub struct Mesh {
    vertices: Vec<Point3<f64>>,
    triangles: Vec<[u32; 3]>,
    /// For triangle t, edge k runs from `t[k]` to `t[(k+1)%3]`; the entry is the triangle across
    /// that edge, or [`NO_NEIGHBOUR`] on open and non-manifold edges.
    adjacency: Vec<[u32; 3]>,
    /// Body index of each triangle (bodies numbered by their lowest triangle).
    body_of: Vec<u32>,
    report: MeshReport,
    warnings: Vec<GeometryWarning>,
}

impl Mesh {
    /// Builds a mesh from raw vertices and triangles, welding, validating and repairing it.
    pub fn new(vertices: Vec<Point3<f64>>, triangles: Vec<[u32; 3]>) -> Result<Mesh, MeshError> {
        if vertices.is_empty() {
            return Err(MeshError::Empty {
                what: "no vertices",
            });
        }
        if triangles.is_empty() {
            return Err(MeshError::Empty {
                what: "no triangles",
            });
        }
        if let Some((i, p)) = vertices
            .iter()
            .enumerate()
            .find(|(_, p)| !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()))
        {
            return Err(MeshError::NonFinite {
                vertex: i,
                x: p.x,
                y: p.y,
                z: p.z,
            });
        }
        let n = vertices.len();
        for (t, tri) in triangles.iter().enumerate() {
            if let Some(&bad) = tri.iter().find(|&&i| i as usize >= n) {
                return Err(MeshError::IndexOutOfRange {
                    triangle: t,
                    index: bad as usize,
                    vertices: n,
                });
            }
        }
        let input_vertices = vertices.len();
        let input_triangles = triangles.len();
        let diag = diagonal(&vertices);

        let (vertices, remap) = weld(&vertices, WELD_TOLERANCE * diag);
        let merged_vertices = input_vertices - vertices.len();

        let min_area = DEGENERATE_AREA * diag * diag;
        let mut kept = Vec::with_capacity(triangles.len());
        let mut degenerate = 0usize;
        for tri in &triangles {
            let t = tri.map(|i| remap.get(i as usize).copied().unwrap_or(0));
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || tri_area(&vertices, &t) <= min_area {
                degenerate += 1;
            } else {
                kept.push(t);
            }
        }
        if kept.is_empty() {
            return Err(MeshError::AllDegenerate {
                triangles: input_triangles,
            });
        }
        let (mut triangles, duplicates) = drop_duplicates(kept);
        let (vertices, triangles_compacted) = compact(vertices, &triangles);
        triangles = triangles_compacted;

        let topo = Topology::build(&triangles);
        let (body_of, bodies) = bodies(&triangles, vertices.len());
        let winding = orient(&vertices, &mut triangles, &topo);
        // Orientation changes directions, not adjacency: a triangle flipped by swapping its last
        // two corners has its edges 0 and 2 exchanged, so its neighbour slots 0 and 2 swap.
        let mut topo = topo;
        for (slots, &was) in topo.adjacency.iter_mut().zip(&winding.was_flipped) {
            if was {
                slots.swap(0, 2);
            }
        }

        let report = MeshReport {
            input_vertices,
            input_triangles,
            merged_vertices,
            degenerate_dropped: degenerate,
            duplicates_dropped: duplicates,
            open_edges: topo.open_edges,
            non_manifold_edges: topo.non_manifold_edges,
            bodies,
            watertight: topo.open_edges == 0 && topo.non_manifold_edges == 0,
            winding_consistent: winding.unfixable_patches == 0,
            winding_flipped: winding.flipped,
            inverted_bodies_flipped: winding.inverted,
        };
        // Each repair or finding that happened, in this order.
        let found = [
            (
                degenerate > 0,
                GeometryWarning::DegenerateTrianglesDropped { count: degenerate },
            ),
            (
                duplicates > 0,
                GeometryWarning::DuplicateTrianglesDropped { count: duplicates },
            ),
            (
                topo.open_edges > 0,
                GeometryWarning::OpenEdges {
                    count: topo.open_edges,
                },
            ),
            (
                topo.non_manifold_edges > 0,
                GeometryWarning::NonManifoldEdges {
                    count: topo.non_manifold_edges,
                },
            ),
            (bodies > 1, GeometryWarning::MultipleBodies { bodies }),
            (
                winding.flipped > 0,
                GeometryWarning::WindingFixed {
                    flipped: winding.flipped,
                },
            ),
            (
                winding.unfixable_patches > 0,
                GeometryWarning::WindingNotFixable {
                    patches: winding.unfixable_patches,
                },
            ),
            (
                winding.inverted > 0,
                GeometryWarning::InvertedBodiesFixed {
                    patches: winding.inverted,
                },
            ),
        ];
        let warnings = found
            .into_iter()
            .filter(|(happened, _)| *happened)
            .map(|(_, w)| w)
            .collect();
        Ok(Mesh {
            vertices,
            triangles,
            adjacency: topo.adjacency,
            body_of,
            report,
            warnings,
        })
    }

    /// The welded vertices.
    pub fn vertices(&self) -> &[Point3<f64>] {
        &self.vertices
    }

    /// The kept triangles, consistently wound where the surface allows it.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Per triangle, the neighbour across each edge (see [`NO_NEIGHBOUR`]).
    pub fn adjacency(&self) -> &[[u32; 3]] {
        &self.adjacency
    }

    /// Body index of each triangle.
    pub fn bodies_of_triangles(&self) -> &[u32] {
        &self.body_of
    }

    /// Counts found while building the mesh.
    pub fn report(&self) -> &MeshReport {
        &self.report
    }

    /// The repairs and problems found while building the mesh.
    pub fn warnings(&self) -> &[GeometryWarning] {
        &self.warnings
    }

    /// The three corners of triangle `t`; `None` past the end.
    pub fn corners(&self, t: usize) -> Option<[Point3<f64>; 3]> {
        let tri = self.triangles.get(t)?;
        corners(&self.vertices, tri)
    }

    /// Unit normal and area of triangle `t`.
    pub fn normal_and_area(&self, t: usize) -> Option<(Vector3<f64>, f64)> {
        let [a, b, c] = self.corners(t)?;
        let cross = (b - a).cross(&(c - a));
        let norm = cross.norm();
        if norm > 0.0 {
            Some((cross / norm, 0.5 * norm))
        } else {
            None
        }
    }

    /// Total surface area.
    pub fn area(&self) -> f64 {
        (0..self.triangles.len())
            .filter_map(|t| self.normal_and_area(t))
            .map(|(_, a)| a)
            .sum()
    }

    /// Axis-aligned bounds (min, max).
    pub fn bounds(&self) -> (Point3<f64>, Point3<f64>) {
        bounds(&self.vertices)
    }

    /// The same mesh moved rigidly (topology and report unchanged).
    pub fn transformed(&self, iso: &Isometry3<f64>) -> Mesh {
        let mut m = self.clone();
        for v in &mut m.vertices {
            *v = iso * *v;
        }
        m
    }

    /// The same mesh scaled uniformly about the origin by a positive factor.
    pub(crate) fn scaled(&self, s: f64) -> Mesh {
        let mut m = self.clone();
        for v in &mut m.vertices {
            *v = Point3::from(v.coords * s);
        }
        m
    }

    pub(crate) fn push_warning(&mut self, w: GeometryWarning) {
        self.warnings.push(w);
    }
}

pub(crate) fn corners(vertices: &[Point3<f64>], tri: &[u32; 3]) -> Option<[Point3<f64>; 3]> {
    Some([
        *vertices.get(tri[0] as usize)?,
        *vertices.get(tri[1] as usize)?,
        *vertices.get(tri[2] as usize)?,
    ])
}

fn tri_area(vertices: &[Point3<f64>], tri: &[u32; 3]) -> f64 {
    corners(vertices, tri)
        .map(|[a, b, c]| 0.5 * (b - a).cross(&(c - a)).norm())
        .unwrap_or(0.0)
}

pub(crate) fn bounds(points: &[Point3<f64>]) -> (Point3<f64>, Point3<f64>) {
    let mut lo = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut hi = Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (lo, hi)
}

fn diagonal(points: &[Point3<f64>]) -> f64 {
    let (lo, hi) = bounds(points);
    (hi - lo).norm()
}

/// Merges vertices within `tol` of an earlier kept vertex. Returns the kept vertices and, per
/// input vertex, its new index. Deterministic: clusters are resolved in input order and lookups
/// go through a grid whose iteration order is never used.
fn weld(points: &[Point3<f64>], tol: f64) -> (Vec<Point3<f64>>, Vec<u32>) {
    let mut kept: Vec<Point3<f64>> = Vec::with_capacity(points.len());
    let mut remap = Vec::with_capacity(points.len());
    if tol <= 0.0 {
        // All vertices coincide (a zero-size mesh): everything welds to the first one.
        if let Some(p) = points.first() {
            kept.push(*p);
        }
        remap.resize(points.len(), 0);
        return (kept, remap);
    }
    let cell = |p: &Point3<f64>| -> [i64; 3] {
        [
            (p.x / tol).floor() as i64,
            (p.y / tol).floor() as i64,
            (p.z / tol).floor() as i64,
        ]
    };
    // 27 lookups per vertex: a fast hash matters (SipHash was most of the weld's cost), and
    // the grid's iteration order is never used, so the hasher cannot change the result.
    let mut grid: HashMap<[i64; 3], Vec<u32>, FixedState> = HashMap::default();
    let tol2 = tol * tol;
    for p in points {
        let c = cell(p);
        let mut found: Option<u32> = None;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let key = [c[0] + dx, c[1] + dy, c[2] + dz];
                    if let Some(list) = grid.get(&key) {
                        for &k in list {
                            let q = kept[k as usize];
                            if (q - p).norm_squared() <= tol2 && found.is_none_or(|f| k < f) {
                                found = Some(k);
                            }
                        }
                    }
                }
            }
        }
        let idx = match found {
            Some(k) => k,
            None => {
                let k = kept.len() as u32;
                kept.push(*p);
                grid.entry(c).or_default().push(k);
                k
            }
        };
        remap.push(idx);
    }
    (kept, remap)
}

fn drop_duplicates(tris: Vec<[u32; 3]>) -> (Vec<[u32; 3]>, usize) {
    let mut keyed: Vec<([u32; 3], usize)> = tris
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let mut k = *t;
            k.sort_unstable();
            (k, i)
        })
        .collect();
    keyed.sort_unstable();
    let mut drop = vec![false; tris.len()];
    for w in keyed.windows(2) {
        if w[0].0 == w[1].0 {
            drop[w[1].1] = true;
        }
    }
    let count = drop.iter().filter(|&&d| d).count();
    let kept = tris
        .into_iter()
        .zip(drop)
        .filter(|(_, d)| !d)
        .map(|(t, _)| t)
        .collect();
    (kept, count)
}

/// Removes vertices no triangle uses, keeping the order of the rest.
fn compact(vertices: Vec<Point3<f64>>, tris: &[[u32; 3]]) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    let mut used = vec![false; vertices.len()];
    for t in tris {
        for &i in t {
            if let Some(u) = used.get_mut(i as usize) {
                *u = true;
            }
        }
    }
    let mut new_index = vec![0u32; vertices.len()];
    let mut out = Vec::with_capacity(vertices.len());
    for (i, v) in vertices.into_iter().enumerate() {
        if used[i] {
            new_index[i] = out.len() as u32;
            out.push(v);
        }
    }
    let tris = tris
        .iter()
        .map(|t| t.map(|i| new_index.get(i as usize).copied().unwrap_or(0)))
        .collect();
    (out, tris)
}

struct Topology {
    adjacency: Vec<[u32; 3]>,
    open_edges: usize,
    non_manifold_edges: usize,
}

impl Topology {
    fn build(tris: &[[u32; 3]]) -> Topology {
        // (lo, hi, triangle, slot): sorting groups each undirected edge's uses deterministically.
        let mut edges: Vec<(u32, u32, u32, u8)> = Vec::with_capacity(tris.len() * 3);
        for (t, tri) in tris.iter().enumerate() {
            for k in 0..3u8 {
                let a = tri[k as usize];
                let b = tri[(k as usize + 1) % 3];
                edges.push((a.min(b), a.max(b), t as u32, k));
            }
        }
        edges.sort_unstable();
        let mut adjacency = vec![[NO_NEIGHBOUR; 3]; tris.len()];
        let mut open_edges = 0;
        let mut non_manifold_edges = 0;
        let mut i = 0;
        while i < edges.len() {
            let mut j = i + 1;
            while j < edges.len() && edges[j].0 == edges[i].0 && edges[j].1 == edges[i].1 {
                j += 1;
            }
            match j - i {
                1 => open_edges += 1,
                2 => {
                    let (_, _, t0, k0) = edges[i];
                    let (_, _, t1, k1) = edges[i + 1];
                    adjacency[t0 as usize][k0 as usize] = t1;
                    adjacency[t1 as usize][k1 as usize] = t0;
                }
                _ => non_manifold_edges += 1,
            }
            i = j;
        }
        Topology {
            adjacency,
            open_edges,
            non_manifold_edges,
        }
    }
}

/// Union-find over vertices: triangles sharing a vertex belong to one body (pieces touching at
/// a corner are one piece). Bodies are numbered in order of their lowest triangle.
fn bodies(tris: &[[u32; 3]], vertex_count: usize) -> (Vec<u32>, usize) {
    let mut parent: Vec<u32> = (0..vertex_count as u32).collect();
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            let p = parent[x as usize];
            parent[x as usize] = parent[p as usize];
            x = p;
        }
        x
    }
    for t in tris {
        let a = find(&mut parent, t[0]);
        for &v in &t[1..] {
            let b = find(&mut parent, v);
            if a != b {
                let (lo, hi) = if a < b { (a, b) } else { (b, a) };
                parent[hi as usize] = lo;
            }
        }
    }
    let mut label = vec![u32::MAX; vertex_count];
    let mut body_of = vec![0u32; tris.len()];
    let mut count = 0u32;
    for (t, body) in body_of.iter_mut().enumerate() {
        let r = find(&mut parent, tris[t][0]) as usize;
        if label[r] == u32::MAX {
            label[r] = count;
            count += 1;
        }
        *body = label[r];
    }
    (body_of, count as usize)
}

struct Winding {
    flipped: usize,
    inverted: usize,
    unfixable_patches: usize,
    /// Per triangle: its corners 1 and 2 end up swapped (flipped an odd number of times).
    was_flipped: Vec<bool>,
}

/// Makes neighbouring triangles agree within each patch (triangles joined through manifold
/// edges), breadth-first from the patch's first triangle, flipping the smaller class; then turns
/// patches with negative signed volume outward.
fn orient(vertices: &[Point3<f64>], tris: &mut [[u32; 3]], topo: &Topology) -> Winding {
    let n = tris.len();
    let mut parity: Vec<i8> = vec![-1; n];
    let mut conflict_in_patch: Vec<bool> = Vec::new();
    let mut members: Vec<Vec<u32>> = Vec::new();
    let mut queue = std::collections::VecDeque::new();
    for start in 0..n {
        if parity[start] >= 0 {
            continue;
        }
        let patch = members.len();
        members.push(Vec::new());
        conflict_in_patch.push(false);
        parity[start] = 0;
        queue.push_back(start);
        while let Some(t) = queue.pop_front() {
            members[patch].push(t as u32);
            let tri = tris[t];
            for k in 0..3 {
                let nb = topo.adjacency[t][k];
                if nb == NO_NEIGHBOUR {
                    continue;
                }
                let a = tri[k];
                let b = tri[(k + 1) % 3];
                let ntri = tris[nb as usize];
                // Consistent neighbours traverse the shared edge as b -> a.
                let same_direction = (0..3).any(|m| ntri[m] == a && ntri[(m + 1) % 3] == b);
                let want = if same_direction {
                    1 - parity[t]
                } else {
                    parity[t]
                };
                let nbi = nb as usize;
                if parity[nbi] < 0 {
                    parity[nbi] = want;
                    queue.push_back(nbi);
                } else if parity[nbi] != want {
                    conflict_in_patch[patch] = true;
                }
            }
        }
    }
    let mut flipped = 0;
    let mut was_flipped = vec![false; n];
    for list in &members {
        let ones = list.iter().filter(|&&t| parity[t as usize] == 1).count();
        let flip_class = if ones * 2 > list.len() { 0 } else { 1 };
        for &t in list {
            if parity[t as usize] == flip_class {
                tris[t as usize].swap(1, 2);
                was_flipped[t as usize] = !was_flipped[t as usize];
                flipped += 1;
            }
        }
    }
    let mut inverted = 0;
    for list in &members {
        // Signed volume about the body's centroid: negative means inward normals.
        let mut c = Vector3::zeros();
        let mut count = 0.0;
        for &t in list {
            for &i in &tris[t as usize] {
                if let Some(p) = vertices.get(i as usize) {
                    c += p.coords;
                    count += 1.0;
                }
            }
        }
        if count == 0.0 {
            continue;
        }
        let c = Point3::from(c / count);
        let vol: f64 = list
            .iter()
            .filter_map(|&t| corners(vertices, &tris[t as usize]))
            .map(|[a, b, d]| (a - c).dot(&(b - c).cross(&(d - c))))
            .sum();
        if vol < 0.0 {
            for &t in list {
                tris[t as usize].swap(1, 2);
                was_flipped[t as usize] = !was_flipped[t as usize];
            }
            inverted += 1;
        }
    }
    Winding {
        flipped,
        inverted,
        unfixable_patches: conflict_in_patch.iter().filter(|&&c| c).count(),
        was_flipped,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetra() -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
        (
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
                Point3::new(0.0, 0.0, 1.0),
            ],
            vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        )
    }

    #[test]
    fn closed_tetrahedron_is_clean() {
        let (v, t) = tetra();
        let m = Mesh::new(v, t).unwrap();
        assert!(m.report().watertight);
        assert_eq!(m.report().bodies, 1);
        assert!(m.warnings().is_empty(), "{:?}", m.warnings());
    }

    #[test]
    fn one_flipped_triangle_is_repaired() {
        let (v, mut t) = tetra();
        t[3] = [1, 3, 2];
        let m = Mesh::new(v, t).unwrap();
        assert_eq!(m.report().winding_flipped, 1);
        assert!(m.report().winding_consistent);
        assert_eq!(m.triangles()[3], [1, 2, 3]);
    }

    #[test]
    fn inside_out_body_is_turned() {
        let (v, t) = tetra();
        let t: Vec<_> = t.into_iter().map(|[a, b, c]| [a, c, b]).collect();
        let m = Mesh::new(v, t).unwrap();
        assert_eq!(m.report().inverted_bodies_flipped, 1);
        assert_eq!(m.triangles()[0], [0, 2, 1]);
    }

    /// A closed prism of `n` sides (radius 15 mm, 100 mm long), wound outward: side strips and
    /// two fan caps.
    fn prism(n: u32) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
        let mut v = Vec::new();
        for z in [0.0, 0.1] {
            for i in 0..n {
                let a = std::f64::consts::TAU * f64::from(i) / f64::from(n);
                v.push(Point3::new(0.015 * a.cos(), 0.015 * a.sin(), z));
            }
        }
        let mut t = Vec::new();
        for i in 0..n {
            let j = (i + 1) % n;
            t.push([i, j, n + j]);
            t.push([i, n + j, n + i]);
        }
        for i in 1..n - 1 {
            t.push([0, i + 1, i]);
            t.push([n, n + i, n + i + 1]);
        }
        (v, t)
    }

    #[test]
    fn the_test_prism_is_closed_and_outward() {
        let (v, t) = prism(32);
        let m = Mesh::new(v, t).unwrap();
        let r = m.report();
        assert!(r.watertight && r.winding_consistent, "{r:?}");
        assert_eq!(
            (r.winding_flipped, r.inverted_bodies_flipped, r.bodies),
            (0, 0, 1)
        );
    }

    /// The neighbour slots kept through orientation are those a fresh build gives.
    fn slots_match_a_fresh_build(m: &Mesh) {
        assert_eq!(m.adjacency(), Topology::build(m.triangles()).adjacency);
    }

    #[test]
    fn neighbour_slots_follow_flipped_triangles() {
        let (v, mut t) = tetra();
        t[3] = [1, 3, 2];
        let m = Mesh::new(v.clone(), t).unwrap();
        assert_eq!(m.report().winding_flipped, 1);
        slots_match_a_fresh_build(&m);
        let inside_out: Vec<_> = tetra().1.into_iter().map(|[a, b, c]| [a, c, b]).collect();
        let m = Mesh::new(v, inside_out).unwrap();
        assert_eq!(m.report().inverted_bodies_flipped, 1);
        slots_match_a_fresh_build(&m);
        // A 32-sided prism with every third triangle flipped, and an open, non-manifold and
        // two-body mesh.
        let (v, t) = prism(32);
        let t: Vec<_> = t
            .into_iter()
            .enumerate()
            .map(|(i, [a, b, c])| if i % 3 == 0 { [a, c, b] } else { [a, b, c] })
            .collect();
        let m = Mesh::new(v.clone(), t.clone()).unwrap();
        assert!(m.report().winding_flipped > 0);
        slots_match_a_fresh_build(&m);
        let mut rough = t[1..].to_vec();
        rough.push(t[5]);
        rough.push([t[5][0], t[5][1], t[7][2]]);
        let n = v.len() as u32;
        let mut v2 = v.clone();
        v2.extend(v.iter().map(|p| p + Vector3::new(1.0, 0.0, 0.0)));
        rough.extend(t.iter().map(|tri| tri.map(|i| i + n)));
        let m = Mesh::new(v2, rough).unwrap();
        assert!(m.report().open_edges > 0 && m.report().bodies == 2);
        slots_match_a_fresh_build(&m);
    }

    #[test]
    fn duplicate_vertices_weld() {
        let (mut v, mut t) = tetra();
        v.push(Point3::new(1.0 + 1e-9, 0.0, 0.0));
        t[3] = [4, 2, 3];
        let m = Mesh::new(v, t).unwrap();
        assert_eq!(m.report().merged_vertices, 1);
        assert!(m.report().watertight);
    }
}
