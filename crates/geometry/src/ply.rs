//! A reader for PLY files (Greg Turk, "The PLY Polygon File Format", 1994): the `ascii`,
//! `binary_little_endian` and `binary_big_endian` encodings. It keeps the `x`, `y` and `z`
//! properties of the `vertex` element and the `vertex_indices` (or `vertex_index`) list of the
//! `face` element, fan-triangulating polygons; every other element and property is skipped by
//! its declared type. Errors name the header line or the element and its index, never the
//! file's bytes, which may be binary or very long.

use nalgebra::Point3;

use super::io::RawMesh;

/// Why a PLY file cannot be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlyError {
    /// The first line is not `ply`.
    #[error("the first line is not `ply`")]
    NotPly,
    /// The header never reaches its `end_header` line.
    #[error("the header has no `end_header` line")]
    NoEndHeader,
    /// A header line is not valid UTF-8 text.
    #[error("header line {line} is not text")]
    HeaderNotText {
        /// The line, numbered from 1.
        line: usize,
    },
    /// The `format` line is missing, repeated or names an unknown encoding.
    #[error(
        "header line {line}: expected `format ascii 1.0`, `format binary_little_endian 1.0` or `format binary_big_endian 1.0` once, before `end_header`"
    )]
    Format {
        /// The line, numbered from 1.
        line: usize,
    },
    /// A header line does not have the shape its keyword demands.
    #[error("header line {line}: expected {expected}")]
    HeaderLine {
        /// The line, numbered from 1.
        line: usize,
        /// The shape the line should have.
        expected: &'static str,
    },
    /// A property names a type PLY does not define.
    #[error(
        "header line {line}: unknown property type (expected char, uchar, short, ushort, int, uint, float, double or int8 ... float64)"
    )]
    UnknownType {
        /// The line, numbered from 1.
        line: usize,
    },
    /// A list's length is declared with a floating-point type.
    #[error("header line {line}: a list's length must have an integer type")]
    FloatListLength {
        /// The line, numbered from 1.
        line: usize,
    },
    /// A property line before any element line.
    #[error("header line {line}: a property before any `element` line")]
    PropertyOutsideElement {
        /// The line, numbered from 1.
        line: usize,
    },
    /// The vertex element lacks a coordinate, or declares it as a list.
    #[error("the vertex element has no numeric `{axis}` property")]
    MissingCoordinate {
        /// `x`, `y` or `z`.
        axis: char,
    },
    /// The face element has no integer list of vertex indices.
    #[error("the face element has no `vertex_indices` list of integers")]
    MissingIndices,
    /// The data ends before every declared element is read.
    #[error("the data ends inside {element} {index} (the header declares {count})")]
    Truncated {
        /// The element's name.
        element: String,
        /// The element's index, from 0.
        index: usize,
        /// How many the header declares.
        count: usize,
    },
    /// An ASCII value is not a number of its declared type.
    #[error("{element} {index}: a value is not a number of its declared type")]
    BadNumber {
        /// The element's name.
        element: String,
        /// The element's index, from 0.
        index: usize,
    },
    /// A list declares a negative length.
    #[error("{element} {index}: a list has a negative length")]
    NegativeLength {
        /// The element's name.
        element: String,
        /// The element's index, from 0.
        index: usize,
    },
    /// A face refers to a vertex by a negative index or one beyond 32 bits.
    #[error("face {face} has a negative or huge index {index}")]
    BadIndex {
        /// The face, from 0.
        face: usize,
        /// The index as read.
        index: i64,
    },
}

/// The scalar types of the PLY format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(word: &str) -> Option<Scalar> {
        Some(match word {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }
}

/// A declared property: a scalar, or a list with its length type and item type.
#[derive(Debug, Clone, Copy)]
enum Kind {
    Scalar(Scalar),
    List(Scalar, Scalar),
}

#[derive(Debug)]
struct Property {
    name: String,
    kind: Kind,
}

#[derive(Debug)]
struct Element {
    name: String,
    count: usize,
    properties: Vec<Property>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Encoding {
    Ascii,
    Little,
    Big,
}

/// The header, and where its data begins.
struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    data_start: usize,
}

fn parse_header(bytes: &[u8]) -> Result<Header, PlyError> {
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut at = 0usize;
    let mut number = 0usize;
    loop {
        let Some(len) = bytes[at..].iter().position(|&b| b == b'\n') else {
            return Err(if number == 0 {
                PlyError::NotPly
            } else {
                PlyError::NoEndHeader
            });
        };
        number += 1;
        let raw = &bytes[at..at + len];
        at += len + 1;
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        let line =
            std::str::from_utf8(raw).map_err(|_| PlyError::HeaderNotText { line: number })?;
        let words: Vec<&str> = line.split_ascii_whitespace().collect();
        if number == 1 {
            if words != ["ply"] {
                return Err(PlyError::NotPly);
            }
            continue;
        }
        let bad = |expected| PlyError::HeaderLine {
            line: number,
            expected,
        };
        match words.first().copied() {
            None | Some("comment") | Some("obj_info") => {}
            Some("format") => {
                let found = match words.get(1..) {
                    Some(["ascii", _]) => Encoding::Ascii,
                    Some(["binary_little_endian", _]) => Encoding::Little,
                    Some(["binary_big_endian", _]) => Encoding::Big,
                    _ => return Err(PlyError::Format { line: number }),
                };
                if encoding.replace(found).is_some() {
                    return Err(PlyError::Format { line: number });
                }
            }
            Some("element") => {
                let [_, name, count] = words[..] else {
                    return Err(bad("`element <name> <count>`"));
                };
                let count = count
                    .parse()
                    .map_err(|_| bad("`element <name> <count>` with a whole count"))?;
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    properties: Vec::new(),
                });
            }
            Some("property") => {
                let kind_of =
                    |w: &str| Scalar::parse(w).ok_or(PlyError::UnknownType { line: number });
                let (kind, name) = match words[..] {
                    [_, "list", length, item, name] => {
                        let length = kind_of(length)?;
                        if !length.is_integer() {
                            return Err(PlyError::FloatListLength { line: number });
                        }
                        (Kind::List(length, kind_of(item)?), name)
                    }
                    [_, "list", ..] => {
                        return Err(bad("`property list <length type> <item type> <name>`"));
                    }
                    [_, ty, name] => (Kind::Scalar(kind_of(ty)?), name),
                    _ => return Err(bad("`property <type> <name>`")),
                };
                let Some(element) = elements.last_mut() else {
                    return Err(PlyError::PropertyOutsideElement { line: number });
                };
                element.properties.push(Property {
                    name: name.to_string(),
                    kind,
                });
            }
            Some("end_header") => {
                if words.len() != 1 {
                    return Err(bad("`end_header` alone"));
                }
                let encoding = encoding.ok_or(PlyError::Format { line: number })?;
                return Ok(Header {
                    encoding,
                    elements,
                    data_start: at,
                });
            }
            Some(_) => {
                return Err(bad(
                    "`format`, `comment`, `obj_info`, `element`, `property` or `end_header`",
                ));
            }
        }
    }
}

/// What went wrong reading one value; the caller adds the element.
enum Fault {
    Truncated,
    BadNumber,
}

/// The values of the data section, one at a time.
trait Values {
    fn next(&mut self, ty: Scalar) -> Result<f64, Fault>;
}

/// The whitespace-separated words of an ASCII data section.
struct Ascii<'a> {
    rest: &'a [u8],
}

impl<'a> Ascii<'a> {
    fn word(&mut self) -> Option<&'a [u8]> {
        let start = self.rest.iter().position(|b| !b.is_ascii_whitespace())?;
        let rest = &self.rest[start..];
        let len = rest
            .iter()
            .position(|b| b.is_ascii_whitespace())
            .unwrap_or(rest.len());
        self.rest = &rest[len..];
        Some(&rest[..len])
    }
}

impl Values for Ascii<'_> {
    fn next(&mut self, ty: Scalar) -> Result<f64, Fault> {
        let word = self.word().ok_or(Fault::Truncated)?;
        let word = std::str::from_utf8(word).map_err(|_| Fault::BadNumber)?;
        // Each type parses as itself, so an out-of-range integer is an error and a float
        // rounds as the writer's float did.
        let value = match ty {
            Scalar::I8 => word.parse::<i8>().map(f64::from).ok(),
            Scalar::U8 => word.parse::<u8>().map(f64::from).ok(),
            Scalar::I16 => word.parse::<i16>().map(f64::from).ok(),
            Scalar::U16 => word.parse::<u16>().map(f64::from).ok(),
            Scalar::I32 => word.parse::<i32>().map(f64::from).ok(),
            Scalar::U32 => word.parse::<u32>().map(f64::from).ok(),
            Scalar::F32 => word.parse::<f32>().map(f64::from).ok(),
            Scalar::F64 => word.parse::<f64>().ok(),
        };
        value.ok_or(Fault::BadNumber)
    }
}

struct Binary<'a> {
    data: &'a [u8],
    big_endian: bool,
}

impl Binary<'_> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], Fault> {
        let (head, rest) = self.data.split_first_chunk::<N>().ok_or(Fault::Truncated)?;
        self.data = rest;
        let mut bytes = *head;
        if self.big_endian {
            bytes.reverse();
        }
        Ok(bytes)
    }
}

impl Values for Binary<'_> {
    fn next(&mut self, ty: Scalar) -> Result<f64, Fault> {
        // Bytes are put in little-endian order by `take`.
        Ok(match ty {
            Scalar::I8 => f64::from(i8::from_le_bytes(self.take()?)),
            Scalar::U8 => f64::from(u8::from_le_bytes(self.take()?)),
            Scalar::I16 => f64::from(i16::from_le_bytes(self.take()?)),
            Scalar::U16 => f64::from(u16::from_le_bytes(self.take()?)),
            Scalar::I32 => f64::from(i32::from_le_bytes(self.take()?)),
            Scalar::U32 => f64::from(u32::from_le_bytes(self.take()?)),
            Scalar::F32 => f64::from(f32::from_le_bytes(self.take()?)),
            Scalar::F64 => f64::from_le_bytes(self.take()?),
        })
    }
}

/// Where the kept properties sit in their element's property list.
enum Role {
    Vertex { axes: [usize; 3] },
    Face { indices: usize },
    Skipped,
}

fn role_of(element: &Element) -> Result<Role, PlyError> {
    let position = |name: &str| element.properties.iter().position(|p| p.name == name);
    match element.name.as_str() {
        "vertex" => {
            let mut axes = [0; 3];
            for (slot, axis) in axes.iter_mut().zip(['x', 'y', 'z']) {
                let at = position(&axis.to_string())
                    .filter(|&i| matches!(element.properties[i].kind, Kind::Scalar(_)))
                    .ok_or(PlyError::MissingCoordinate { axis })?;
                *slot = at;
            }
            Ok(Role::Vertex { axes })
        }
        "face" => {
            let indices = position("vertex_indices")
                .or_else(|| position("vertex_index"))
                .filter(|&i| {
                    matches!(element.properties[i].kind, Kind::List(_, item) if item.is_integer())
                })
                .ok_or(PlyError::MissingIndices)?;
            Ok(Role::Face { indices })
        }
        _ => Ok(Role::Skipped),
    }
}

/// Reads the PLY file in `bytes` into raw vertices (file units) and triangles.
pub fn read_ply(bytes: &[u8]) -> Result<RawMesh, PlyError> {
    let header = parse_header(bytes)?;
    let data = &bytes[header.data_start..];
    let mut ascii;
    let mut binary;
    let values: &mut dyn Values = match header.encoding {
        Encoding::Ascii => {
            ascii = Ascii { rest: data };
            &mut ascii
        }
        Encoding::Little | Encoding::Big => {
            binary = Binary {
                data,
                big_endian: header.encoding == Encoding::Big,
            };
            &mut binary
        }
    };
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    let mut row = Vec::new();
    let mut list = Vec::new();
    for element in &header.elements {
        if element.count == 0 {
            continue;
        }
        let role = role_of(element)?;
        // A count from a damaged header must not reserve gigabytes: the data bounds it.
        let bound = data.len() / 2 + 1;
        match role {
            Role::Vertex { .. } => vertices.reserve(element.count.min(bound)),
            Role::Face { .. } => triangles.reserve(element.count.min(bound)),
            Role::Skipped => {}
        }
        for index in 0..element.count {
            let fault = |f| match f {
                Fault::Truncated => PlyError::Truncated {
                    element: element.name.clone(),
                    index,
                    count: element.count,
                },
                Fault::BadNumber => PlyError::BadNumber {
                    element: element.name.clone(),
                    index,
                },
            };
            row.clear();
            list.clear();
            for (at, property) in element.properties.iter().enumerate() {
                match property.kind {
                    Kind::Scalar(ty) => row.push(values.next(ty).map_err(fault)?),
                    Kind::List(length, item) => {
                        let n = values.next(length).map_err(fault)?;
                        if n < 0.0 {
                            return Err(PlyError::NegativeLength {
                                element: element.name.clone(),
                                index,
                            });
                        }
                        let keep = matches!(role, Role::Face { indices } if indices == at);
                        for _ in 0..n as usize {
                            let v = values.next(item).map_err(fault)?;
                            if keep {
                                list.push(v);
                            }
                        }
                        row.push(n);
                    }
                }
            }
            match role {
                Role::Vertex { axes } => {
                    let [x, y, z] = axes.map(|a| row[a]);
                    vertices.push(Point3::new(x, y, z));
                }
                Role::Face { .. } => fan(&list, index, &mut triangles)?,
                Role::Skipped => {}
            }
        }
    }
    Ok((vertices, triangles))
}

/// Appends the fan triangulation of one face's polygon (PLY polygons are planar and convex in
/// practice); faces of fewer than three vertices add nothing.
fn fan(polygon: &[f64], face: usize, triangles: &mut Vec<[u32; 3]>) -> Result<(), PlyError> {
    // The items are integers of at most 32 bits, so the f64 holds them exactly.
    let index = |v: f64| {
        u32::try_from(v as i64).map_err(|_| PlyError::BadIndex {
            face,
            index: v as i64,
        })
    };
    if let [first, rest @ ..] = polygon
        && rest.len() >= 2
    {
        let a = index(*first)?;
        for w in rest.windows(2) {
            triangles.push([a, index(w[0])?, index(w[1])?]);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::fmt::Write as _;
    use std::path::Path;

    use super::*;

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
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/meshes");
        let mut paths = Vec::new();
        for dir in ["pybullet", "reference"] {
            for entry in std::fs::read_dir(root.join(dir)).unwrap() {
                let p = entry.unwrap().path();
                if crate::io::MeshFormat::of_path(&p).is_ok() {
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
            let (v, t) = crate::io::read_mesh_file(path).unwrap();
            for style in styles() {
                let (rv, rt) = read_ply(&write_ply(&v, &t, style)).unwrap();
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
            let start = parse_header(&bytes).unwrap().data_start;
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

    #[test]
    fn polygons_are_fans_and_short_faces_add_nothing() {
        let text = "ply\r\nformat ascii 1.0\r\nelement vertex 5\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\nelement face 3\r\nproperty list uchar uint vertex_index\r\nend_header\r\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n5 0 1 2 3 4\n2 0 1\n0\n";
        let (v, t) = read_ply(text.as_bytes()).unwrap();
        assert_eq!(v.len(), 5);
        assert_eq!(t, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
    }

    #[test]
    fn bad_files_say_what_is_wrong_without_quoting_them() {
        let head = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
        let cases: [(String, PlyError); 12] = [
            ("plyx\n".into(), PlyError::NotPly),
            ("ply\nformat ascii 1.0\n".into(), PlyError::NoEndHeader),
            ("ply\nformat utf16 1.0\nend_header\n".into(), PlyError::Format { line: 2 }),
            ("ply\nelement vertex 0\nend_header\n".into(), PlyError::Format { line: 3 }),
            (
                "ply\nformat ascii 1.0\nelement vertex many\n".into(),
                PlyError::HeaderLine {
                    line: 3,
                    expected: "`element <name> <count>` with a whole count",
                },
            ),
            (format!("{head}property quad w\n"), PlyError::UnknownType { line: 7 }),
            (
                format!("{head}element face 1\nproperty list float int vertex_indices\n"),
                PlyError::FloatListLength { line: 8 },
            ),
            ("ply\nformat ascii 1.0\nproperty float x\n".into(), PlyError::PropertyOutsideElement { line: 3 }),
            (
                "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty list uchar float y\nend_header\n0 0\n".into(),
                PlyError::MissingCoordinate { axis: 'y' },
            ),
            (
                format!("{head}element face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n3 0 0 0\n"),
                PlyError::MissingIndices,
            ),
            (
                format!("{head}end_header\n0 zero 0\n"),
                PlyError::BadNumber { element: "vertex".into(), index: 0 },
            ),
            (
                format!("{head}element face 1\nproperty list char int vertex_indices\nend_header\n0 0 0\n3 0 -1 0\n"),
                PlyError::BadIndex { face: 0, index: -1 },
            ),
        ];
        for (text, want) in cases {
            let got = read_ply(text.as_bytes()).unwrap_err();
            assert_eq!(got, want, "{text:?}");
            let message = got.to_string();
            assert!(
                !message.contains("zero") && !message.contains("quad"),
                "{message}"
            );
        }
        let negative = format!(
            "{head}element face 1\nproperty list char int vertex_indices\nend_header\n0 0 0\n-3 0 0 0\n"
        );
        assert_eq!(
            read_ply(negative.as_bytes()).unwrap_err().to_string(),
            "face 0: a list has a negative length"
        );
        let short = format!("{head}end_header\n0 0\n");
        assert_eq!(
            read_ply(short.as_bytes()).unwrap_err().to_string(),
            "the data ends inside vertex 0 (the header declares 1)"
        );
    }
}
