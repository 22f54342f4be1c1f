//! The PLY reader on every shared mesh (OBJ and STL) written as PLY in every encoding,
//! coordinate type and index type, with elements and properties the reader must skip: it reads
//! them back exactly, as the former reader (the ply-rs crate) did, and a file cut short is an
//! error. The repository and the shared data hold no PLY file of their own.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::Point3;
use prehensile_geometry::PlyError;
use prehensile_geometry::io::{MeshFormat, read_mesh_bytes, read_mesh_file};
use prehensile_geometry::ply::read_ply;

/// The encodings a test writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Encoding {
    Ascii,
    Little,
    Big,
}

/// How a test writes a PLY file.
#[derive(Clone, Copy, Debug)]
struct Style {
    encoding: Encoding,
    double: bool,
    length: &'static str,
    index: &'static str,
    extras: bool,
}

fn put(out: &mut Vec<u8>, style: Style, ty: &str, v: f64) {
    let big = style.encoding == Encoding::Big;
    macro_rules! bin {
        ($t:ty) => {{
            let x = v as $t;
            out.extend_from_slice(&if big {
                x.to_be_bytes()
            } else {
                x.to_le_bytes()
            });
        }};
    }
    match (style.encoding, ty) {
        (Encoding::Ascii, "float") => write!(ByteWriter(out), "{} ", v as f32).unwrap(),
        (Encoding::Ascii, "double") => write!(ByteWriter(out), "{} ", v).unwrap(),
        (Encoding::Ascii, _) => write!(ByteWriter(out), "{} ", v as i64).unwrap(),
        (_, "float") => bin!(f32),
        (_, "double") => bin!(f64),
        (_, "uchar") => bin!(u8),
        (_, "char") => bin!(i8),
        (_, "short") => bin!(i16),
        (_, "ushort") => bin!(u16),
        (_, "int") => bin!(i32),
        (_, "uint") => bin!(u32),
        _ => unreachable!("test type {ty}"),
    }
}

struct ByteWriter<'a>(&'a mut Vec<u8>);

impl std::fmt::Write for ByteWriter<'_> {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        self.0.extend_from_slice(s.as_bytes());
        Ok(())
    }
}

/// Writes vertices and triangles as PLY; with extras, a leading element, per-vertex normals
/// and colour, a quad made of each first two triangles sharing an edge is not attempted,
/// but a trailing `edge` element with a list is.
fn write_ply(v: &[Point3<f64>], t: &[[u32; 3]], style: Style) -> Vec<u8> {
    let coord = if style.double { "double" } else { "float" };
    let format = match style.encoding {
        Encoding::Ascii => "ascii",
        Encoding::Little => "binary_little_endian",
        Encoding::Big => "binary_big_endian",
    };
    let mut h = format!("ply\nformat {format} 1.0\ncomment written by a test\n");
    if style.extras {
        h += "obj_info made up\nelement material 2\nproperty uchar id\nproperty list ushort short codes\n";
    }
    h += &format!("element vertex {}\n", v.len());
    if style.extras {
        h += "property float nx\n";
    }
    for a in ["x", "y", "z"] {
        h += &format!("property {coord} {a}\n");
    }
    if style.extras {
        h += "property uchar red\nproperty char alpha\n";
    }
    h += &format!(
        "element face {}\nproperty list {} {} vertex_indices\n",
        t.len(),
        style.length,
        style.index
    );
    if style.extras {
        h += "property int flags\nelement edge 1\nproperty list uint double weights\nproperty ushort kind\n";
    }
    h += "end_header\n";
    let mut out = h.into_bytes();
    let line = |out: &mut Vec<u8>| {
        if style.encoding == Encoding::Ascii {
            out.push(b'\n');
        }
    };
    if style.extras {
        for id in 0..2 {
            put(&mut out, style, "uchar", id as f64);
            put(&mut out, style, "ushort", 2.0);
            put(&mut out, style, "short", -7.0);
            put(&mut out, style, "short", 300.0);
            line(&mut out);
        }
    }
    for (i, p) in v.iter().enumerate() {
        if style.extras {
            put(&mut out, style, "float", 0.25);
        }
        for c in [p.x, p.y, p.z] {
            put(&mut out, style, coord, c);
        }
        if style.extras {
            put(&mut out, style, "uchar", (i % 256) as f64);
            put(&mut out, style, "char", -1.0);
        }
        line(&mut out);
    }
    for f in t {
        put(&mut out, style, style.length, 3.0);
        for &i in f {
            put(&mut out, style, style.index, i as f64);
        }
        if style.extras {
            put(&mut out, style, "int", -3.0);
        }
        line(&mut out);
    }
    if style.extras {
        put(&mut out, style, "uint", 2.0);
        put(&mut out, style, "double", 0.5);
        put(&mut out, style, "double", 1.5);
        put(&mut out, style, "ushort", 9.0);
        line(&mut out);
    }
    out
}

fn styles() -> Vec<Style> {
    let mut all = Vec::new();
    for encoding in [Encoding::Ascii, Encoding::Little, Encoding::Big] {
        for double in [false, true] {
            for (length, index) in [("uchar", "int"), ("uchar", "uint"), ("int", "int")] {
                for extras in [false, true] {
                    all.push(Style {
                        encoding,
                        double,
                        length,
                        index,
                        extras,
                    });
                }
            }
        }
    }
    all
}

fn shared_meshes() -> Vec<std::path::PathBuf> {
    // The shared folder sits beside the repository root, two levels above this crate.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/meshes");
    let mut paths = Vec::new();
    for dir in ["pybullet", "reference"] {
        for entry in std::fs::read_dir(root.join(dir)).unwrap() {
            let p = entry.unwrap().path();
            if MeshFormat::of_path(&p).is_ok() {
                paths.push(p);
            }
        }
    }
    paths.sort();
    paths
}

/// Vertex and triangle counts and the sum of x + 2y + 3z over the vertices that the former
/// reader (the ply-rs crate, 0.1.3) returned for each shared mesh written as PLY in every
/// style of [`styles`]; all styles agreed.
const READ_BY_PLY_RS: [(&str, usize, usize, f64); 24] = [
    ("pb_domino.obj", 26, 48, 0.0),
    ("pb_jenga.obj", 24, 12, 0.0),
    ("pb_lego.obj", 1282, 2463, -1.180558097e2),
    ("pb_mug.obj", 446, 864, 9.984999592e1),
    ("pb_random_000.obj", 247, 474, 4.908419355e2),
    ("pb_random_001.obj", 167, 314, -1.328453197e2),
    ("pb_random_002.obj", 186, 348, 1.287452203e2),
    ("pb_teddy_vhacd.obj", 1246, 2432, 3.398147177e3),
    ("pb_torus.obj", 501, 1002, 8.852889901e-1),
    ("trimesh_angle_block.STL", 398, 704, -3.816201951e2),
    ("trimesh_busted.STL", 1941, 3878, 6.334226889e4),
    ("trimesh_featuretype.STL", 2010, 3476, 3.073485050e3),
    ("trimesh_idler_riser.STL", 803, 1572, 3.940193101e3),
    ("trimesh_plate_holes.STL", 618, 1252, 2.619544452e5),
    ("trimesh_teapot.stl", 480, 894, 2.686108632e4),
    ("ycb_Banana.obj", 7866, 15728, 4.286160539e2),
    ("ycb_CrackerBox.obj", 7866, 15728, 7.205502789e0),
    ("ycb_FoamBrick.obj", 7866, 15728, 5.645776396e1),
    ("ycb_Hammer_vhacd.obj", 120, 204, -1.138917789e1),
    ("ycb_MustardBottle.obj", 7866, 15728, 4.888487085e0),
    ("ycb_PowerDrill.obj", 7866, 15728, 2.742385738e3),
    ("ycb_Scissors.obj", 7860, 15728, 2.057855464e3),
    ("ycb_TennisBall_vhacd.obj", 314, 624, 4.345286557e1),
    ("ycb_TomatoSoupCan.obj", 7850, 15728, 8.753774203e1),
];

/// Every shared mesh (OBJ and STL, whose coordinates are 32-bit floats) written as PLY in
/// every encoding, coordinate type, index type and with skipped elements and properties reads
/// back exactly, and as the former reader read it.
#[test]
fn every_shared_mesh_written_as_ply_reads_back_exactly() {
    let paths = shared_meshes();
    assert_eq!(paths.len(), READ_BY_PLY_RS.len());
    for (path, (name, vertices, triangles, sum)) in paths.iter().zip(READ_BY_PLY_RS) {
        assert_eq!(path.file_name().unwrap().to_string_lossy(), name);
        let (v, t) = read_mesh_file(path).unwrap();
        for style in styles() {
            let (rv, rt) = read_mesh_bytes(&write_ply(&v, &t, style), MeshFormat::Ply).unwrap();
            assert_eq!((&rv, &rt), (&v, &t), "{name} {style:?}");
            assert_eq!((rv.len(), rt.len()), (vertices, triangles), "{name}");
            let got: f64 = rv.iter().map(|p| p.x + 2.0 * p.y + 3.0 * p.z).sum();
            assert!(
                (got - sum).abs() <= 1e-9 * sum.abs().max(1.0),
                "{name}: {got}"
            );
        }
    }
}

fn tetrahedron() -> ([Point3<f64>; 4], [[u32; 3]; 4]) {
    let v = [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.5, 0.0, 0.0),
        Point3::new(0.0, 1.25, 0.0),
        Point3::new(0.0, 0.0, 1.0),
    ];
    (v, [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
}

/// Cutting a binary file anywhere in its data, or a file of any encoding inside its header,
/// is an error that names where the data ends; nothing panics.
#[test]
fn a_cut_file_is_an_error_not_a_panic() {
    let (v, t) = tetrahedron();
    for style in styles() {
        let bytes = write_ply(&v, &t, style);
        let start = bytes
            .windows(11)
            .position(|w| w == b"end_header\n")
            .unwrap()
            + 11;
        for cut in 0..bytes.len() {
            let got = read_ply(&bytes[..cut]);
            if cut < start {
                assert!(
                    matches!(got, Err(PlyError::NotPly | PlyError::NoEndHeader)),
                    "{style:?} cut {cut}: {got:?}"
                );
            } else if style.encoding != Encoding::Ascii {
                assert!(
                    matches!(got, Err(PlyError::Truncated { .. })),
                    "{style:?} cut {cut}: {got:?}"
                );
            }
        }
        assert_eq!(read_ply(&bytes).unwrap(), (v.to_vec(), t.to_vec()));
    }
}
