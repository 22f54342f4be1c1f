//! The silhouette of a triangle mesh seen along a coordinate axis: the union of its projected
//! triangles (so a mug's handle keeps its hole), simplified (Ramer-Douglas-Peucker) to a
//! fraction of the view's size, slivers dropped. A 16k-triangle mesh gives a few hundred points
//! per view, not its triangles.
//!
//! The union is exact (geo's boolean overlay of the outline edges left once neighbouring
//! triangles cancel) while that outline is short, and rasterised on rows a fraction of the
//! tolerance high beyond, where a scanned surface seen nearly edge-on folds thousands of times.

use geo::winding_order::{Winding, WindingOrder};
use geo::{Area, Coord, Distance, Euclidean, Line, LineString, MultiPolygon, Polygon};

/// Simplification tolerance as a fraction of the view's larger side.
pub const SIMPLIFY: f64 = 2e-3;
/// Rings smaller than this fraction of the view's bounding area are dropped (slivers).
pub const MIN_RING_AREA: f64 = 1e-5;
/// Triangles whose projection is smaller than this fraction of the view's bounding area are
/// seen edge-on and add nothing to the union.
const MIN_TRIANGLE_AREA: f64 = 1e-12;
/// Up to this many outline edges (left once neighbours cancel), the union is computed exactly;
/// beyond, the edges are the folds of a scanned surface seen nearly edge-on, crossing each other
/// thousands of times in a band thinner than the tolerance, and the union is rasterised.
const EXACT_EDGES: usize = 1024;
/// Rows of the rasterised union per simplification tolerance: the outline moves by at most half
/// the tolerance, and a view has at most 1000 rows.
const CELLS_PER_TOLERANCE: f64 = 2.0;

/// The silhouette of `triangles` over `points` projected on coordinate axes `u` and `v`
/// (0, 1, 2 for x, y, z); with `front_only`, of the triangles whose outward normal points along
/// u x v (enough for a closed, consistently wound mesh, and half the work). Simplified to
/// [`SIMPLIFY`] of the view's larger side; polygons and holes smaller than [`MIN_RING_AREA`] of
/// the view's square dropped. Empty when nothing finite and of positive size is seen; points
/// that are not finite drop their triangles, as do indices out of range.
pub fn silhouette(
    points: &[[f64; 3]],
    triangles: &[[u32; 3]],
    u: usize,
    v: usize,
    front_only: bool,
) -> MultiPolygon<f64> {
    let Some(view) = View::new(points, triangles, u, v, front_only) else {
        return MultiPolygon::new(Vec::new());
    };
    let union = view.union();
    let min_area = MIN_RING_AREA * view.size * view.size;
    let simple = simplified(&union, SIMPLIFY * view.size);
    let large =
        |ring: &LineString<f64>| Polygon::new(ring.clone(), Vec::new()).unsigned_area() >= min_area;
    MultiPolygon::new(
        simple
            .0
            .into_iter()
            .filter(|poly| poly.unsigned_area() >= min_area)
            .map(|poly| {
                let (exterior, holes) = poly.into_inner();
                Polygon::new(exterior, holes.into_iter().filter(|h| large(h)).collect())
            })
            .collect(),
    )
}

/// The triangles of one view, projected: every one counter-clockwise, over vertices that share
/// an index exactly when they project to the same point.
struct View {
    /// The projected points, one per distinct projection.
    points: Vec<Coord<f64>>,
    /// Triangles over `points`, counter-clockwise.
    triangles: Vec<[u32; 3]>,
    /// The lower corner of the view's bounds.
    lo: Coord<f64>,
    /// The view's extent along each axis.
    extent: Coord<f64>,
    /// The view's larger side.
    size: f64,
}

impl View {
    /// `None` when nothing finite and of positive size is seen.
    fn new(
        points: &[[f64; 3]],
        triangles: &[[u32; 3]],
        u: usize,
        v: usize,
        front_only: bool,
    ) -> Option<View> {
        // Adding 0.0 turns -0.0 into 0.0, so that the two compare equal below.
        let projected: Vec<Option<Coord<f64>>> = points
            .iter()
            .map(|p| {
                let c = Coord {
                    x: p.get(u).copied()? + 0.0,
                    y: p.get(v).copied()? + 0.0,
                };
                (c.x.is_finite() && c.y.is_finite()).then_some(c)
            })
            .collect();
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for c in projected.iter().flatten() {
            lo = [lo[0].min(c.x), lo[1].min(c.y)];
            hi = [hi[0].max(c.x), hi[1].max(c.y)];
        }
        let size = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        if !(size.is_finite() && size > 0.0) {
            return None;
        }
        // One index per distinct projected point, in sorted order (deterministic, no hashing),
        // sorted by keys that order as f64::total_cmp does: integers are cheaper to compare.
        let mut order: Vec<(i64, i64, usize)> = Vec::with_capacity(projected.len());
        order.extend(
            projected
                .iter()
                .enumerate()
                .filter_map(|(i, c)| c.map(|c| (ordered(c.x), ordered(c.y), i))),
        );
        order.sort_unstable();
        let mut id = vec![u32::MAX; projected.len()];
        let mut distinct: Vec<Coord<f64>> = Vec::new();
        let mut last = None;
        for &(kx, ky, i) in &order {
            let Some(c) = projected.get(i).copied().flatten() else {
                continue;
            };
            if last != Some((kx, ky)) {
                distinct.push(c);
                last = Some((kx, ky));
            }
            if let Some(slot) = id.get_mut(i) {
                *slot = (distinct.len() - 1) as u32;
            }
        }
        let at = |i: u32| -> Option<(u32, Coord<f64>)> {
            let k = *id.get(i as usize)?;
            Some((k, *distinct.get(k as usize)?))
        };
        let min_area = MIN_TRIANGLE_AREA * size * size;
        let mut kept = Vec::with_capacity(triangles.len());
        kept.extend(triangles.iter().filter_map(|t| {
            let ((ia, a), (ib, b), (ic, c)) = (at(t[0])?, at(t[1])?, at(t[2])?);
            let cross = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
            // Seen edge-on (or NaN): adds nothing.
            let seen = cross.abs() * 0.5 > min_area;
            if !seen || (front_only && cross < 0.0) {
                return None;
            }
            Some(if cross > 0.0 {
                [ia, ib, ic]
            } else {
                [ia, ic, ib]
            })
        }));
        Some(View {
            points: distinct,
            triangles: kept,
            lo: Coord { x: lo[0], y: lo[1] },
            extent: Coord {
                x: hi[0] - lo[0],
                y: hi[1] - lo[1],
            },
            size,
        })
    }

    /// The union of the triangles: exact when its outline is short, else rasterised to a
    /// fraction of the simplification tolerance.
    fn union(&self) -> MultiPolygon<f64> {
        let edges = self.outline_edges();
        if edges.len() <= EXACT_EDGES {
            self.overlay(edges)
        } else {
            self.rasterised(&edges)
        }
    }

    /// The union of the triangles, exactly (up to the overlay's snapping).
    #[cfg(test)]
    fn exact_union(&self) -> MultiPolygon<f64> {
        self.overlay(self.outline_edges())
    }

    /// The edges of the triangles that bound their union, as directed edges between point
    /// indices (the union on their left).
    ///
    /// The union is where the triangles' winding number is positive. An edge that two
    /// triangles run along in opposite directions (neighbours side by side in the view) adds
    /// nothing to it, so those pairs are cancelled: what is left is the outline of the
    /// projection (silhouette edges, the mesh's borders, folds), a few per cent of the edges of a
    /// fine mesh.
    fn outline_edges(&self) -> Vec<(u32, u32)> {
        // Each edge once, from its lower index p, keyed by its upper index q and whether the
        // triangle runs it upwards (+1) or downwards (-1): (p, q << 1 | up).
        let mut edges: Vec<(u32, u64)> = Vec::with_capacity(3 * self.triangles.len());
        for t in &self.triangles {
            for (p, q) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                edges.push(if p < q {
                    (p, u64::from(q) << 1 | 1)
                } else {
                    (q, u64::from(p) << 1)
                });
            }
        }
        // Grouped by lower index (linear), then each vertex's few keys sorted: the order of
        // sorting them all, at a fraction of the cost.
        let (edges, start) = grouped(&edges, self.points.len(), |e| e.0 as usize);
        let mut keys: Vec<u64> = edges.iter().map(|e| e.1).collect();
        let mut directed: Vec<(u32, u32)> = Vec::new();
        for (p, w) in start.windows(2).enumerate() {
            let &[a, b] = w else { continue };
            let Some(of_vertex) = keys.get_mut(a..b) else {
                continue;
            };
            of_vertex.sort_unstable();
            for group in of_vertex.chunk_by(|a, b| a >> 1 == b >> 1) {
                let Some(&key) = group.first() else {
                    continue;
                };
                let (p, q) = (p as u32, (key >> 1) as u32);
                let up = group.iter().filter(|&&k| k & 1 == 1).count();
                let net = 2 * up as i64 - group.len() as i64;
                let edge = if net > 0 { (p, q) } else { (q, p) };
                directed.extend(std::iter::repeat_n(edge, net.unsigned_abs() as usize));
            }
        }
        directed
    }

    /// The region of positive winding of `edges` (from [`View::outline_edges`]).
    fn overlay(&self, edges: Vec<(u32, u32)>) -> MultiPolygon<f64> {
        positive_region(&self.points, edges)
    }

    /// The union on rows a fraction of the tolerance high: in each row, the x-range of the union's
    /// part in it (so that parts thinner than a row stay), read off the outline `edges` alone
    /// (from [`View::outline_edges`]). The outline moves up or down by less than a row, never
    /// sideways beyond the triangles.
    fn rasterised(&self, edges: &[(u32, u32)]) -> MultiPolygon<f64> {
        let cell = SIMPLIFY * self.size / CELLS_PER_TOLERANCE;
        // Whole rows from the lower corner; one more when the top falls on a row's edge.
        let rows = (self.extent.y / cell).floor() as u32 + 1;
        // A point of the union in a row is either on the row's centre line (as seen from above
        // or below) or cut off from it by the outline, which then passes through the row at the
        // same x: the row's part is the union's section at the centre plus the outline's pieces.
        // y in rows from the lower corner, x as it is.
        let at = |i: u32| {
            self.points.get(i as usize).map(|c| Coord {
                x: c.x,
                y: (c.y - self.lo.y) / cell,
            })
        };
        let row = |y: f64| (y.max(0.0) as u32).min(rows - 1);
        // One piece per row an edge passes through, at most one crossing: sized up front, as
        // growing these tens of thousands copied them over and over.
        let rows_crossed: usize = edges
            .iter()
            .filter_map(|&(from, to)| Some((at(from)?, at(to)?)))
            .map(|(p, q)| (row(p.y.max(q.y)) - row(p.y.min(q.y))) as usize + 1)
            .sum();
        let mut pieces: Vec<(u32, f64, f64)> = Vec::with_capacity(rows_crossed);
        let mut crossings: Vec<(u32, f64, i32)> = Vec::with_capacity(rows_crossed);
        for &(from, to) in edges {
            let (Some(p), Some(q)) = (at(from), at(to)) else {
                continue;
            };
            // The union is on the edge's left: a downward edge is entered from the left.
            let winding = if q.y > p.y { -1 } else { 1 };
            // From the lower end, so that every piece of an edge is clipped alike.
            let (p, q) = if (p.y, p.x) <= (q.y, q.x) {
                (p, q)
            } else {
                (q, p)
            };
            let x = |y: f64| p.x + (y - p.y) * (q.x - p.x) / (q.y - p.y);
            for j in row(p.y)..=row(q.y) {
                let (ya, yb, yc) = (f64::from(j), f64::from(j + 1), f64::from(j) + 0.5);
                let (x0, x1) = if q.y > p.y {
                    let (x0, x1) = (x(p.y.max(ya)), x(q.y.min(yb)));
                    (x0.min(x1), x0.max(x1))
                } else {
                    (p.x.min(q.x), p.x.max(q.x))
                };
                pieces.push((j, x0, x1));
                // Half-open, so that an edge ending on the centre line counts once.
                if p.y <= yc && yc < q.y {
                    crossings.push((j, x(yc), winding));
                }
            }
        }
        // Rows are grouped by a counting sort and only each row's few entries compared: sorting
        // the tens of thousands of pieces whole took most of the drawing's time.
        let n_rows = rows as usize;
        let (crossings, starts) = grouped(&crossings, n_rows, |c| c.0 as usize);
        // The sections at the rows' centres, row by row, each row's from left to right.
        let mut sections: Vec<(u32, f64, f64)> = Vec::new();
        let mut section_start = Vec::with_capacity(n_rows + 1);
        // Each row's crossings sorted as integers, x (as f64::total_cmp orders it) then winding,
        // -1 first.
        let mut keys: Vec<i128> = Vec::new();
        for (j, w) in starts.windows(2).enumerate() {
            section_start.push(sections.len());
            let &[a, b] = w else { continue };
            let Some(line) = crossings.get(a..b) else {
                continue;
            };
            keys.clear();
            keys.extend(
                line.iter()
                    .map(|c| i128::from(ordered(c.1)) * 2 + i128::from(c.2 > 0)),
            );
            keys.sort_unstable();
            let (mut winding, mut entered) = (0, 0.0);
            for &key in &keys {
                let x = unordered((key >> 1) as i64);
                let before = winding;
                winding += if key & 1 == 1 { 1 } else { -1 };
                if before <= 0 && winding > 0 {
                    entered = x;
                } else if before > 0 && winding <= 0 {
                    sections.push((j as u32, entered, x));
                }
            }
        }
        section_start.push(sections.len());
        // Most pieces are folds inside a section, which they leave as it is: only the others
        // need sorting with the sections.
        let section_of = |j: u32, x0: f64| {
            let from = section_start.get(j as usize).copied().unwrap_or(0);
            let to = section_start.get(j as usize + 1).copied().unwrap_or(0);
            let row = sections.get(from..to).unwrap_or(&[]);
            let k = row.partition_point(|s| s.1 <= x0);
            k.checked_sub(1).and_then(|k| row.get(k))
        };
        pieces.retain(|&(j, x0, x1)| section_of(j, x0).is_none_or(|s| s.2 < x1));
        let mut spans = pieces;
        spans.extend_from_slice(&sections);
        // Spans of a row that touch (up to rounding) are one; one of no width (an edge seen
        // end-on) covers nothing.
        let (mut spans, starts) = grouped(&spans, n_rows, |s| s.0 as usize);
        let gap = 1e-9 * self.size;
        let mut merged: Vec<(u32, f64, f64)> = Vec::with_capacity(n_rows);
        let mut row_start = Vec::with_capacity(n_rows + 1);
        let mut this_row: Vec<(u32, f64, f64)> = Vec::new();
        for w in starts.windows(2) {
            row_start.push(merged.len());
            let &[a, b] = w else { continue };
            let Some(row) = spans.get_mut(a..b) else {
                continue;
            };
            row.sort_unstable_by(|a, b| a.1.total_cmp(&b.1));
            this_row.clear();
            for &(j, x0, x1) in row.iter() {
                match this_row.last_mut() {
                    Some(last) if x0 <= last.2 + gap => last.2 = last.2.max(x1),
                    _ => this_row.push((j, x0, x1)),
                }
            }
            merged.extend(this_row.iter().filter(|s| s.2 > s.1));
        }
        row_start.push(merged.len());
        let ends = row_outline(&merged, &row_start, rows);
        let at = |&(j, x): &Corner| Coord {
            x,
            y: self.lo.y + f64::from(j) * cell,
        };
        MultiPolygon::new(
            traced(&ends)
                .iter()
                .map(|(outer, holes)| {
                    Polygon::new(
                        outer.iter().map(at).collect(),
                        holes.iter().map(|h| h.iter().map(at).collect()).collect(),
                    )
                })
                .collect(),
        )
    }
}

/// The outline of rows of spans (row, from x, to x; each row's disjoint and from left to right,
/// rows `j` at `merged[row_start[j]..row_start[j + 1]]`, `rows` of them), the region on its left:
/// up the spans' right sides, down their left sides, and along each line between rows where one
/// side only is covered.
fn row_outline(
    merged: &[(u32, f64, f64)],
    row_start: &[usize],
    rows: u32,
) -> Vec<(Corner, Corner)> {
    let mut ends: Vec<(Corner, Corner)> = Vec::with_capacity(3 * merged.len());
    for &(j, x0, x1) in merged {
        ends.push(((j, x1), (j + 1, x1)));
        ends.push(((j + 1, x0), (j, x0)));
    }
    let of_row = |j: u32| {
        let from = row_start.get(j as usize).copied().unwrap_or(0);
        let to = row_start.get(j as usize + 1).copied().unwrap_or(0);
        merged.get(from..to).unwrap_or(&[])
    };
    let (mut xs, mut stretches) = (Vec::new(), Vec::new());
    for line in 0..=rows {
        let below = line.checked_sub(1).map(of_row).unwrap_or(&[]);
        one_sided(below, of_row(line), &mut xs, &mut stretches);
        for &(x0, x1, rightwards) in &stretches {
            ends.push(if rightwards {
                ((line, x0), (line, x1))
            } else {
                ((line, x1), (line, x0))
            });
        }
    }
    ends
}

/// A corner of the rasterised outline: (line between rows, x).
type Corner = (u32, f64);

/// The rings of a rectilinear outline, as (outer ring, its holes): `ends` are the outline's
/// edges between corners, the region on their left, as many edges into every corner as out of
/// it, none crossing another (the rows' spans are disjoint). Such an outline needs no general
/// union: its rings are traced directly, turning as sharply left as possible where two parts of
/// the region touch at a corner, so that each ring is simple with the region on its left; then
/// counter-clockwise rings are outer ones and clockwise ones holes, each put in the smallest
/// outer ring around it.
fn traced(ends: &[(Corner, Corner)]) -> Vec<(Vec<Corner>, Vec<Vec<Corner>>)> {
    // Corners sorted by (line, x) as integers (x by a key that orders as f64::total_cmp).
    let key = |&(j, x): &Corner| (j, ordered(x));
    let mut keys: Vec<(u32, i64)> = ends.iter().flat_map(|(p, q)| [key(p), key(q)]).collect();
    keys.sort_unstable();
    keys.dedup();
    let index = |p: &Corner| keys.binary_search(&key(p)).ok();
    let edges: Vec<(usize, usize)> = ends
        .iter()
        .filter_map(|(p, q)| Some((index(p)?, index(q)?)))
        .filter(|(a, b)| a != b)
        .collect();
    let corners: Vec<Corner> = keys.iter().map(|&(j, k)| (j, unordered(k))).collect();
    // Each corner's outgoing edges, in the order of `ends` (deterministic).
    let (edges, start) = grouped(&edges, corners.len(), |e| e.0);
    // East, north, west, south: 0 to 3, counter-clockwise.
    let heading = |&(a, b): &(usize, usize)| -> u8 {
        match (corners.get(a), corners.get(b)) {
            (Some(p), Some(q)) if q.0 > p.0 => 1,
            (Some(p), Some(q)) if q.0 < p.0 => 3,
            (Some(p), Some(q)) if q.1 < p.1 => 2,
            _ => 0,
        }
    };
    let mut used = vec![false; edges.len()];
    let mut outer: Vec<(Vec<Corner>, f64)> = Vec::new();
    let mut holes: Vec<Vec<Corner>> = Vec::new();
    for first in 0..edges.len() {
        if used.get(first).copied().unwrap_or(true) {
            continue;
        }
        let mut ring: Vec<Corner> = Vec::new();
        let mut e = first;
        // Every step takes an unused edge, so the walk ends.
        while let Some(&(from, to)) = edges.get(e) {
            if let Some(u) = used.get_mut(e) {
                *u = true;
            }
            ring.extend(corners.get(from).copied());
            let came = heading(&(from, to));
            let (a, b) = (
                start.get(to).copied().unwrap_or(0),
                start.get(to + 1).copied().unwrap_or(0),
            );
            // Left, straight on, right, back: in that order of preference.
            let next = (a..b)
                .filter(|&k| k == first || !used.get(k).copied().unwrap_or(true))
                .min_by_key(|&k| {
                    let turn = edges.get(k).map_or(2, |o| (heading(o) + 4 - came) % 4);
                    ((5 - turn) % 4, k)
                });
            match next {
                Some(k) if k != first => e = k,
                _ => break,
            }
        }
        let twice_area = shoelace(&ring);
        if twice_area > 0.0 {
            outer.push((ring, twice_area));
        } else if twice_area < 0.0 {
            holes.push(ring);
        }
    }
    let mut out: Vec<(Vec<Corner>, Vec<Vec<Corner>>)> =
        outer.iter().map(|(r, _)| (r.clone(), Vec::new())).collect();
    for hole in holes {
        // Seen from the middle of one of its vertical edges (in no other ring), the rings around
        // a hole are those whose vertical edges it crosses an odd number of times going right.
        let Some((row, x)) = vertical_edges(&hole).next() else {
            continue;
        };
        let around = outer
            .iter()
            .enumerate()
            .filter(|(_, (r, _))| {
                vertical_edges(r)
                    .filter(|&(j, xe)| j == row && xe > x)
                    .count()
                    % 2
                    == 1
            })
            .min_by(|a, b| a.1.1.total_cmp(&b.1.1).then(a.0.cmp(&b.0)));
        if let Some((k, _)) = around
            && let Some(o) = out.get_mut(k)
        {
            o.1.push(hole);
        }
    }
    out
}

/// An integer that orders as `x` does under `f64::total_cmp` (as that function computes it):
/// integers are cheaper to sort.
fn ordered(x: f64) -> i64 {
    let bits = x.to_bits() as i64;
    bits ^ (((bits >> 63) as u64) >> 1) as i64
}

/// The inverse of [`ordered`].
fn unordered(k: i64) -> f64 {
    f64::from_bits((k ^ (((k >> 63) as u64) >> 1) as i64) as u64)
}

/// Twice the signed area of a ring of corners (lines as y).
fn shoelace(ring: &[Corner]) -> f64 {
    let next = ring.iter().cycle().skip(1);
    ring.iter()
        .zip(next)
        .map(|(p, q)| p.1 * f64::from(q.0) - q.1 * f64::from(p.0))
        .sum()
}

/// A ring's vertical edges, as (the row they run along, x).
fn vertical_edges(ring: &[Corner]) -> impl Iterator<Item = (u32, f64)> + '_ {
    let next = ring.iter().cycle().skip(1);
    ring.iter()
        .zip(next)
        .filter(|(p, q)| p.0 != q.0)
        .map(|(p, q)| (p.0.min(q.0), p.1))
}

/// Along a line between two rows of merged spans (row, from x, to x): the stretches covered from
/// one side only, as (from x, to x, covered from above), into `out`. `xs` is scratch space.
fn one_sided(
    below: &[(u32, f64, f64)],
    above: &[(u32, f64, f64)],
    xs: &mut Vec<f64>,
    out: &mut Vec<(f64, f64, bool)>,
) {
    xs.clear();
    xs.extend(below.iter().chain(above).flat_map(|&(_, a, b)| [a, b]));
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    // Every span's ends are among the breakpoints, so a span covers all of [a, b] or none of
    // it; asking for [a, b] whole (not its midpoint) holds when a and b are a float apart.
    let covers = |spans: &[(u32, f64, f64)], a: f64, b: f64| {
        let k = spans.partition_point(|s| s.2 < b);
        spans.get(k).is_some_and(|s| s.1 <= a)
    };
    out.clear();
    for w in xs.windows(2) {
        let &[a, b] = w else { continue };
        let (up, down) = (covers(above, a, b), covers(below, a, b));
        if up == down {
            continue;
        }
        match out.last_mut() {
            Some(last) if last.1 == a && last.2 == up => last.1 = b,
            _ => out.push((a, b, up)),
        }
    }
}

/// `items` grouped by `key` (below `n`; others are dropped), each group in the items' order,
/// and where each group starts (`n + 1` offsets): a counting sort, linear where sorting the
/// whole by comparison took much of a view's time.
fn grouped<T: Copy>(items: &[T], n: usize, key: impl Fn(&T) -> usize) -> (Vec<T>, Vec<usize>) {
    let mut start = vec![0usize; n + 1];
    for item in items {
        if let Some(s) = start.get_mut(key(item).saturating_add(1)) {
            *s += 1;
        }
    }
    for k in 0..n {
        start[k + 1] += start[k];
    }
    let mut next = start.clone();
    let mut out = items.to_vec();
    for item in items {
        let k = key(item);
        let Some(slot) = next.get_mut(k).filter(|_| k < n) else {
            continue;
        };
        if let Some(o) = out.get_mut(*slot) {
            *o = *item;
        }
        *slot += 1;
    }
    out.truncate(start.last().copied().unwrap_or(0));
    (out, start)
}

/// The region where closed `edges` between `points` (as many edges into each point as out
/// of it) wind positively.
fn positive_region(points: &[Coord<f64>], edges: Vec<(u32, u32)>) -> MultiPolygon<f64> {
    let mut rings: Vec<Polygon<f64>> = cycles(edges, points.len())
        .into_iter()
        .filter(|cycle| cycle.len() >= 3)
        .map(|cycle| {
            let ring = cycle
                .iter()
                .filter_map(|&k| points.get(k as usize).copied())
                .collect();
            Polygon::new(LineString::new(ring), Vec::new())
        })
        .collect();
    // geo's union counts windings in the direction of the first ring that has one: a
    // counter-clockwise ring first makes it keep where the winding is positive, with every
    // other ring, of either direction, adding its own.
    let Some(first) = rings
        .iter()
        .position(|p| p.exterior().winding_order() == Some(WindingOrder::CounterClockwise))
    else {
        return MultiPolygon::new(Vec::new());
    };
    rings.swap(0, first);
    geo::unary_union(&rings)
}

/// Splits directed edges over `n` vertices, with as many edges into every vertex as out of it,
/// into closed walks (lists of vertices, the first not repeated at the end).
fn cycles(mut edges: Vec<(u32, u32)>, n: usize) -> Vec<Vec<u32>> {
    edges.sort_unstable();
    // Outgoing edges of vertex k are edges[start[k]..start[k + 1]]; next[k] is the first unused.
    let mut start = vec![0usize; n + 1];
    for &(p, _) in &edges {
        if let Some(s) = start.get_mut(p as usize + 1) {
            *s += 1;
        }
    }
    for k in 0..n {
        start[k + 1] += start[k];
    }
    let mut next: Vec<usize> = start.iter().take(n).copied().collect();
    let mut out = Vec::new();
    for s in 0..n {
        loop {
            let mut walk = Vec::new();
            let mut cur = s;
            // Balanced degrees: a walk from s can only end back at s.
            while let (Some(&i), Some(&end)) = (next.get(cur), start.get(cur + 1)) {
                if i >= end {
                    break;
                }
                let Some(&(_, q)) = edges.get(i) else { break };
                next[cur] += 1;
                walk.push(cur as u32);
                cur = q as usize;
                if cur == s {
                    break;
                }
            }
            if walk.is_empty() {
                break;
            }
            out.push(walk);
        }
    }
    out
}

/// `m` simplified as geo's `Simplify` does it (Ramer-Douglas-Peucker on every ring, the same
/// points kept, a ring never cut below four coordinates), without its allocation per step and
/// its square roots (squared distances instead): on a rasterised outline of thousands of points
/// geo's took a third of the drawing. A loop over a stack, not recursion: no ring can overflow
/// the stack.
fn simplified(m: &MultiPolygon<f64>, epsilon: f64) -> MultiPolygon<f64> {
    let ring = |r: &LineString<f64>| LineString::new(rdp(&r.0, epsilon));
    MultiPolygon::new(
        m.0.iter()
            .map(|p| Polygon::new(ring(p.exterior()), p.interiors().iter().map(ring).collect()))
            .collect(),
    )
}

/// The points Ramer-Douglas-Peucker keeps of a closed ring's `coords` at `epsilon`.
fn rdp(coords: &[Coord<f64>], epsilon: f64) -> Vec<Coord<f64>> {
    // Fewest coordinates a ring keeps (three points and the closing one), as in geo.
    const MIN_COORDS: usize = 4;
    if epsilon <= 0.0 || coords.len() <= 2 {
        return coords.to_vec();
    }
    let limit = epsilon * epsilon;
    let mut keep = vec![false; coords.len()];
    let mut left = coords.len();
    // Ranges (first, last) in the order geo's recursion visits them: the left part first.
    let mut stack = vec![(0usize, coords.len() - 1)];
    while let Some((a, b)) = stack.pop() {
        for k in [a, b] {
            if let Some(slot) = keep.get_mut(k) {
                *slot = true;
            }
        }
        let (Some(&start), Some(&end)) = (coords.get(a), coords.get(b)) else {
            continue;
        };
        let Some(inner) = coords.get(a + 1..b).filter(|inner| !inner.is_empty()) else {
            continue;
        };
        // The last of the farthest points, as geo picks it.
        let (mut far, mut far_d) = (0, 0.0);
        for (k, &p) in inner.iter().enumerate() {
            let d = segment_distance_squared(p, start, end);
            if d >= far_d {
                (far, far_d) = (a + 1 + k, d);
            }
        }
        if far_d > limit {
            stack.push((far, b));
            stack.push((a, far));
        } else if left - inner.len() < MIN_COORDS {
            // Culling would leave too few: the range stays as it is.
            for slot in keep.get_mut(a..=b).into_iter().flatten() {
                *slot = true;
            }
        } else {
            left -= inner.len();
        }
    }
    coords
        .iter()
        .zip(&keep)
        .filter(|(_, k)| **k)
        .map(|(c, _)| *c)
        .collect()
}

/// The squared distance from `p` to the segment from `start` to `end`.
fn segment_distance_squared(p: Coord<f64>, start: Coord<f64>, end: Coord<f64>) -> f64 {
    let (dx, dy) = (end.x - start.x, end.y - start.y);
    let (px, py) = (p.x - start.x, p.y - start.y);
    let length = dx * dx + dy * dy;
    if start == end {
        return px * px + py * py;
    }
    if !(length.is_finite() && length >= f64::MIN_POSITIVE) {
        // Too long or too short to square: geo's scaled computation.
        let d = Euclidean.distance(p, &Line::new(start, end));
        return d * d;
    }
    let r = (px * dx + py * dy) / length;
    if r <= 0.0 {
        px * px + py * py
    } else if r >= 1.0 {
        let (qx, qy) = (p.x - end.x, p.y - end.y);
        qx * qx + qy * qy
    } else {
        let cross = py * dx - px * dy;
        cross * cross / length
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{MassSpec, Mesh, ObjectModel, Primitive};
    use nalgebra::Point3;

    /// The union as it was first computed, one polygon per triangle into the overlay: the
    /// reference the edge-cancelling union must agree with.
    fn reference_union(view: &View) -> MultiPolygon<f64> {
        let polygons: Vec<Polygon<f64>> = view
            .triangles
            .iter()
            .map(|t| {
                let c = |i: u32| view.points[i as usize];
                let ring = vec![c(t[0]), c(t[1]), c(t[2]), c(t[0])];
                Polygon::new(LineString::new(ring), Vec::new())
            })
            .collect();
        geo::unary_union(&polygons)
    }

    fn holes(m: &MultiPolygon<f64>, min_area: f64) -> usize {
        m.0.iter()
            .flat_map(|p| p.interiors())
            .filter(|h| Polygon::new((*h).clone(), Vec::new()).unsigned_area() >= min_area)
            .count()
    }

    fn hole_count(m: &MultiPolygon<f64>) -> usize {
        m.0.iter().map(|p| p.interiors().len()).sum()
    }

    /// Checks one mesh in its three views against the reference union; returns the holes seen.
    fn agrees_with_the_reference(name: &str, mesh: &Mesh) -> usize {
        let world: Vec<[f64; 3]> = mesh.vertices().iter().map(|p| [p.x, p.y, p.z]).collect();
        let closed = mesh.report().watertight && mesh.report().winding_consistent;
        let mut seen = 0;
        for (u, v) in [(0, 1), (0, 2), (1, 2)] {
            let view = View::new(&world, mesh.triangles(), u, v, closed).expect("a view");
            let (exact, slow) = (view.exact_union(), reference_union(&view));
            let (a, b) = (exact.unsigned_area(), slow.unsigned_area());
            assert!(
                a > 0.0 && (a - b).abs() <= 1e-6 * b,
                "{name} {u}{v}: {a} vs {b}"
            );
            let min = MIN_RING_AREA * view.size * view.size;
            assert_eq!(holes(&exact, min), holes(&slow, min), "{name} {u}{v}");
            // Rasterised, the union grows by less than the tolerance and keeps its holes.
            let band = SIMPLIFY * view.size * slow.0.iter().map(perimeter).sum::<f64>();
            let raster = view.rasterised(&view.outline_edges());
            let r = raster.unsigned_area();
            assert!(
                r >= 0.99 * b && r <= 1.01 * b + band,
                "{name} {u}{v}: rasterised {r} vs {b} (band {band})"
            );
            assert_eq!(holes(&raster, min), holes(&slow, min), "{name} {u}{v}");
            // The silhouette: simplified, within the tolerance band of the exact union.
            let o = silhouette(&world, mesh.triangles(), u, v, closed);
            assert!(
                (o.unsigned_area() - b).abs() <= 0.01 * b + band,
                "{name} {u}{v}: drawn {} vs {b}",
                o.unsigned_area()
            );
            let drawn_holes = hole_count(&o);
            assert_eq!(drawn_holes, holes(&slow, min), "{name} {u}{v}: {o:?}");
            seen += drawn_holes;
        }
        seen
    }

    fn perimeter(p: &Polygon<f64>) -> f64 {
        use geo::{Euclidean, line_measures::LengthMeasurable};
        std::iter::once(p.exterior())
            .chain(p.interiors())
            .map(|r| r.length(&Euclidean))
            .sum()
    }

    fn mesh_file(path: &std::path::Path) -> Mesh {
        let (v, t) = crate::io::read_mesh_file(path).expect("reads the mesh");
        Mesh::new(v, t).expect("a mesh")
    }

    #[test]
    fn the_shipped_meshes_match_the_union_of_their_triangles() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let mug = mesh_file(&root.join("examples/meshes/mug.obj"));
        assert!(
            agrees_with_the_reference("mug", &mug) >= 1,
            "the handle's hole"
        );
        agrees_with_the_reference(
            "hammer",
            &mesh_file(&root.join("examples/meshes/hammer.obj")),
        );
        let mut files: Vec<_> = std::fs::read_dir(root.join("tests/data/meshes"))
            .expect("tests/data/meshes")
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "obj"))
            .collect();
        files.sort();
        assert!(!files.is_empty());
        for f in &files {
            agrees_with_the_reference(&f.display().to_string(), &mesh_file(f));
        }
        let rotated = ObjectModel::from_primitive(
            Primitive::Box {
                size: [0.06, 0.08, 0.15],
            },
            MassSpec::Mass(0.4),
        )
        .expect("box")
        .transformed(&nalgebra::Isometry3::rotation(nalgebra::Vector3::new(
            0.3, -0.5, 0.9,
        )));
        agrees_with_the_reference("rotated box", rotated.mesh());
    }

    #[test]
    fn the_ycb_cracker_box_matches_the_union_of_its_triangles() {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join("../shared/data/meshes/reference/ycb_CrackerBox.obj");
        let p = p.as_path();
        if !p.exists() {
            eprintln!("skipped: {} is absent", p.display());
            return;
        }
        agrees_with_the_reference("cracker box", &mesh_file(p));
    }

    #[test]
    fn nothing_finite_draws_nothing() {
        let nan = [f64::NAN, 0.0, 0.0];
        let tri = [[0, 1, 2]];
        for pts in [
            vec![],
            vec![nan, nan, nan],
            vec![[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]],
            vec![[0.0; 3], [f64::INFINITY, 0.0, 0.0], [0.0, 1.0, 0.0]],
        ] {
            assert!(silhouette(&pts, &tri, 0, 1, false).0.is_empty(), "{pts:?}");
        }
        // A NaN corner drops its triangle only; out-of-range indices likewise.
        let pts = vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], nan];
        let o = silhouette(&pts, &[[0, 1, 2], [0, 1, 3], [0, 9, 2]], 0, 1, false);
        assert_eq!((o.0.len(), hole_count(&o)), (1, 0));
        assert!((o.unsigned_area() - 0.5).abs() < 1e-9, "{o:?}");
    }

    proptest::proptest! {
        /// Triangles on a small grid (shared corners, shared and overlapping edges, both
        /// windings, folds): the edge-cancelling union is the union.
        #[test]
        fn any_triangle_soup_has_the_union_of_its_triangles(
            corners in proptest::collection::vec((0u8..6, 0u8..6), 3..30),
        ) {
            let pts: Vec<[f64; 3]> = corners
                .iter()
                .map(|&(x, y)| [f64::from(x), f64::from(y), 0.0])
                .collect();
            let tris: Vec<[u32; 3]> = (0..pts.len() as u32 / 3)
                .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
                .collect();
            if let Some(view) = View::new(&pts, &tris, 0, 1, false) {
                // The overlay snaps crossings to an integer grid about size / 2^30 fine, so two
                // unions of the same soup may differ by that times the outline's length (a few
                // 1e-9 here); a lost or doubled triangle would differ by at least 0.5.
                let noise = 1e-6 * view.size * view.size;
                let (a, b) = (view.exact_union().unsigned_area(), reference_union(&view).unsigned_area());
                proptest::prop_assert!((a - b).abs() <= noise, "{a} vs {b}");
                // Rasterised: never smaller, larger by less than half the tolerance all round.
                let reference = reference_union(&view);
                let band = 0.5 * SIMPLIFY * view.size * reference.0.iter().map(perimeter).sum::<f64>();
                let r = view.rasterised(&view.outline_edges()).unsigned_area();
                proptest::prop_assert!(r >= b - noise && r <= b + band + noise, "{r} vs {b} (band {band})");
            }
        }
    }

    /// Rows of disjoint spans on a small grid, from each row's breakpoints taken in pairs.
    fn rows_of(cuts: &[Vec<u8>]) -> (Vec<(u32, f64, f64)>, Vec<usize>) {
        let (mut merged, mut start) = (Vec::new(), Vec::new());
        for (j, row) in cuts.iter().enumerate() {
            start.push(merged.len());
            let mut xs = row.clone();
            xs.sort_unstable();
            xs.dedup();
            for pair in xs.chunks_exact(2) {
                merged.push((j as u32, f64::from(pair[0]), f64::from(pair[1])));
            }
        }
        start.push(merged.len());
        (merged, start)
    }

    /// The traced rings of rows of spans, lines as y.
    fn traced_rows(cuts: &[Vec<u8>]) -> (MultiPolygon<f64>, Vec<(Corner, Corner)>) {
        let (merged, start) = rows_of(cuts);
        let ends = row_outline(&merged, &start, cuts.len() as u32);
        let at = |&(j, x): &Corner| Coord { x, y: f64::from(j) };
        let polygons = traced(&ends)
            .iter()
            .map(|(outer, holes)| {
                Polygon::new(
                    outer.iter().map(at).collect(),
                    holes.iter().map(|h| h.iter().map(at).collect()).collect(),
                )
            })
            .collect();
        (MultiPolygon::new(polygons), ends)
    }

    proptest::proptest! {
        /// Rows of spans touching, nesting and pinching at corners: the traced rings are the
        /// general union of the same outline, every outer ring counter-clockwise around its
        /// holes.
        #[test]
        fn traced_rows_are_the_union_of_their_outline(
            cuts in proptest::collection::vec(proptest::collection::vec(0u8..9, 0..7), 1..8),
        ) {
            let (traced, ends) = traced_rows(&cuts);
            let order = |p: &Corner, q: &Corner| p.0.cmp(&q.0).then(p.1.total_cmp(&q.1));
            let mut corners: Vec<Corner> = ends.iter().flat_map(|&(p, q)| [p, q]).collect();
            corners.sort_by(order);
            corners.dedup_by(|p, q| order(p, q).is_eq());
            let index = |p: &Corner| corners.binary_search_by(|c| order(c, p)).unwrap() as u32;
            let points: Vec<Coord<f64>> =
                corners.iter().map(|&(j, x)| Coord { x, y: f64::from(j) }).collect();
            let general =
                positive_region(&points, ends.iter().map(|(p, q)| (index(p), index(q))).collect());
            let (a, b) = (traced.unsigned_area(), general.unsigned_area());
            proptest::prop_assert!((a - b).abs() < 1e-9, "{a} vs {b}: {traced:?}");
            let (mut merged, _) = rows_of(&cuts);
            let covered: f64 = merged.drain(..).map(|s| s.2 - s.1).sum();
            proptest::prop_assert!((a - covered).abs() < 1e-9, "{a} vs {covered}");
            use geo::Contains;
            for p in &traced.0 {
                proptest::prop_assert_eq!(
                    p.exterior().winding_order(),
                    Some(WindingOrder::CounterClockwise)
                );
                let outer = Polygon::new(p.exterior().clone(), Vec::new());
                for h in p.interiors() {
                    proptest::prop_assert_eq!(h.winding_order(), Some(WindingOrder::Clockwise));
                    proptest::prop_assert!(outer.contains(&Polygon::new(h.clone(), Vec::new())));
                }
            }
        }

        /// The integer keys sort as f64::total_cmp does and give the float back.
        #[test]
        fn ordered_keys_sort_as_total_cmp(a in proptest::num::f64::ANY, b in proptest::num::f64::ANY) {
            proptest::prop_assert_eq!(ordered(a).cmp(&ordered(b)), a.total_cmp(&b));
            proptest::prop_assert_eq!(unordered(ordered(a)).to_bits(), a.to_bits());
        }
    }

    proptest::proptest! {
        /// Our Ramer-Douglas-Peucker keeps the points geo's keeps.
        #[test]
        fn simplified_is_geos_simplify(
            exterior in proptest::collection::vec((-1.0f64..1.0, -1.0f64..1.0), 3..80),
            hole in proptest::collection::vec((-1.0f64..1.0, -1.0f64..1.0), 0..20),
            epsilon in 0.001f64..0.8,
        ) {
            use geo::Simplify;
            let ring = |c: &[(f64, f64)]| LineString::new(c.iter().map(|&(x, y)| Coord { x, y }).collect());
            let interiors = if hole.len() >= 3 { vec![ring(&hole)] } else { Vec::new() };
            let m = MultiPolygon::new(vec![Polygon::new(ring(&exterior), interiors)]);
            proptest::prop_assert_eq!(simplified(&m, epsilon), m.simplify(epsilon));
        }
    }

    #[test]
    fn rows_touching_at_a_corner_are_two_rings() {
        let (m, _) = traced_rows(&[vec![0, 1], vec![1, 2]]);
        assert_eq!(m.0.len(), 2, "{m:?}");
        for p in &m.0 {
            assert_eq!(p.exterior().0.len(), 5, "a closed square: {p:?}");
            assert!((p.unsigned_area() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn an_island_in_a_hole_is_its_own_polygon() {
        // A 5 x 5 square with a 3 x 3 hole holding a 1 x 1 island.
        let side = vec![0, 1, 4, 5];
        let (m, _) = traced_rows(&[
            vec![0, 5],
            side.clone(),
            vec![0, 1, 2, 3, 4, 5],
            side,
            vec![0, 5],
        ]);
        assert_eq!(m.0.len(), 2, "{m:?}");
        let mut areas: Vec<(f64, usize)> =
            m.0.iter()
                .map(|p| (p.unsigned_area(), p.interiors().len()))
                .collect();
        areas.sort_by(|a, b| a.0.total_cmp(&b.0));
        assert_eq!(areas, vec![(1.0, 0), (16.0, 1)], "{m:?}");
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
        let o = silhouette(&world, mesh.triangles(), 0, 1, false);
        assert_eq!(hole_count(&o), 1, "{o:?}");
        assert!((o.unsigned_area() - 8.0).abs() < 1e-9, "{o:?}");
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
        for (u, v) in [(0, 1), (0, 2), (1, 2)] {
            let all = silhouette(&world, model.mesh().triangles(), u, v, false);
            let front = silhouette(&world, model.mesh().triangles(), u, v, true);
            let (a, f) = (all.unsigned_area(), front.unsigned_area());
            assert!(
                a > 0.0 && (a - f).abs() < 1e-3 * a,
                "view {u}{v}: {a} vs {f}"
            );
        }
    }
}
