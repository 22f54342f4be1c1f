//! Reading meshes from OBJ (tobj), STL ASCII and binary (stl_io) and PLY ([`super::ply`]). Each
//! loader returns raw vertices (file units) and triangles; [`super::Mesh::new`] validates them.

use std::io::{BufReader, Cursor};
use std::path::Path;

use nalgebra::Point3;

use super::error::{GeometryError, MeshError, ParseError};
use super::mesh::RawMesh;

/// The mesh formats understood, chosen by file extension (case-insensitive).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront OBJ.
    Obj,
    /// STL, ASCII or binary.
    Stl,
    /// PLY, ASCII or binary.
    Ply,
}

impl MeshFormat {
    /// The format of a path by its extension.
    pub fn of_path(path: &Path) -> Result<MeshFormat, GeometryError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        match ext.as_str() {
            "obj" => Ok(MeshFormat::Obj),
            "stl" => Ok(MeshFormat::Stl),
            "ply" => Ok(MeshFormat::Ply),
            _ => Err(GeometryError::UnsupportedFormat {
                path: path.to_path_buf(),
                extension: ext,
            }),
        }
    }

    fn name(self) -> &'static str {
        match self {
            MeshFormat::Obj => "OBJ",
            MeshFormat::Stl => "STL",
            MeshFormat::Ply => "PLY",
        }
    }
}

/// Reads a mesh file into raw vertices (file units) and triangles.
pub fn read_mesh_file(path: &Path) -> Result<RawMesh, GeometryError> {
    let format = MeshFormat::of_path(path)?;
    let bytes = std::fs::read(path).map_err(|source| GeometryError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    if format == MeshFormat::Obj {
        // tobj renumbers positions by first use; find bad coordinates in the file's own order.
        if let Some(source) = obj_non_finite(&bytes) {
            return Err(GeometryError::Mesh {
                path: path.to_path_buf(),
                source,
            });
        }
    }
    read_mesh_bytes(&bytes, format).map_err(|source| GeometryError::Parse {
        path: path.to_path_buf(),
        format: format.name(),
        source,
    })
}

/// The first `v` line of an OBJ file with a non-finite coordinate, numbered from 0 in file order.
/// A line counts as a `v` line when its first whitespace-separated word is `v`, in the text as
/// decoded with replacement characters.
fn obj_non_finite(bytes: &[u8]) -> Option<MeshError> {
    let mut index = 0usize;
    // Splitting at `\n` first decodes each line as decoding the whole text would: no UTF-8
    // sequence spans a newline byte.
    for raw in bytes.split(|&b| b == b'\n') {
        if !may_be_vertex_line(raw) {
            continue;
        }
        let line = String::from_utf8_lossy(raw);
        let mut words = line.split_whitespace();
        if words.next() != Some("v") {
            continue;
        }
        if let Some(e) = non_finite_in(index, words) {
            return Some(e);
        }
        index += 1;
    }
    None
}

/// The error for `v` line `index` (from 0) whose words after `v` are `words`, when its first
/// three words are numbers and one of them is not finite.
fn non_finite_in<'a>(index: usize, words: impl Iterator<Item = &'a str>) -> Option<MeshError> {
    let c: Vec<f64> = words
        .take(3)
        .filter_map(|w| w.parse::<f64>().ok())
        .collect();
    (c.len() == 3 && c.iter().any(|x| !x.is_finite())).then(|| MeshError::NonFinite {
        vertex: index,
        x: c[0],
        y: c[1],
        z: c[2],
    })
}

/// False when the line's first word is certainly not `v`, judged on its bytes: after ASCII
/// blanks (all of them Unicode whitespace), an ASCII byte other than `v`, or `v` and then an
/// ASCII non-blank (`vt`, `vn`). Anything else (non-ASCII bytes included) is decided by the
/// exact test on the decoded line. Saves decoding and splitting the faces, normals and
/// texture coordinates, most of a file.
fn may_be_vertex_line(line: &[u8]) -> bool {
    let blank = |b: u8| matches!(b, b'\t' | b'\n' | 0x0b | 0x0c | b'\r' | b' ');
    let Some(start) = line.iter().position(|&b| !blank(b)) else {
        return false;
    };
    match (line.get(start), line.get(start + 1)) {
        (Some(b'v'), Some(&next)) => !next.is_ascii() || blank(next),
        (Some(b'v'), None) => true,
        (Some(first), _) => !first.is_ascii(),
        (None, _) => false,
    }
}

/// Parses mesh bytes of a known format; the error is the format's loader's.
pub fn read_mesh_bytes(bytes: &[u8], format: MeshFormat) -> Result<RawMesh, ParseError> {
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Ok((Vec::new(), Vec::new()));
    }
    match format {
        MeshFormat::Obj => read_obj(bytes),
        MeshFormat::Stl => read_stl(bytes),
        MeshFormat::Ply => Ok(super::ply::read_ply(bytes)?),
    }
}

fn read_obj(bytes: &[u8]) -> Result<RawMesh, ParseError> {
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let mut reader = BufReader::new(Cursor::new(bytes));
    // Materials are irrelevant to geometry; a missing .mtl must not fail the load.
    let (models, _materials) = tobj::load_obj_buf(&mut reader, &options, |_| {
        Ok((Vec::new(), Default::default()))
    })
    .map_err(ParseError::Obj)?;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for model in &models {
        let base = vertices.len() as u32;
        let m = &model.mesh;
        for p in m.positions.chunks_exact(3) {
            vertices.push(Point3::new(p[0] as f64, p[1] as f64, p[2] as f64));
        }
        for t in m.indices.chunks_exact(3) {
            triangles.push([base + t[0], base + t[1], base + t[2]]);
        }
    }
    Ok((vertices, triangles))
}

fn read_stl(bytes: &[u8]) -> Result<RawMesh, ParseError> {
    // Many CAD exporters start binary STL headers with "solid", which stl_io then takes for ASCII.
    // A file whose length matches the binary layout exactly is binary: hide the word from stl_io.
    let mut data = bytes.to_vec();
    let binary_len = data
        .get(80..84)
        .map(|c| 84 + 50 * u32::from_le_bytes([c[0], c[1], c[2], c[3]]) as u64);
    let is_binary = binary_len == Some(data.len() as u64);
    if is_binary {
        if data.starts_with(b"solid") {
            data[0] = b'#';
        }
    } else if data.starts_with(b"solid") && !data.starts_with(b"solid ") {
        // A nameless ASCII "solid" line: stl_io insists on a space after the keyword.
        data.splice(5..5, [b' ']);
    }
    let mut cursor = Cursor::new(data);
    let mesh = stl_io::read_stl(&mut cursor).map_err(ParseError::Stl)?;
    let vertices = mesh
        .vertices
        .iter()
        .map(|v| Point3::new(v.0[0] as f64, v.0[1] as f64, v.0[2] as f64))
        .collect();
    let triangles = mesh
        .faces
        .iter()
        .map(|f| f.vertices.map(|i| u32::try_from(i).unwrap_or(u32::MAX)))
        .collect();
    Ok((vertices, triangles))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first non-finite `v` line the straightforward way: decode, split lines, split words.
    fn non_finite_plainly(bytes: &[u8]) -> Option<MeshError> {
        let text = String::from_utf8_lossy(bytes);
        let mut index = 0usize;
        for line in text.lines() {
            let mut words = line.split_whitespace();
            if words.next() != Some("v") {
                continue;
            }
            if let Some(e) = non_finite_in(index, words) {
                return Some(e);
            }
            index += 1;
        }
        None
    }

    #[test]
    fn non_finite_vertices_are_found_in_file_order() {
        let cases: [&[u8]; 12] = [
            b"v 0 0 0\nv 1 inf 0\nf 1 2 1\n",
            b"vt 0 nan\nvn 0 0 inf\nv 0 0 0\n v 1 2 NaN\n",
            b"v 0 0 0\r\nv\t1e400 0 0\r\n",
            b"\x0bv 0 0 0\n\x0cv -inf 0 0\n",
            b"v 0 0\nv 1 2 x 3\nv 1 nan\n",
            b"v\xc2\xa01 2 inf\nv 0 0 0\nv 1 1 infinity\n",
            b"\xc2\xa0v 1 2 inf\n",
            b"v\xff 1 2 inf\nv 1 2 inf\n",
            b"\xe2\x80\nv 1 2 inf\n",
            b"v\n\nv 0 0 0 0\n# v 1 1 inf\nv 0 0 inf",
            b"vv 1 1 inf\nv1 1 inf\nv 2 2 inf\n",
            b"f 1 2 3\no x\ng y\n   \n",
        ];
        for bytes in cases {
            // Compared as text: a NaN coordinate is not equal to itself.
            assert_eq!(
                format!("{:?}", obj_non_finite(bytes)),
                format!("{:?}", non_finite_plainly(bytes)),
                "{:?}",
                String::from_utf8_lossy(bytes)
            );
        }
        assert!(matches!(
            obj_non_finite(cases[1]),
            Some(MeshError::NonFinite { vertex: 1, .. })
        ));
    }

    proptest::proptest! {
        #[test]
        fn the_byte_scan_finds_what_the_plain_scan_finds(
            lines in proptest::collection::vec(
                proptest::sample::select(vec![
                    "v 0 0 0", "v 1 inf 0", "vt 0 nan", "vn 0 0 inf", " v 1 2 nan", "\tv 1e999 0 0",
                    "v 1 2", "f 1 2 3", "# v inf inf inf", "v\u{a0}1 2 inf", "\u{a0}v 1 1 nan",
                    "v\u{2003}nan 0 0", "", "   ", "v", "vx 1 2 inf", "v 1 2 3 inf",
                ]),
                0..12,
            ),
            crlf in proptest::bool::ANY,
        ) {
            let text = lines.join(if crlf { "\r\n" } else { "\n" });
            proptest::prop_assert_eq!(
                format!("{:?}", obj_non_finite(text.as_bytes())),
                format!("{:?}", non_finite_plainly(text.as_bytes()))
            );
        }
    }

    #[test]
    fn ascii_stl_without_name() {
        let text = b"solid\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n";
        let (v, t) = read_mesh_bytes(text, MeshFormat::Stl).unwrap();
        assert_eq!(v.len(), 3);
        assert_eq!(t.len(), 1);
    }

    #[test]
    fn ascii_ply_quad() {
        let text = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
        let (v, t) = read_mesh_bytes(text.as_bytes(), MeshFormat::Ply).unwrap();
        assert_eq!(v.len(), 4);
        assert_eq!(t, vec![[0, 1, 2], [0, 2, 3]]);
    }
}
