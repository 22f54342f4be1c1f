//! Errors and warnings of the geometry layer. Errors stop a model from being built; warnings are
//! kept on the model and say what was repaired or assumed.

use std::fmt;
use std::path::PathBuf;

use serde::Serialize;

/// A problem that makes a mesh unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// No vertices or no triangles.
    #[error("the mesh is empty: it has {what}")]
    Empty {
        /// What the mesh has (`no vertices`, `no triangles`).
        what: &'static str,
    },
    /// A vertex coordinate is infinite or NaN.
    #[error("vertex {vertex} has a non-finite coordinate ({x}, {y}, {z})")]
    NonFinite {
        /// The vertex, numbered from 0 in file order.
        vertex: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
        /// Its z coordinate.
        z: f64,
    },
    /// A triangle names a vertex that does not exist.
    #[error("triangle {triangle} refers to vertex {index}, but there are only {vertices} vertices")]
    IndexOutOfRange {
        /// The triangle, numbered from 0.
        triangle: usize,
        /// The index it names.
        index: usize,
        /// How many vertices there are.
        vertices: usize,
    },
    /// Every triangle has zero area.
    #[error(
        "all {triangles} triangles are degenerate (zero area after merging duplicate vertices)"
    )]
    AllDegenerate {
        /// How many triangles there were.
        triangles: usize,
    },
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
    /// The file cannot be read.
    #[error("{}: cannot read the file: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The file's extension names no mesh format understood.
    #[error("{}: unsupported mesh format {extension:?} (expected .obj, .stl or .ply)", path.display())]
    UnsupportedFormat {
        /// The file.
        path: PathBuf,
        /// Its extension, lower case.
        extension: String,
    },
    /// The file does not parse as its format.
    #[error("{}: not a valid {format} file: {source}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// `OBJ`, `STL` or `PLY`.
        format: &'static str,
        /// The loader's error.
        source: ParseError,
    },
    /// The file's mesh is unusable.
    #[error("{}: {source}", path.display())]
    Mesh {
        /// The file.
        path: PathBuf,
        /// What is wrong with its mesh.
        source: MeshError,
    },
    /// A mesh built in memory is unusable.
    #[error(transparent)]
    InvalidMesh(#[from] MeshError),
    /// The scale is not a positive, finite number.
    #[error("invalid scale {0}: it must be a positive, finite number of metres per file unit")]
    InvalidScale(f64),
    /// A primitive's dimension is not a positive, finite length.
    #[error("{shape}: {field} must be positive and finite, got {value} m")]
    InvalidDimension {
        /// The primitive.
        shape: &'static str,
        /// The dimension.
        field: &'static str,
        /// Its value (m).
        value: f64,
    },
    /// A capsule shorter than its diameter.
    #[error(
        "capsule: length {length} m is shorter than its diameter {diameter} m (length is tip to tip)"
    )]
    CapsuleTooShort {
        /// Length tip to tip (m).
        length: f64,
        /// Diameter (m).
        diameter: f64,
    },
    /// The mass is not a positive, finite number (kg).
    #[error("mass must be positive and finite, got {0} kg")]
    InvalidMass(f64),
    /// The density is not a positive, finite number (kg/m^3).
    #[error("density must be positive and finite, got {0} kg/m^3")]
    InvalidDensity(f64),
    /// Mass and density both given, and they disagree.
    #[error(
        "mass {mass} kg and density {density} kg/m^3 disagree: the volume {volume} m^3 at that density weighs {implied} kg"
    )]
    InconsistentMass {
        /// The mass given (kg).
        mass: f64,
        /// The density given (kg/m^3).
        density: f64,
        /// The object's volume (m^3).
        volume: f64,
        /// The mass that density gives (kg).
        implied: f64,
    },
    /// Neither the mesh nor its convex hull encloses a volume.
    #[error("the object encloses no volume and its convex hull is flat or degenerate ({reason})")]
    NoVolume {
        /// Why the hull is unusable.
        reason: String,
    },
    /// The collision library has no test for these shapes.
    #[error("the collision library cannot test {what}")]
    Unsupported {
        /// The pair of shapes.
        what: &'static str,
    },
    /// A query parameter is out of range.
    #[error("invalid parameter {name} = {value}: {expected}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
}

/// Something repaired, assumed or suspicious about an object. Kept on the model; none stops it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum GeometryWarning {
    /// Triangles of zero area (after welding) were dropped.
    DegenerateTrianglesDropped {
        /// How many.
        count: usize,
    },
    /// Triangles repeating another triangle's three vertices were dropped.
    DuplicateTrianglesDropped {
        /// How many.
        count: usize,
    },
    /// Edges used by one triangle only: the surface has holes.
    OpenEdges {
        /// How many.
        count: usize,
    },
    /// Edges shared by more than two triangles.
    NonManifoldEdges {
        /// How many.
        count: usize,
    },
    /// The mesh is made of several disconnected pieces.
    MultipleBodies {
        /// How many.
        bodies: usize,
    },
    /// Neighbouring triangles disagreed on orientation; this many were flipped to agree.
    WindingFixed {
        /// Triangles flipped.
        flipped: usize,
    },
    /// Patches (triangles joined through manifold edges) that cannot be oriented consistently:
    /// a non-orientable surface.
    WindingNotFixable {
        /// How many patches.
        patches: usize,
    },
    /// Patches whose normals pointed inward were turned inside out.
    InvertedBodiesFixed {
        /// How many patches.
        patches: usize,
    },
    /// The size after scaling is implausible for a graspable object.
    AbsurdSize {
        /// The largest extent after scaling (m).
        largest_extent_m: f64,
        /// The scale applied (m per file unit).
        scale: f64,
        /// What scale the file probably meant.
        hint: String,
    },
    /// Mass properties were computed from a substitute shape.
    MassPropertiesFallback {
        /// Why the mesh's own could not be used.
        reason: String,
        /// The substitute shape.
        fallback: String,
    },
    /// No mass or density was given.
    DensityAssumed {
        /// The density assumed (kg/m^3).
        density: f64,
    },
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
