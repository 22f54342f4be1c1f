//! A reader for PLY files (Greg Turk, "The PLY Polygon File Format", 1994): the `ascii`,
//! `binary_little_endian` and `binary_big_endian` encodings. It keeps the `x`, `y` and `z`
//! properties of the `vertex` element and the `vertex_indices` (or `vertex_index`) list of the
//! `face` element, fan-triangulating polygons; every other element and property is skipped by
//! its declared type. Errors name the header line or the element and its index, never the
//! file's bytes, which may be binary or very long.

use nalgebra::Point3;

use super::error::PlyError;
use super::mesh::RawMesh;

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
    use super::*;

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
