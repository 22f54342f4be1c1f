//! Errors and warnings of the geometry layer. Errors stop a model from being built; warnings are
//! kept on the model and say what was repaired or assumed.

use std::fmt;
use std::path::PathBuf;

use serde::Serialize;

/// A problem that makes a mesh unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    #[error("the mesh is empty: it has {what}")]
    Empty { what: &'static str },
    #[error("vertex {vertex} has a non-finite coordinate ({x}, {y}, {z})")]
    NonFinite {
        vertex: usize,
        x: f64,
        y: f64,
        z: f64,
    },
    #[error("triangle {triangle} refers to vertex {index}, but there are only {vertices} vertices")]
    IndexOutOfRange {
        triangle: usize,
        index: usize,
        vertices: usize,
    },
    #[error(
        "all {triangles} triangles are degenerate (zero area after merging duplicate vertices)"
    )]
    AllDegenerate { triangles: usize },
}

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

/// Why the bytes of a mesh file do not parse as its format: the format's loader's error.
#[derive(Debug, thiserror::Error)]
pub enum ParseError {
    /// tobj's error for an OBJ file.
    #[error("{0}")]
    Obj(tobj::LoadError),
    /// stl_io's error for an STL file.
    #[error("{0}")]
    Stl(std::io::Error),
    /// The PLY reader's error.
    #[error(transparent)]
    Ply(#[from] PlyError),
}

/// Any error of the geometry layer.
#[derive(Debug, thiserror::Error)]
pub enum GeometryError {
    #[error("{}: cannot read the file: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: unsupported mesh format {extension:?} (expected .obj, .stl or .ply)", path.display())]
    UnsupportedFormat { path: PathBuf, extension: String },
    #[error("{}: not a valid {format} file: {source}", path.display())]
    Parse {
        path: PathBuf,
        format: &'static str,
        source: ParseError,
    },
    #[error("{}: {source}", path.display())]
    Mesh { path: PathBuf, source: MeshError },
    #[error(transparent)]
    InvalidMesh(#[from] MeshError),
    #[error("invalid scale {0}: it must be a positive, finite number of metres per file unit")]
    InvalidScale(f64),
    #[error("{shape}: {field} must be positive and finite, got {value} m")]
    InvalidDimension {
        shape: &'static str,
        field: &'static str,
        value: f64,
    },
    #[error(
        "capsule: length {length} m is shorter than its diameter {diameter} m (length is tip to tip)"
    )]
    CapsuleTooShort { length: f64, diameter: f64 },
    #[error("mass must be positive and finite, got {0} kg")]
    InvalidMass(f64),
    #[error("density must be positive and finite, got {0} kg/m^3")]
    InvalidDensity(f64),
    #[error(
        "mass {mass} kg and density {density} kg/m^3 disagree: the volume {volume} m^3 at that density weighs {implied} kg"
    )]
    InconsistentMass {
        mass: f64,
        density: f64,
        volume: f64,
        implied: f64,
    },
    #[error("the object encloses no volume and its convex hull is flat or degenerate ({reason})")]
    NoVolume { reason: String },
    #[error("the collision library cannot test {what}")]
    Unsupported { what: &'static str },
    #[error("invalid parameter {name} = {value}: {expected}")]
    InvalidParameter {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },
}

/// Something repaired, assumed or suspicious about an object. Kept on the model; none stops it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum GeometryWarning {
    /// Triangles of zero area (after welding) were dropped.
    DegenerateTrianglesDropped { count: usize },
    /// Triangles repeating another triangle's three vertices were dropped.
    DuplicateTrianglesDropped { count: usize },
    /// Edges used by one triangle only: the surface has holes.
    OpenEdges { count: usize },
    /// Edges shared by more than two triangles.
    NonManifoldEdges { count: usize },
    /// The mesh is made of several disconnected pieces.
    MultipleBodies { bodies: usize },
    /// Neighbouring triangles disagreed on orientation; this many were flipped to agree.
    WindingFixed { flipped: usize },
    /// Patches (triangles joined through manifold edges) that cannot be oriented consistently:
    /// a non-orientable surface.
    WindingNotFixable { patches: usize },
    /// Patches whose normals pointed inward were turned inside out.
    InvertedBodiesFixed { patches: usize },
    /// The size after scaling is implausible for a graspable object.
    AbsurdSize {
        largest_extent_m: f64,
        scale: f64,
        hint: String,
    },
    /// Mass properties were computed from a substitute shape.
    MassPropertiesFallback { reason: String, fallback: String },
    /// No mass or density was given.
    DensityAssumed { density: f64 },
}

impl fmt::Display for GeometryWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use GeometryWarning::*;
        match self {
            DegenerateTrianglesDropped { count } => {
                write!(f, "{count} degenerate triangle(s) dropped")
            }
            DuplicateTrianglesDropped { count } => {
                write!(f, "{count} duplicate triangle(s) dropped")
            }
            OpenEdges { count } => write!(f, "{count} open edge(s): the mesh is not watertight"),
            NonManifoldEdges { count } => {
                write!(f, "{count} edge(s) shared by more than two triangles")
            }
            MultipleBodies { bodies } => write!(f, "the mesh has {bodies} separate bodies"),
            WindingFixed { flipped } => write!(
                f,
                "inconsistent winding fixed: {flipped} triangle(s) flipped to agree with their neighbours"
            ),
            WindingNotFixable { patches } => write!(
                f,
                "inconsistent winding could not be fixed in {patches} surface patch(es) (non-orientable surface)"
            ),
            InvertedBodiesFixed { patches } => {
                write!(
                    f,
                    "{patches} surface patch(es) had inward normals and were flipped"
                )
            }
            AbsurdSize {
                largest_extent_m,
                scale,
                hint,
            } => write!(
                f,
                "largest extent {largest_extent_m:.4} m at scale {scale} is implausible for a graspable object; {hint}"
            ),
            MassPropertiesFallback { reason, fallback } => {
                write!(f, "mass properties from {fallback}: {reason}")
            }
            DensityAssumed { density } => write!(
                f,
                "no mass or density given: density {density} kg/m^3 (water) assumed"
            ),
        }
    }
}
