//! Deterministic surface sampling, stratified by area.
//!
//! Sample i of n picks its triangle by the area-weighted cumulative distribution at (i + 1/2)/n
//! (systematic sampling: each triangle gets a share of samples proportional to its area), and its
//! point inside the triangle from the i-th term of the R2 low-discrepancy sequence (Roberts 2018,
//! based on the plastic number), mapped uniformly onto the triangle. No random numbers: the same
//! mesh and n give the same samples on every run and platform.

use nalgebra::{Point3, Vector3};

use super::mesh::Mesh;

/// One surface sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceSample {
    /// The sample's position on the surface.
    pub point: Point3<f64>,
    /// Outward unit normal of the triangle sampled.
    pub normal: Vector3<f64>,
    /// The triangle it lies on.
    pub triangle: usize,
}

const PLASTIC: f64 = 1.324_717_957_244_746;

/// The i-th point of the R2 sequence in the unit square.
pub(crate) fn r2(i: usize) -> (f64, f64) {
    let a1 = 1.0 / PLASTIC;
    let a2 = 1.0 / (PLASTIC * PLASTIC);
    let i = i as f64;
    ((0.5 + a1 * i).fract(), (0.5 + a2 * i).fract())
}

/// `n` area-stratified samples of the mesh surface (fewer only if the mesh has no area).
pub fn surface_samples(mesh: &Mesh, n: usize) -> Vec<SurfaceSample> {
    let mut cumulative = Vec::with_capacity(mesh.triangles().len());
    let mut total = 0.0;
    let mut normals = Vec::with_capacity(mesh.triangles().len());
    for t in 0..mesh.triangles().len() {
        let (nrm, area) = mesh.normal_and_area(t).unwrap_or((Vector3::z(), 0.0));
        total += area;
        cumulative.push(total);
        normals.push(nrm);
    }
    if total <= 0.0 || n == 0 {
        return Vec::new();
    }
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let target = (i as f64 + 0.5) / n as f64 * total;
        let t = cumulative
            .partition_point(|&c| c < target)
            .min(cumulative.len() - 1);
        let Some([a, b, c]) = mesh.corners(t) else {
            continue;
        };
        let (u, v) = r2(i);
        let su = u.sqrt();
        let p = a.coords * (1.0 - su) + b.coords * (su * (1.0 - v)) + c.coords * (su * v);
        out.push(SurfaceSample {
            point: Point3::from(p),
            normal: normals[t],
            triangle: t,
        });
    }
    out
}
