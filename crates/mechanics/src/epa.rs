//! Expanding polytope: the facet of a convex body nearest the origin, from its support function
//! alone, in any dimension `D` (3 for planar grasps, 6 for spatial ones).
//!
//! The solver keeps an inner polytope `P` (the convex hull of support points found so far) as a
//! simplicial complex with facet adjacency. Each step takes the facet `f` of `P` whose plane is
//! nearest the origin (signed distance `d_f`, unit outward normal `u_f`) and queries the support
//! `h(u_f)`. Because `P` lies inside the body `K`, `d_f <= dist(0, boundary K) <= h(u_f)` when the
//! origin is inside; so:
//!
//! - `h(u_f) <= tol`: `K` lies in the half-space `u_f . x <= tol`, the origin is not (robustly)
//!   inside, and `u_f` is a direction the grasp cannot push along;
//! - `h(u_f) - d_f <= tol`: converged, `epsilon` is `d_f` to within the tolerance;
//! - otherwise the support point lies beyond `f` and is added: the facets it sees are removed
//!   and the horizon is coned to it (beneath-beyond). The same step serves the first phase, while
//!   the origin is still outside `P` (`d_f <= 0`).
//!
//! The start is a simplex grown greedily from support points: the widest coordinate direction
//! first, then directions orthogonal to the span so far; a body that stays flat in every
//! orthogonal direction is reported as [`EpaOutcome::Degenerate`]. Facet planes are solved
//! against the simplex centroid `c` (an interior point of every later `P`): the plane through the
//! vertices `v_k` is `n' . (x - c) = 1`, a `D x D` solve that also orients the normal outwards.
//!
//! Termination: every added point is a support point strictly beyond the current hull, and the
//! bodies here are polytopes with finitely many vertices; iteration and facet caps end any
//! pathological run with [`EpaOutcome::Failed`].

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use nalgebra::{SMatrix, SVector};

use super::linalg::solve_fixed;
use super::support_function::SupportFunction;

/// Vertex and facet ids are `u32`: a slimmer facet record is faster to move and compare.
type Id = u32;
const NONE: Id = Id::MAX;

/// Tolerances (relative to the body's scale) and caps of the solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpaSettings {
    /// A point sees a facet when it lies more than this above the facet's plane.
    pub visibility_tol: f64,
    /// Stop when the support gap `h(u_f) - d_f` is at most this.
    pub convergence_tol: f64,
    /// The origin is inside only when the inner polytope clears it by more than this.
    pub closure_tol: f64,
    /// Support queries at most.
    pub max_iterations: usize,
    /// Facets stored at most.
    pub max_facets: usize,
}

impl Default for EpaSettings {
    fn default() -> Self {
        EpaSettings {
            visibility_tol: 1e-12,
            convergence_tol: 1e-10,
            closure_tol: 1e-9,
            max_iterations: 20_000,
            max_facets: 400_000,
        }
    }
}

/// What to compute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Goal {
    /// The distance from the origin to the boundary (epsilon).
    Epsilon,
    /// Only whether the origin is inside: stop as soon as the inner polytope contains it.
    Containment,
}

/// The solver's result.
#[derive(Clone, Debug, PartialEq)]
pub enum EpaOutcome<const D: usize> {
    /// The origin is inside: `lower <= epsilon <= upper` (the gap is within the tolerance for
    /// [`Goal::Epsilon`]); `direction` is the outward normal of the nearest facet.
    Interior {
        /// Lower bound on epsilon.
        lower: f64,
        /// Upper bound on epsilon.
        upper: f64,
        /// Outward normal of the nearest facet.
        direction: SVector<f64, D>,
        /// Iterations run.
        iterations: usize,
    },
    /// The origin is not inside (outside, or on the boundary within the tolerance): the body lies
    /// in `direction . x <= support` with `support <= tol`.
    NotInterior {
        /// The separating direction.
        direction: SVector<f64, D>,
        /// The body's support value in `direction` (at most the tolerance).
        support: f64,
        /// Iterations run.
        iterations: usize,
    },
    /// The body is flat (lies in a hyperplane within the tolerance), so has no interior.
    Degenerate {
        /// Iterations run.
        iterations: usize,
    },
    /// An iteration or facet cap, or lost adjacency from rounding.
    Failed {
        /// What stopped the solver.
        reason: &'static str,
        /// Lower bound on epsilon when it stopped.
        lower: f64,
        /// Upper bound on epsilon when it stopped.
        upper: f64,
        /// Iterations run.
        iterations: usize,
    },
}

#[derive(Clone, Copy, Debug)]
struct Facet<const D: usize> {
    /// Vertex ids, ascending.
    v: [Id; D],
    /// `nb[k]`: the facet across the ridge that omits `v[k]`.
    nb: [Id; D],
    /// The plane is `np . (x - centre) = 1`; the unit outward normal is `np / len`.
    np: SVector<f64, D>,
    len: f64,
    /// Signed distance of the plane from the origin: the plane is `(np / len) . x = dist`.
    dist: f64,
    /// Bumped whenever the slot is reused, so stale heap entries can be told apart.
    generation: u32,
    seen: u32,
    alive: bool,
    visible: bool,
}

impl<const D: usize> Facet<D> {
    fn normal(&self) -> SVector<f64, D> {
        self.np / self.len
    }
}

/// A heap entry packed into one integer so that comparisons are single instructions: the
/// order-preserving bits of the distance, then the slot (ties break on it, for determinism),
/// then the slot's generation. Wrapped in `Reverse`: the least distance is on top.
type Entry = Reverse<u128>;

/// `x`'s bits as an unsigned integer whose order is `f64::total_cmp`'s.
fn ordered_bits(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 { !b } else { b | (1 << 63) }
}

fn entry(dist: f64, id: Id, generation: u32) -> Entry {
    Reverse(
        (u128::from(ordered_bits(dist)) << 64) | (u128::from(id) << 32) | u128::from(generation),
    )
}

/// `(distance, slot, generation)` of an entry.
fn unpack(e: &Entry) -> (f64, Id, u32) {
    let k = e.0;
    let bits = (k >> 64) as u64;
    let dist = if bits >> 63 == 1 {
        f64::from_bits(bits & !(1 << 63))
    } else {
        f64::from_bits(!bits)
    };
    (dist, (k >> 32) as u32, k as u32)
}

struct Polytope<const D: usize> {
    verts: Vec<SVector<f64, D>>,
    /// `(mix(i), mix2(i))` of each vertex id, computed once: ridge hashes combine them.
    keys: Vec<(u64, u64)>,
    facets: Vec<Facet<D>>,
    free: Vec<Id>,
    /// Candidates for the nearest facet. A facet farther than the best upper bound `upper` can
    /// never be the nearest (the nearest is within `upper`, and `upper` only falls), so it is
    /// not queued.
    heap: BinaryHeap<Entry>,
    upper: f64,
    /// Facets up to `upper + slack` are queued: rounding must not drop the nearest one.
    slack: f64,
    centre: SVector<f64, D>,
    stamp: u32,
    // Scratch buffers reused across steps.
    stack: Vec<Id>,
    visible: Vec<Id>,
    /// `(visible facet, slot, hidden neighbour)`.
    horizon: Vec<(Id, usize, Id)>,
    /// `(sub-ridge hashes, new facet, slot)`: the sub-ridge of the new facet omitting `v[slot]`.
    ridges: Vec<(u64, u64, Id, usize)>,
    /// Open-addressing table over `ridges`: `(stamp << 32) | (index + 1)`, or `MATCHED`; an
    /// entry from an older stamp counts as empty, so the table is never cleared.
    table: Vec<u64>,
}

/// A 64-bit mix of a vertex id (splitmix64): XOR of mixes hashes a vertex set.
fn mix(x: Id) -> u64 {
    let mut z = u64::from(x).wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A second, independent mix (summed, not XORed): two sub-ridges match when both hashes agree,
/// so a false match needs a 128-bit collision.
fn mix2(x: Id) -> u64 {
    let mut z = u64::from(x)
        .wrapping_mul(0xd6e8_feb8_6659_fd93)
        .wrapping_add(0x2545_f491_4f6c_dd1d);
    z = (z ^ (z >> 32)).wrapping_mul(0xd6e8_feb8_6659_fd93);
    z ^ (z >> 32)
}

const BROKEN: &str = "lost facet adjacency";

/// Runs the expanding polytope on `body` (see the module doc).
pub fn expand<const D: usize, S: SupportFunction<D>>(
    body: &S,
    goal: Goal,
    settings: &EpaSettings,
) -> EpaOutcome<D> {
    let scale = body.scale();
    if !(scale.is_finite() && scale > 0.0) || D == 0 {
        return EpaOutcome::Degenerate { iterations: 0 };
    }
    let tol_vis = settings.visibility_tol * scale;
    let tol_conv = settings.convergence_tol * scale;
    let tol_in = settings.closure_tol * scale;
    let Some((start, seed)) = initial_simplex(body, tol_in) else {
        return EpaOutcome::Degenerate { iterations: 0 };
    };
    let Some(mut poly) = Polytope::simplex(start) else {
        return EpaOutcome::Failed {
            reason: "degenerate starting simplex",
            lower: 0.0,
            upper: f64::INFINITY,
            iterations: 0,
        };
    };
    // Every support value in a unit direction bounds epsilon from above, and a facet farther
    // than that (plus the tolerance, against rounding) can never be the nearest: it is not
    // queued (the start's facets are queued regardless). A seed that already separates the
    // origin is not used: the main loop finds its own separating direction, as it would
    // without the seed.
    if seed > tol_in {
        poly.upper = seed;
    }
    poly.slack = tol_conv;
    let mut iterations = 0;
    loop {
        let Some((fi, d, u)) = poly.nearest() else {
            return EpaOutcome::Failed {
                reason: "no facets left",
                lower: 0.0,
                upper: poly.upper,
                iterations,
            };
        };
        if goal == Goal::Containment && d > tol_in {
            return EpaOutcome::Interior {
                lower: d,
                upper: poly.upper,
                direction: u,
                iterations,
            };
        }
        if iterations >= settings.max_iterations || poly.facets.len() > settings.max_facets {
            return EpaOutcome::Failed {
                reason: "iteration or facet cap reached",
                lower: d.max(0.0),
                upper: poly.upper,
                iterations,
            };
        }
        iterations += 1;
        let (s, h) = body.support(&u);
        if !h.is_finite() {
            return EpaOutcome::Failed {
                reason: "non-finite support value",
                lower: d.max(0.0),
                upper: poly.upper,
                iterations,
            };
        }
        poly.upper = poly.upper.min(h);
        if h <= tol_in {
            return EpaOutcome::NotInterior {
                direction: u,
                support: h,
                iterations,
            };
        }
        if h - d <= tol_conv {
            return EpaOutcome::Interior {
                lower: d,
                upper: h,
                direction: u,
                iterations,
            };
        }
        if poly.verts.len() >= NONE as usize {
            return EpaOutcome::Failed {
                reason: "too many vertices",
                lower: d.max(0.0),
                upper: poly.upper,
                iterations,
            };
        }
        if let Err(reason) = poly.add_point(fi, s, tol_vis) {
            return EpaOutcome::Failed {
                reason,
                lower: d.max(0.0),
                upper: poly.upper,
                iterations,
            };
        }
    }
}

/// The whole boundary of a convex body as simplices: [`hull`]'s answer.
#[derive(Clone, Debug, PartialEq)]
pub enum HullOutcome<const D: usize> {
    /// Every facet of the inner polytope is a supporting hyperplane of the body to within the
    /// tolerance, so the polytope is the body's hull: its vertices, its facets (`D` vertex ids
    /// each) and a point inside it.
    Complete {
        /// The hull's vertices.
        vertices: Vec<SVector<f64, D>>,
        /// The hull's facets, `D` vertex indices each.
        facets: Vec<[u32; D]>,
        /// A point inside the hull.
        interior: SVector<f64, D>,
        /// Iterations run.
        iterations: usize,
    },
    /// The body is flat (lies in a hyperplane within the tolerance): no interior, volume 0.
    Degenerate {
        /// Iterations run.
        iterations: usize,
    },
    /// A cap, or lost adjacency from rounding.
    Failed {
        /// What stopped the expansion.
        reason: &'static str,
        /// Iterations run.
        iterations: usize,
    },
}

/// The hull of `body` by the same beneath-beyond expansion as [`expand`], run until every facet
/// is confirmed (its support gap `h(u_f) - d_f` within the tolerance) instead of only the
/// nearest: every facet is queued (no upper bound prunes them), a confirmed facet leaves the
/// queue, and the run ends when the queue is empty. The origin need not be inside. Caps: support
/// queries at most `max_iterations + max_facets`, facets at most `max_facets`.
pub fn hull<const D: usize, S: SupportFunction<D>>(
    body: &S,
    settings: &EpaSettings,
) -> HullOutcome<D> {
    let scale = body.scale();
    if !(scale.is_finite() && scale > 0.0) || D == 0 {
        return HullOutcome::Degenerate { iterations: 0 };
    }
    let tol_vis = settings.visibility_tol * scale;
    let tol_conv = settings.convergence_tol * scale;
    let tol_flat = settings.closure_tol * scale;
    let Some((start, _)) = initial_simplex(body, tol_flat) else {
        return HullOutcome::Degenerate { iterations: 0 };
    };
    let Some(mut poly) = Polytope::simplex(start) else {
        return HullOutcome::Failed {
            reason: "degenerate starting simplex",
            iterations: 0,
        };
    };
    let cap = settings.max_iterations.saturating_add(settings.max_facets);
    let mut iterations = 0;
    while let Some((fi, d, u)) = poly.nearest() {
        if iterations >= cap || poly.facets.len() > settings.max_facets {
            return HullOutcome::Failed {
                reason: "iteration or facet cap reached",
                iterations,
            };
        }
        iterations += 1;
        let (s, h) = body.support(&u);
        if !h.is_finite() {
            return HullOutcome::Failed {
                reason: "non-finite support value",
                iterations,
            };
        }
        if h - d <= tol_conv {
            // A face of the body: it stays unless a later point sees it (then its slot is
            // reused with a new generation and the replacements are queued).
            poly.heap.pop();
            continue;
        }
        if poly.verts.len() >= NONE as usize {
            return HullOutcome::Failed {
                reason: "too many vertices",
                iterations,
            };
        }
        if let Err(reason) = poly.add_point(fi, s, tol_vis) {
            return HullOutcome::Failed { reason, iterations };
        }
    }
    let facets = poly
        .facets
        .iter()
        .filter(|f| f.alive)
        .map(|f| f.v)
        .collect();
    HullOutcome::Complete {
        interior: poly.centre,
        vertices: poly.verts,
        facets,
        iterations,
    }
}

fn unit<const D: usize>(k: usize) -> SVector<f64, D> {
    let mut e = SVector::<f64, D>::zeros();
    if k < D {
        e[k] = 1.0;
    }
    e
}

/// `D + 1` support points spanning the body and the least support value met (all in unit
/// directions, so it bounds epsilon from above), or `None` if the body is flat within `tol`.
fn initial_simplex<const D: usize, S: SupportFunction<D>>(
    body: &S,
    tol: f64,
) -> Option<(Vec<SVector<f64, D>>, f64)> {
    let mut seed = f64::INFINITY;
    let mut best: Option<(f64, SVector<f64, D>, SVector<f64, D>)> = None;
    for k in 0..D {
        let e = unit::<D>(k);
        let (a, ha) = body.support(&e);
        let (b, hb) = body.support(&-e);
        seed = seed.min(ha).min(hb);
        let w = ha + hb;
        if best.as_ref().is_none_or(|(bw, _, _)| w > *bw) {
            best = Some((w, b, a));
        }
    }
    let (w, lo, hi) = best?;
    if w.is_nan() || w <= tol {
        return None;
    }
    let mut pts = vec![lo, hi];
    let mut basis: Vec<SVector<f64, D>> = vec![(hi - lo) / (hi - lo).norm()];
    while pts.len() < D + 1 {
        let mut tried: Vec<SVector<f64, D>> = Vec::new();
        let mut found = None;
        for k in 0..D {
            let mut r = unit::<D>(k);
            for _ in 0..2 {
                for b in basis.iter().chain(tried.iter()) {
                    r -= b * b.dot(&r);
                }
            }
            let rn = r.norm();
            if rn < 1e-6 {
                continue;
            }
            let c = r / rn;
            let (sp, hp) = body.support(&c);
            let (sm, hm) = body.support(&-c);
            seed = seed.min(hp).min(hm);
            let dp = c.dot(&(sp - pts[0])).abs();
            let dm = c.dot(&(sm - pts[0])).abs();
            let (cand, dist) = if dp >= dm { (sp, dp) } else { (sm, dm) };
            if dist > tol {
                found = Some(cand);
                break;
            }
            tried.push(c);
        }
        let p = found?;
        let mut r = p - pts[0];
        for _ in 0..2 {
            for b in &basis {
                r -= b * b.dot(&r);
            }
        }
        let rn = r.norm();
        if rn.is_nan() || rn <= 0.0 {
            return None;
        }
        basis.push(r / rn);
        pts.push(p);
    }
    Some((pts, seed))
}

fn facet_from_plane<const D: usize>(
    v: [Id; D],
    nb: [Id; D],
    np: SVector<f64, D>,
    centre: &SVector<f64, D>,
) -> Option<Facet<D>> {
    let len = np.norm();
    if !(len.is_finite() && len > 0.0) {
        return None;
    }
    Some(Facet {
        v,
        nb,
        np,
        len,
        dist: (np.dot(centre) + 1.0) / len,
        generation: 0,
        seen: 0,
        alive: true,
        visible: false,
    })
}

/// The facet through the vertices `v`, by a `D x D` solve against the centre.
fn solve_facet<const D: usize>(
    verts: &[SVector<f64, D>],
    v: [Id; D],
    nb: [Id; D],
    centre: &SVector<f64, D>,
) -> Option<Facet<D>> {
    let mut a = SMatrix::<f64, D, D>::zeros();
    for (r, &vi) in v.iter().enumerate() {
        let row = verts.get(vi as usize)? - centre;
        for c in 0..D {
            a[(r, c)] = row[c];
        }
    }
    let np = solve_fixed(a, SVector::<f64, D>::repeat(1.0))?;
    facet_from_plane(v, nb, np, centre)
}

impl<const D: usize> Polytope<D> {
    fn simplex(verts: Vec<SVector<f64, D>>) -> Option<Polytope<D>> {
        let n = verts.len();
        if n != D + 1 {
            return None;
        }
        let centre = verts
            .iter()
            .fold(SVector::<f64, D>::zeros(), |acc, v| acc + v)
            / n as f64;
        let keys = (0..n as Id).map(|i| (mix(i), mix2(i))).collect();
        let mut poly = Polytope {
            verts,
            keys,
            facets: Vec::with_capacity(256),
            free: Vec::new(),
            heap: BinaryHeap::with_capacity(256),
            upper: f64::INFINITY,
            slack: 0.0,
            centre,
            stamp: 0,
            stack: Vec::new(),
            visible: Vec::new(),
            horizon: Vec::new(),
            ridges: Vec::new(),
            table: Vec::new(),
        };
        for omit in 0..n {
            let mut v = [0; D];
            let mut nb = [0; D];
            let mut pos = 0;
            for k in 0..n {
                if k != omit {
                    // The facet across the ridge that omits vertex k is the one omitting k.
                    *v.get_mut(pos)? = k as Id;
                    *nb.get_mut(pos)? = k as Id;
                    pos += 1;
                }
            }
            let f = solve_facet(&poly.verts, v, nb, &poly.centre)?;
            poly.alloc(f);
        }
        Some(poly)
    }

    /// The live facet whose plane is nearest the origin: id, signed distance, unit normal.
    fn nearest(&mut self) -> Option<(usize, f64, SVector<f64, D>)> {
        while let Some(top) = self.heap.peek() {
            let (dist, id, generation) = unpack(top);
            match self.facets.get(id as usize) {
                Some(f) if f.alive && f.generation == generation => {
                    return Some((id as usize, dist, f.normal()));
                }
                _ => {
                    self.heap.pop();
                }
            }
        }
        None
    }

    fn alloc(&mut self, mut f: Facet<D>) -> Id {
        let id = match self.free.pop() {
            Some(i) if (i as usize) < self.facets.len() => {
                let slot = &mut self.facets[i as usize];
                f.generation = slot.generation.wrapping_add(1);
                *slot = f;
                i
            }
            _ => {
                self.facets.push(f);
                (self.facets.len() - 1) as Id
            }
        };
        if f.dist <= self.upper + self.slack {
            self.heap.push(entry(f.dist, id, f.generation));
        }
        id
    }

    fn facet(&self, id: Id) -> Result<&Facet<D>, &'static str> {
        self.facets.get(id as usize).ok_or(BROKEN)
    }

    fn facet_mut(&mut self, id: Id) -> Result<&mut Facet<D>, &'static str> {
        self.facets.get_mut(id as usize).ok_or(BROKEN)
    }

    /// Adds point `p`, which lies beyond facet `start`: removes the facets it sees and cones the
    /// horizon to it.
    fn add_point(
        &mut self,
        start: usize,
        p: SVector<f64, D>,
        tol_vis: f64,
    ) -> Result<(), &'static str> {
        let pi = self.verts.len() as Id;
        self.verts.push(p);
        self.keys.push((mix(pi), mix2(pi)));
        let pc = p - self.centre;
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            for f in &mut self.facets {
                f.seen = 0;
            }
            self.table.iter_mut().for_each(|e| *e = 0);
            self.stamp = 1;
        }
        let stamp = self.stamp;
        self.stack.clear();
        self.visible.clear();
        self.horizon.clear();
        let start = start as Id;
        {
            let f = self.facet_mut(start)?;
            f.seen = stamp;
            f.visible = true;
        }
        self.stack.push(start);
        while let Some(g) = self.stack.pop() {
            self.visible.push(g);
            let nbs = self.facet(g)?.nb;
            for (k, &o) in nbs.iter().enumerate() {
                let fo = self.facets.get_mut(o as usize).ok_or(BROKEN)?;
                if !fo.alive {
                    return Err(BROKEN);
                }
                if fo.seen != stamp {
                    fo.seen = stamp;
                    // Distance of p above the plane, times len: np . (p - c) - 1.
                    fo.visible = fo.np.dot(&pc) - 1.0 > tol_vis * fo.len;
                    if fo.visible {
                        self.stack.push(o);
                    }
                }
                if !fo.visible {
                    self.horizon.push((g, k, o));
                }
            }
        }
        self.ridges.clear();
        let horizon = std::mem::take(&mut self.horizon);
        let mut result = Ok(());
        for &(g, k, o) in &horizon {
            if let Err(e) = self.cone_ridge(g, k, o, pi, &pc) {
                result = Err(e);
                break;
            }
        }
        self.horizon = horizon;
        result?;
        for i in 0..self.visible.len() {
            let g = self.visible[i];
            self.facet_mut(g)?.alive = false;
        }
        self.match_ridges()?;
        // Removed facets are recycled only now that the new ones are linked.
        self.free.extend_from_slice(&self.visible);
        Ok(())
    }

    /// The new facet on horizon ridge `(g, k)` (the ridge of visible `g` omitting `v[k]`, shared
    /// with hidden `o`) and the new vertex `pi`, the largest id so far: its vertex list is the
    /// ridge followed by `pi`, still ascending.
    ///
    /// Its plane is in the pencil of the planes of `g` and `o` (both contain the ridge):
    /// `t np_g + (1 - t) np_o` with `t` fixed by passing through `p`. O(D) instead of a solve;
    /// the solve is the fallback when the pencil is ill-conditioned.
    fn cone_ridge(
        &mut self,
        g: Id,
        k: usize,
        o: Id,
        pi: Id,
        pc: &SVector<f64, D>,
    ) -> Result<(), &'static str> {
        let (gv, gnp) = {
            let fg = self.facet(g)?;
            (fg.v, fg.np)
        };
        let onp = self.facet(o)?.np;
        let mut v = [NONE; D];
        let mut pos = 0;
        for (j, &x) in gv.iter().enumerate() {
            if j != k {
                *v.get_mut(pos).ok_or(BROKEN)? = x;
                pos += 1;
            }
        }
        *v.get_mut(pos).ok_or(BROKEN)? = pi;
        let mut nb = [NONE; D];
        *nb.get_mut(pos).ok_or(BROKEN)? = o;
        let a = gnp.dot(pc);
        let b = onp.dot(pc);
        let gap = a - b;
        let pencil = if gap > 1e-6 * (a.abs() + b.abs()) {
            let t = (1.0 - b) / gap;
            facet_from_plane(v, nb, gnp * t + onp * (1.0 - t), &self.centre)
        } else {
            None
        };
        let facet = match pencil {
            Some(f) => f,
            None => solve_facet(&self.verts, v, nb, &self.centre).ok_or("degenerate facet")?,
        };
        let id = self.alloc(facet);
        let fo = self.facet_mut(o)?;
        let slot = fo.nb.iter().position(|&x| x == g).ok_or(BROKEN)?;
        fo.nb[slot] = id;
        // Sub-ridges through the new vertex (drop one ridge vertex): hashed by XOR, so each is
        // the ridge's hash with one vertex mixed out.
        let mut ks = [(0u64, 0u64); D];
        for (k, &x) in ks.iter_mut().zip(v.iter().take(pos)) {
            *k = *self.keys.get(x as usize).ok_or(BROKEN)?;
        }
        let (h1, h2) = ks.iter().take(pos).fold((0u64, 0u64), |(a, b), &(k1, k2)| {
            (a ^ k1, b.wrapping_add(k2))
        });
        for (j, &(k1, k2)) in ks.iter().take(pos).enumerate() {
            self.ridges.push((h1 ^ k1, h2.wrapping_sub(k2), id, j));
        }
        Ok(())
    }

    /// Pairs the new facets across their sub-ridges through the new vertex: each sub-ridge must
    /// occur exactly twice (a closed horizon). Hashing keeps this linear; two independent 64-bit
    /// hashes of the vertex set must both agree.
    fn match_ridges(&mut self) -> Result<(), &'static str> {
        const TOMBSTONE: u64 = 0xffff_ffff;
        let n = self.ridges.len();
        let size = (2 * n).next_power_of_two().max(8);
        if self.table.len() < size {
            self.table.clear();
            self.table.resize(size, 0);
        }
        let mask = self.table.len() - 1;
        let stamp = u64::from(self.stamp);
        let mut open = 0usize;
        for i in 0..n {
            let (h, g, id, slot) = self.ridges[i];
            let mut pos = (h >> 17) as usize & mask;
            loop {
                let e = self.table[pos];
                if e >> 32 != stamp {
                    // Empty: written under an older stamp.
                    self.table[pos] = (stamp << 32) | (i as u64 + 1);
                    open += 1;
                    break;
                }
                let low = e & 0xffff_ffff;
                if low != TOMBSTONE
                    && let Some(&(h2, g2, id2, slot2)) = self.ridges.get(low as usize - 1)
                    && h2 == h
                    && g2 == g
                {
                    self.table[pos] = (stamp << 32) | TOMBSTONE;
                    open -= 1;
                    self.facet_mut(id)?.nb[slot] = id2;
                    self.facet_mut(id2)?.nb[slot2] = id;
                    break;
                }
                pos = (pos + 1) & mask;
            }
        }
        if open != 0 {
            return Err("unmatched ridge");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::support_function::ConvexHullSupport;
    use nalgebra::{Vector2, Vector3};

    #[test]
    fn square_around_origin() {
        let pts = [
            Vector2::new(1.0, 0.0),
            Vector2::new(0.0, 2.0),
            Vector2::new(-3.0, 0.0),
            Vector2::new(0.0, -1.0),
        ];
        match expand(
            &ConvexHullSupport::new(&pts),
            Goal::Epsilon,
            &EpaSettings::default(),
        ) {
            EpaOutcome::Interior { lower, .. } => {
                // Nearest edge: from (1, 0) to (0, -1), at distance 1/sqrt 2.
                assert!((lower - 0.5f64.sqrt()).abs() < 1e-9, "{lower}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn origin_outside_and_flat_bodies() {
        let pts = [
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(2.0, 1.0, 0.0),
            Vector3::new(2.0, 0.0, 1.0),
            Vector3::new(2.0, -1.0, -1.0),
        ];
        let r = expand(
            &ConvexHullSupport::new(&pts),
            Goal::Epsilon,
            &EpaSettings::default(),
        );
        assert!(matches!(r, EpaOutcome::NotInterior { .. }), "{r:?}");
        let flat = [
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(-1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(0.0, -1.0, 0.0),
        ];
        let r = expand(
            &ConvexHullSupport::new(&flat),
            Goal::Epsilon,
            &EpaSettings::default(),
        );
        assert!(matches!(r, EpaOutcome::Degenerate { .. }), "{r:?}");
    }

    #[test]
    fn cube_in_three_dimensions() {
        let mut pts = Vec::new();
        for x in [-1.0, 1.0] {
            for y in [-1.0, 1.0] {
                for z in [-1.0, 1.0] {
                    pts.push(Vector3::new(x * 2.0, y, z * 3.0));
                }
            }
        }
        match expand(
            &ConvexHullSupport::new(&pts),
            Goal::Epsilon,
            &EpaSettings::default(),
        ) {
            EpaOutcome::Interior {
                lower, direction, ..
            } => {
                assert!((lower - 1.0).abs() < 1e-9);
                assert!((direction.y.abs() - 1.0).abs() < 1e-9);
            }
            other => panic!("{other:?}"),
        }
    }
}
