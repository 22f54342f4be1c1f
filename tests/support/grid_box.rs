//! Meshes generated for tests and benches, independent of the library's own tessellation.
//! Included with `#[path]` by the test and bench files that use it.

use nalgebra::Point3;

/// A box mesh whose every face is an n x n grid of quads (two triangles each), independent of the
/// library's tessellation.
pub fn grid_box(size: [f64; 3], n: usize) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    let mut v = Vec::new();
    let mut t = Vec::new();
    let h = size.map(|s| s / 2.0);
    // Each face: a fixed axis k with sign s, and in-plane axes (u, w) ordered so u x w = s e_k.
    for k in 0..3 {
        for s in [-1.0f64, 1.0] {
            let (u, w) = if s > 0.0 {
                ((k + 1) % 3, (k + 2) % 3)
            } else {
                ((k + 2) % 3, (k + 1) % 3)
            };
            let base = v.len() as u32;
            for i in 0..=n {
                for j in 0..=n {
                    let mut p = [0.0; 3];
                    p[k] = s * h[k];
                    p[u] = -h[u] + size[u] * i as f64 / n as f64;
                    p[w] = -h[w] + size[w] * j as f64 / n as f64;
                    v.push(Point3::new(p[0], p[1], p[2]));
                }
            }
            let idx = |i: usize, j: usize| base + (i * (n + 1) + j) as u32;
            for i in 0..n {
                for j in 0..n {
                    t.push([idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)]);
                    t.push([idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)]);
                }
            }
        }
    }
    (v, t)
}
