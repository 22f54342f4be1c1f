//! Physical quantities: an `f64` in SI base units with a dimension vector.
//!
//! Angle is kept as its own base dimension (not dimensionless, as strict SI would have it) so that
//! the checker can reject `object.width > 30 deg`. Percent is dimensionless with a factor of 0.01:
//! `75%` and `0.75` are the same value.

#![warn(missing_docs)]

use std::fmt;
use std::ops::{Div, Mul};

use serde::{Serialize, Serializer};

/// Gravity used throughout, in m/s^2: rounded to 9.81 as gripper vendors' grip-force formula
/// (squeeze per jaw m (g + a) S / (n mu)) writes it, so the closed-form grip forces the tests
/// check (9.81 N per jaw for 1 kg at mu = 0.5) come out exactly.
pub const GRAVITY: f64 = 9.81;

/// The standard acceleration of gravity g_n (ISO 80000-3), exact: the unit `gn` of the language.
/// The mechanics keep [`GRAVITY`], the rounded value of the grip-force formulas.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// Exponents of the base dimensions: length (m), mass (kg), time (s), angle (rad).
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, Default, PartialOrd, Ord)]
pub struct Dim {
    /// Exponent of length (metre).
    pub length: i8,
    /// Exponent of mass (kilogram).
    pub mass: i8,
    /// Exponent of time (second).
    pub time: i8,
    /// Exponent of angle (radian), kept apart from dimensionless.
    pub angle: i8,
}

impl Dim {
    /// A dimension from its four exponents: length, mass, time, angle.
    pub const fn new(length: i8, mass: i8, time: i8, angle: i8) -> Dim {
        Dim {
            length,
            mass,
            time,
            angle,
        }
    }
    /// A pure number (also percent).
    pub const DIMENSIONLESS: Dim = Dim::new(0, 0, 0, 0);
    /// m
    pub const LENGTH: Dim = Dim::new(1, 0, 0, 0);
    /// m^2
    pub const AREA: Dim = Dim::new(2, 0, 0, 0);
    /// m^3
    pub const VOLUME: Dim = Dim::new(3, 0, 0, 0);
    /// 1/m (a curvature).
    pub const INV_LENGTH: Dim = Dim::new(-1, 0, 0, 0);
    /// kg
    pub const MASS: Dim = Dim::new(0, 1, 0, 0);
    /// s
    pub const TIME: Dim = Dim::new(0, 0, 1, 0);
    /// rad
    pub const ANGLE: Dim = Dim::new(0, 0, 0, 1);
    /// m/s
    pub const VELOCITY: Dim = Dim::new(1, 0, -1, 0);
    /// m/s^2
    pub const ACCELERATION: Dim = Dim::new(1, 0, -2, 0);
    /// N = kg*m/s^2
    pub const FORCE: Dim = Dim::new(1, 1, -2, 0);
    /// N*m
    pub const TORQUE: Dim = Dim::new(2, 1, -2, 0);
    /// kg/m^3
    pub const DENSITY: Dim = Dim::new(-3, 1, 0, 0);
    /// Pa = N/m^2
    pub const PRESSURE: Dim = Dim::new(-1, 1, -2, 0);
    /// kg*m^2 (moment of inertia).
    pub const INERTIA: Dim = Dim::new(2, 1, 0, 0);

    /// True for a pure number.
    pub fn is_dimensionless(self) -> bool {
        self == Dim::DIMENSIONLESS
    }

    /// This dimension raised to the power `n`: `LENGTH.powi(2)` is `AREA`.
    pub fn powi(self, n: i8) -> Dim {
        Dim::new(
            self.length.saturating_mul(n),
            self.mass.saturating_mul(n),
            self.time.saturating_mul(n),
            self.angle.saturating_mul(n),
        )
    }

    /// The reciprocal dimension: `TIME.inv()` is per second.
    pub fn inv(self) -> Dim {
        self.powi(-1)
    }

    /// The everyday name of this dimension, if it has one ("length", "force", ...).
    pub fn name(self) -> Option<&'static str> {
        NAMED_DIMS
            .iter()
            .find(|(_, d)| *d == self)
            .map(|(name, _)| *name)
    }

    /// Looks a dimension up by the name used in schema files (`length`, `mass`, `force`, ...).
    pub fn from_name(name: &str) -> Option<Dim> {
        NAMED_DIMS.iter().find(|(n, _)| *n == name).map(|(_, d)| *d)
    }

    /// Every named dimension, for "did you mean" hints.
    pub fn names() -> impl Iterator<Item = &'static str> {
        NAMED_DIMS.iter().map(|(n, _)| *n)
    }
}

const NAMED_DIMS: &[(&str, Dim)] = &[
    ("dimensionless", Dim::DIMENSIONLESS),
    ("length", Dim::LENGTH),
    ("area", Dim::AREA),
    ("volume", Dim::VOLUME),
    ("inverse_length", Dim::INV_LENGTH),
    ("mass", Dim::MASS),
    ("time", Dim::TIME),
    ("angle", Dim::ANGLE),
    ("velocity", Dim::VELOCITY),
    ("acceleration", Dim::ACCELERATION),
    ("force", Dim::FORCE),
    ("torque", Dim::TORQUE),
    ("density", Dim::DENSITY),
    ("pressure", Dim::PRESSURE),
    ("inertia", Dim::INERTIA),
];

// Multiplying quantities adds the exponents of their dimensions.
#[allow(clippy::suspicious_arithmetic_impl)]
impl Mul for Dim {
    type Output = Dim;
    fn mul(self, o: Dim) -> Dim {
        Dim::new(
            self.length.saturating_add(o.length),
            self.mass.saturating_add(o.mass),
            self.time.saturating_add(o.time),
            self.angle.saturating_add(o.angle),
        )
    }
}

// Dividing quantities subtracts exponents: multiply by the inverse.
#[allow(clippy::suspicious_arithmetic_impl)]
impl Div for Dim {
    type Output = Dim;
    fn div(self, o: Dim) -> Dim {
        self * o.inv()
    }
}

impl fmt::Display for Dim {
    /// The name if it has one, else the base units with exponents: `kg*m^2/s`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(name) = self.name() {
            return f.write_str(name);
        }
        f.write_str(&self.base_units())
    }
}

impl Dim {
    /// The SI base units of this dimension, e.g. `kg*m/s^2`; empty for dimensionless.
    pub fn base_units(self) -> String {
        let parts = [
            ("kg", self.mass),
            ("m", self.length),
            ("rad", self.angle),
            ("s", self.time),
        ];
        let mut num = Vec::new();
        let mut den = Vec::new();
        for (sym, e) in parts {
            let target = if e > 0 { &mut num } else { &mut den };
            match e.unsigned_abs() {
                0 => {}
                1 => target.push(sym.to_string()),
                n => target.push(format!("{sym}^{n}")),
            }
        }
        let num = if num.is_empty() {
            "1".to_string()
        } else {
            num.join("*")
        };
        if den.is_empty() {
            num
        } else {
            format!("{num}/{}", den.join("/"))
        }
    }
}

impl Serialize for Dim {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

/// A unit symbol the language knows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitDef {
    /// The symbol as written in the language: `mm`, `N`, `%`.
    pub symbol: &'static str,
    /// What the unit measures.
    pub dim: Dim,
    /// Multiply a value in this unit by `factor` to get SI.
    pub factor: f64,
}

const fn u(symbol: &'static str, dim: Dim, factor: f64) -> UnitDef {
    UnitDef {
        symbol,
        dim,
        factor,
    }
}

/// The unit table. Compound units (`N*m`, `m/s^2`, `kg/m^3`) are products of these.
pub const UNITS: &[UnitDef] = &[
    u("um", Dim::LENGTH, 1e-6),
    u("mm", Dim::LENGTH, 1e-3),
    u("cm", Dim::LENGTH, 1e-2),
    u("dm", Dim::LENGTH, 1e-1),
    u("m", Dim::LENGTH, 1.0),
    u("km", Dim::LENGTH, 1e3),
    u("in", Dim::LENGTH, 0.0254),
    // `in` is a keyword after a number (`x in 1 .. 2`); `inch` is the unit a rule can write.
    u("inch", Dim::LENGTH, 0.0254),
    u("ft", Dim::LENGTH, 0.3048),
    u("mg", Dim::MASS, 1e-6),
    u("g", Dim::MASS, 1e-3),
    u("kg", Dim::MASS, 1.0),
    u("t", Dim::MASS, 1e3),
    u("lb", Dim::MASS, 0.453_592_37),
    u("oz", Dim::MASS, 0.028_349_523_125),
    u("mN", Dim::FORCE, 1e-3),
    u("N", Dim::FORCE, 1.0),
    u("kN", Dim::FORCE, 1e3),
    u("lbf", Dim::FORCE, 4.448_221_615_260_5),
    u("us", Dim::TIME, 1e-6),
    u("ms", Dim::TIME, 1e-3),
    u("s", Dim::TIME, 1.0),
    u("min", Dim::TIME, 60.0),
    u("h", Dim::TIME, 3600.0),
    // Standard acceleration of gravity, g_n of ISO 80000-3 (exact by definition); `g` is the
    // gram. Values are never displayed in it (see `display_unit`).
    u("gn", Dim::ACCELERATION, STANDARD_GRAVITY),
    u("rad", Dim::ANGLE, 1.0),
    u("deg", Dim::ANGLE, std::f64::consts::PI / 180.0),
    u("Pa", Dim::PRESSURE, 1.0),
    u("kPa", Dim::PRESSURE, 1e3),
    u("MPa", Dim::PRESSURE, 1e6),
    u("%", Dim::DIMENSIONLESS, 0.01),
];

/// Looks a unit symbol up (case-sensitive: `mN` is not `MN`).
pub fn lookup_unit(symbol: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|d| d.symbol == symbol)
}

/// Every unit symbol, for "did you mean" hints.
pub fn unit_symbols() -> impl Iterator<Item = &'static str> {
    UNITS.iter().map(|d| d.symbol)
}

/// A resolved unit expression: its dimension and its factor to SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResolvedUnit {
    /// What the unit measures.
    pub dim: Dim,
    /// Multiply a value in this unit by `factor` to get SI.
    pub factor: f64,
}

/// Error from resolving a unit expression; `index` is the offending term.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum UnitError {
    /// A symbol the unit table does not hold.
    #[error("unknown unit `{symbol}`")]
    Unknown {
        /// Position of the term in the unit expression.
        index: usize,
        /// The symbol as written.
        symbol: String,
    },
    /// `%` written as one factor of a compound unit (`%/s`), which has no meaning.
    #[error("`%` cannot be combined with other units")]
    PercentCompound {
        /// Position of the `%` term in the unit expression.
        index: usize,
    },
}

/// Resolves a product of unit terms, each `(symbol, exponent)`: `N*m` is
/// `[("N", 1), ("m", 1)]`, `m/s^2` is `[("m", 1), ("s", -2)]`.
pub fn resolve_unit(terms: &[(&str, i8)]) -> Result<ResolvedUnit, UnitError> {
    let mut dim = Dim::DIMENSIONLESS;
    let mut factor = 1.0;
    for (index, (symbol, exp)) in terms.iter().enumerate() {
        let def = lookup_unit(symbol).ok_or_else(|| UnitError::Unknown {
            index,
            symbol: (*symbol).to_string(),
        })?;
        if def.symbol == "%" && terms.len() > 1 {
            return Err(UnitError::PercentCompound { index });
        }
        dim = dim * def.dim.powi(*exp);
        factor *= def.factor.powi(i32::from(*exp));
    }
    Ok(ResolvedUnit { dim, factor })
}

/// A value in SI base units with its dimension.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantity {
    /// The value in SI base units (m, kg, s, rad, and their products).
    pub value: f64,
    /// What the value measures.
    pub dim: Dim,
}

impl Quantity {
    /// A value already in SI for the dimension `dim`.
    pub const fn new(value: f64, dim: Dim) -> Quantity {
        Quantity { value, dim }
    }
    /// A pure number.
    pub const fn scalar(value: f64) -> Quantity {
        Quantity::new(value, Dim::DIMENSIONLESS)
    }
    /// A length in metres.
    pub const fn meters(value: f64) -> Quantity {
        Quantity::new(value, Dim::LENGTH)
    }
    /// A mass in kilograms.
    pub const fn kilograms(value: f64) -> Quantity {
        Quantity::new(value, Dim::MASS)
    }
    /// A force in newtons.
    pub const fn newtons(value: f64) -> Quantity {
        Quantity::new(value, Dim::FORCE)
    }
    /// An angle in radians.
    pub const fn radians(value: f64) -> Quantity {
        Quantity::new(value, Dim::ANGLE)
    }

    /// `value unit`, e.g. `Quantity::with_unit(350.0, "g")`.
    pub fn with_unit(value: f64, unit: &str) -> Result<Quantity, UnitError> {
        let terms = split_unit(unit);
        let terms: Vec<(&str, i8)> = terms.iter().map(|(s, e)| (s.as_str(), *e)).collect();
        let r = resolve_unit(&terms)?;
        Ok(Quantity::new(value * r.factor, r.dim))
    }

    /// The value expressed in `unit`, or `None` if the dimensions differ or the unit is unknown.
    pub fn in_unit(&self, unit: &str) -> Option<f64> {
        let terms = split_unit(unit);
        let terms: Vec<(&str, i8)> = terms.iter().map(|(s, e)| (s.as_str(), *e)).collect();
        let r = resolve_unit(&terms).ok()?;
        (r.dim == self.dim).then(|| self.value / r.factor)
    }

    /// The unit a person would read this quantity in, and the value in it.
    pub fn display_unit(&self) -> (f64, &'static str) {
        let v = self.value;
        let a = v.abs();
        match self.dim {
            d if d == Dim::LENGTH => {
                if a >= 1.0 {
                    (v, "m")
                } else {
                    (v * 1e3, "mm")
                }
            }
            d if d == Dim::MASS => {
                if a >= 1.0 {
                    (v, "kg")
                } else {
                    (v * 1e3, "g")
                }
            }
            d if d == Dim::TIME => base_or_milli(v, 1.0, "s", "ms"),
            d if d == Dim::ANGLE => (v.to_degrees(), "deg"),
            d if d == Dim::FORCE => base_or_milli(v, 0.1, "N", "mN"),
            d if d == Dim::TORQUE => base_or_milli(v, 0.1, "N*m", "N*mm"),
            d if d == Dim::PRESSURE => {
                if a >= 1e6 {
                    (v * 1e-6, "MPa")
                } else if a >= 1e3 {
                    (v * 1e-3, "kPa")
                } else {
                    (v, "Pa")
                }
            }
            d if d == Dim::INERTIA => (v, "kg*m^2"),
            d if d == Dim::ACCELERATION => (v, "m/s^2"),
            d if d == Dim::VELOCITY => (v, "m/s"),
            d if d == Dim::AREA => (v * 1e6, "mm^2"),
            d if d == Dim::VOLUME => (v * 1e6, "cm^3"),
            d if d == Dim::DENSITY => (v, "kg/m^3"),
            d if d == Dim::INV_LENGTH => (v, "1/m"),
            _ => (v, ""),
        }
    }
}

/// `v` in the `base` unit when its magnitude is at least `from` (or it is zero), else in the
/// `milli` unit, a thousandth of it: 0.05 N reads `50 mN`, 0 N reads `0 N`.
fn base_or_milli(
    v: f64,
    from: f64,
    base: &'static str,
    milli: &'static str,
) -> (f64, &'static str) {
    if v.abs() >= from || v == 0.0 {
        (v, base)
    } else {
        (v * 1e3, milli)
    }
}

/// Two quantities of different dimensions met where one dimension is needed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("cannot {op} {lhs} and {rhs}")]
pub struct DimensionMismatch {
    /// The operation that needed one dimension: `add`, `subtract`, `compare`.
    pub op: &'static str,
    /// The left operand's dimension.
    pub lhs: Dim,
    /// The right operand's dimension.
    pub rhs: Dim,
}

impl Quantity {
    fn same_dim(self, other: Quantity, op: &'static str) -> Result<(), DimensionMismatch> {
        if self.dim == other.dim {
            Ok(())
        } else {
            Err(DimensionMismatch {
                op,
                lhs: self.dim,
                rhs: other.dim,
            })
        }
    }

    /// `self + other`, when both have one dimension.
    pub fn checked_add(self, other: Quantity) -> Result<Quantity, DimensionMismatch> {
        self.same_dim(other, "add")?;
        Ok(Quantity::new(self.value + other.value, self.dim))
    }

    /// `self - other`, when both have one dimension.
    pub fn checked_sub(self, other: Quantity) -> Result<Quantity, DimensionMismatch> {
        self.same_dim(other, "subtract")?;
        Ok(Quantity::new(self.value - other.value, self.dim))
    }

    /// Compares two quantities of one dimension (`None` for NaN).
    pub fn checked_cmp(
        self,
        other: Quantity,
    ) -> Result<Option<std::cmp::Ordering>, DimensionMismatch> {
        self.same_dim(other, "compare")?;
        Ok(self.value.partial_cmp(&other.value))
    }
}

impl Mul for Quantity {
    type Output = Quantity;
    fn mul(self, o: Quantity) -> Quantity {
        Quantity::new(self.value * o.value, self.dim * o.dim)
    }
}

impl Div for Quantity {
    type Output = Quantity;
    fn div(self, o: Quantity) -> Quantity {
        Quantity::new(self.value / o.value, self.dim / o.dim)
    }
}

impl std::ops::Neg for Quantity {
    type Output = Quantity;
    fn neg(self) -> Quantity {
        Quantity::new(-self.value, self.dim)
    }
}

/// Splits a textual unit like `N*m`, `m/s^2` or `kg/m^3` into `(symbol, exponent)` terms.
pub fn split_unit(unit: &str) -> Vec<(String, i8)> {
    let mut out = Vec::new();
    let mut sign: i8 = 1;
    let mut cur = String::new();
    let push = |cur: &mut String, sign: i8, out: &mut Vec<(String, i8)>| {
        if cur.is_empty() {
            return;
        }
        let (sym, exp) = match cur.split_once('^') {
            Some((s, e)) => (s.to_string(), e.parse::<i8>().unwrap_or(1)),
            None => (cur.clone(), 1),
        };
        if sym != "1" {
            out.push((sym, exp.saturating_mul(sign)));
        }
        cur.clear();
    };
    for ch in unit.chars() {
        match ch {
            '*' => {
                push(&mut cur, sign, &mut out);
                sign = 1;
            }
            '/' => {
                push(&mut cur, sign, &mut out);
                sign = -1;
            }
            c if c.is_whitespace() => {}
            c => cur.push(c),
        }
    }
    push(&mut cur, sign, &mut out);
    out
}

/// Formats a number for people: up to `sig` significant digits, no trailing zeros,
/// no `-0`. Deterministic across platforms.
pub fn format_number(v: f64, sig: usize) -> String {
    if !v.is_finite() {
        return if v.is_nan() {
            "NaN".into()
        } else if v > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-4..1e9).contains(&a) {
        let s = format!("{:.*e}", sig.saturating_sub(1), v);
        return trim_exp(&s);
    }
    let mag = a.log10().floor() as i32;
    let decimals = (sig as i32 - 1 - mag).max(0) as usize;
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

/// Significant digits of a percentage: as many as a dimensionless number prints with, so the
/// percent form never hides a digit the fraction showed.
const PERCENT_DIGITS: usize = 4;

/// Below this (in percent) a value is float dust left by arithmetic and prints as `0%`.
const PERCENT_DUST: f64 = 1e-9;

/// Formats a fraction for people as a percentage: `0.9` is `90%`, `0.125` is `12.5%`, `0.001`
/// is `0.1%`. Up to 4 significant digits, no trailing zeros, never `-0%`. Printing only: the
/// value itself stays the fraction.
pub fn format_percent(fraction: f64) -> String {
    let p = fraction * 100.0;
    let p = if p.abs() < PERCENT_DUST { 0.0 } else { p };
    format!("{}%", format_number(p, PERCENT_DIGITS))
}

fn trim_exp(s: &str) -> String {
    match s.split_once('e') {
        Some((m, e)) => {
            let m = if m.contains('.') {
                m.trim_end_matches('0').trim_end_matches('.')
            } else {
                m
            };
            format!("{m}e{e}")
        }
        None => s.to_string(),
    }
}

impl fmt::Display for Quantity {
    /// In the unit a person would read it in, 4 significant digits: `350 g`, `23.62 N`, `53.13 deg`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (v, unit) = self.display_unit();
        let num = format_number(v, 4);
        if unit.is_empty() {
            if self.dim.is_dimensionless() {
                f.write_str(&num)
            } else {
                write!(f, "{num} {}", self.dim.base_units())
            }
        } else {
            write!(f, "{num} {unit}")
        }
    }
}

impl Serialize for Quantity {
    /// Serialised as the SI value alone: JSON readers get plain numbers in SI units.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_f64(self.value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compound_units_resolve() {
        let nm = Quantity::with_unit(2.0, "N*m").unwrap();
        assert_eq!(nm.dim, Dim::TORQUE);
        assert_eq!(nm.value, 2.0);
        let acc = Quantity::with_unit(2.0, "m/s^2").unwrap();
        assert_eq!(acc.dim, Dim::ACCELERATION);
        let dens = Quantity::with_unit(1.0, "g/cm^3").unwrap();
        assert_eq!(dens.dim, Dim::DENSITY);
        assert!((dens.value - 1000.0).abs() < 1e-9);
        let nmm = Quantity::with_unit(1000.0, "N*mm").unwrap();
        assert!((nmm.value - 1.0).abs() < 1e-12);
    }

    #[test]
    fn percent_is_dimensionless_hundredth() {
        let p = Quantity::with_unit(75.0, "%").unwrap();
        assert_eq!(p.dim, Dim::DIMENSIONLESS);
        assert!((p.value - 0.75).abs() < 1e-15);
        assert!(matches!(
            resolve_unit(&[("%", 1), ("m", 1)]),
            Err(UnitError::PercentCompound { .. })
        ));
    }

    #[test]
    fn unknown_unit_names_the_term() {
        assert_eq!(
            resolve_unit(&[("N", 1), ("mmm", 1)]),
            Err(UnitError::Unknown {
                index: 1,
                symbol: "mmm".into()
            })
        );
    }

    #[test]
    fn angle_is_its_own_dimension() {
        let a = Quantity::with_unit(90.0, "deg").unwrap();
        assert_eq!(a.dim, Dim::ANGLE);
        assert_ne!(a.dim, Dim::DIMENSIONLESS);
        assert!((a.value - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }

    #[test]
    fn display_picks_readable_units() {
        assert_eq!(
            Quantity::with_unit(350.0, "g").unwrap().to_string(),
            "350 g"
        );
        assert_eq!(Quantity::kilograms(2.5).to_string(), "2.5 kg");
        assert_eq!(Quantity::meters(0.085).to_string(), "85 mm");
        assert_eq!(Quantity::newtons(23.6234).to_string(), "23.62 N");
        assert_eq!(
            Quantity::radians(2.0 * 0.5f64.atan()).to_string(),
            "53.13 deg"
        );
        assert_eq!(Quantity::scalar(0.5).to_string(), "0.5");
        assert_eq!(
            Quantity::new(1.0, Dim::new(0, 1, -1, 0)).to_string(),
            "1 kg/s"
        );
    }

    #[test]
    fn in_unit_checks_dimension() {
        let q = Quantity::meters(0.085);
        assert!((q.in_unit("mm").unwrap() - 85.0).abs() < 1e-9);
        assert_eq!(q.in_unit("kg"), None);
    }

    #[test]
    fn format_number_is_stable() {
        assert_eq!(format_number(0.0, 4), "0");
        assert_eq!(format_number(-0.0, 4), "0");
        assert_eq!(format_number(1.0 / 3.0, 4), "0.3333");
        assert_eq!(format_number(123456.0, 4), "123456");
        assert_eq!(format_number(1e-7, 3), "1e-7");
        assert_eq!(format_number(f64::NAN, 3), "NaN");
        assert_eq!(format_number(-1e-9, 4), "-1e-9");
    }

    #[test]
    fn percent_prints_the_fraction_times_100() {
        assert_eq!(format_percent(0.9), "90%");
        assert_eq!(format_percent(0.85), "85%");
        assert_eq!(format_percent(0.07), "7%");
        assert_eq!(format_percent(0.29), "29%");
        assert_eq!(format_percent(0.125), "12.5%");
        assert_eq!(format_percent(0.001), "0.1%");
        assert_eq!(format_percent(1.0), "100%");
        assert_eq!(format_percent(2.5), "250%");
        assert_eq!(format_percent(1.0 / 3.0), "33.33%");
        assert_eq!(format_percent(-0.05), "-5%");
        // Zero, negative zero and float dust all print as a plain 0%.
        assert_eq!(format_percent(0.0), "0%");
        assert_eq!(format_percent(-0.0), "0%");
        assert_eq!(format_percent(-1e-17), "0%");
        assert_eq!(format_percent(1e-13), "0%");
        assert_eq!(format_percent(-0.0000004), "-4e-5%");
        assert_eq!(format_percent(f64::NAN), "NaN%");
    }

    proptest::proptest! {
        #[test]
        fn percent_reads_back_to_the_fraction(v in -10.0f64..10.0) {
            let s = format_percent(v);
            proptest::prop_assert!(!s.starts_with("-0%"), "{s}");
            let n: f64 = s.trim_end_matches('%').parse().map_err(|e| {
                proptest::test_runner::TestCaseError::fail(format!("{s}: {e}"))
            })?;
            // Four significant digits: within half a unit of the fourth digit, or dust.
            let tol = (v.abs() * 100.0 * 5e-4).max(1e-9);
            proptest::prop_assert!((n - v * 100.0).abs() <= tol, "{v} printed {s}");
        }
    }

    #[test]
    fn every_unit_converts_to_si() {
        // (value, unit, SI value, dimension)
        let cases: &[(f64, &str, f64, Dim)] = &[
            (25.4, "mm", 0.0254, Dim::LENGTH),
            (1.0, "inch", 0.0254, Dim::LENGTH),
            (1.0, "ft", 0.3048, Dim::LENGTH),
            (2.0, "km", 2000.0, Dim::LENGTH),
            (1.0, "lb", 0.453_592_37, Dim::MASS),
            (16.0, "oz", 0.453_592_37, Dim::MASS),
            (1.0, "t", 1000.0, Dim::MASS),
            (1.0, "lbf", 4.448_221_615_260_5, Dim::FORCE),
            (3.0, "kN", 3000.0, Dim::FORCE),
            (2.0, "min", 120.0, Dim::TIME),
            (1.0, "h", 3600.0, Dim::TIME),
            (180.0, "deg", std::f64::consts::PI, Dim::ANGLE),
            (9.81, "m/s^2", 9.81, Dim::ACCELERATION),
            (1.0, "gn", 9.806_65, Dim::ACCELERATION),
            (2.0, "gn", 19.6133, Dim::ACCELERATION),
            (1.0, "N*mm", 1e-3, Dim::TORQUE),
            (2.0, "kPa", 2000.0, Dim::PRESSURE),
            (1.0, "mm^2", 1e-6, Dim::AREA),
            (1.0, "kg*m^2", 1.0, Dim::INERTIA),
            (50.0, "%", 0.5, Dim::DIMENSIONLESS),
        ];
        for (v, unit, si, dim) in cases {
            let q = Quantity::with_unit(*v, unit).unwrap();
            assert_eq!(q.dim, *dim, "{unit}");
            assert!(
                (q.value - si).abs() <= 1e-12 * si.abs().max(1.0),
                "{v} {unit}: {}",
                q.value
            );
            assert!((q.in_unit(unit).unwrap() - v).abs() <= 1e-9 * v.abs().max(1.0));
        }
    }

    #[test]
    fn display_picks_readable_units_for_every_dimension() {
        assert_eq!(Quantity::newtons(0.005).to_string(), "5 mN");
        // Zero and the threshold itself stay in the base unit; below it, in the milli unit.
        assert_eq!(Quantity::newtons(0.0).to_string(), "0 N");
        assert_eq!(Quantity::newtons(0.1).to_string(), "0.1 N");
        assert_eq!(Quantity::newtons(-0.05).to_string(), "-50 mN");
        assert_eq!(Quantity::new(0.0, Dim::TIME).to_string(), "0 s");
        assert_eq!(Quantity::new(0.0, Dim::TORQUE).to_string(), "0 N*m");
        assert_eq!(Quantity::new(0.05, Dim::TORQUE).to_string(), "50 N*mm");
        assert_eq!(Quantity::new(1.2, Dim::TORQUE).to_string(), "1.2 N*m");
        assert_eq!(Quantity::new(2.0e6, Dim::PRESSURE).to_string(), "2 MPa");
        assert_eq!(
            Quantity::new(9.81, Dim::ACCELERATION).to_string(),
            "9.81 m/s^2"
        );
        assert_eq!(Quantity::new(0.002, Dim::TIME).to_string(), "2 ms");
        assert_eq!(Quantity::new(1e-6, Dim::AREA).to_string(), "1 mm^2");
        assert_eq!(
            Quantity::new(1100.0, Dim::DENSITY).to_string(),
            "1100 kg/m^3"
        );
        assert_eq!(Quantity::meters(-0.02).to_string(), "-20 mm");
    }

    #[test]
    fn display_round_trips_through_with_unit() {
        for q in [
            Quantity::meters(0.0853),
            Quantity::kilograms(0.35),
            Quantity::newtons(23.62),
            Quantity::radians(0.5),
            Quantity::new(0.3, Dim::TORQUE),
        ] {
            let text = q.to_string();
            let (num, unit) = text.split_once(' ').unwrap();
            let back = Quantity::with_unit(num.parse().unwrap(), unit).unwrap();
            assert_eq!(back.dim, q.dim);
            // Four significant digits.
            assert!(
                (back.value - q.value).abs() <= 5e-4 * q.value.abs(),
                "{text}"
            );
        }
    }

    #[test]
    fn arithmetic_checks_dimensions() {
        let a = Quantity::meters(0.1);
        let b = Quantity::with_unit(50.0, "mm").unwrap();
        assert!((a.checked_add(b).unwrap().value - 0.15).abs() < 1e-12);
        assert!((a.checked_sub(b).unwrap().value - 0.05).abs() < 1e-12);
        assert_eq!(a.checked_cmp(b), Ok(Some(std::cmp::Ordering::Greater)));
        let m = Quantity::kilograms(1.0);
        let err = a.checked_add(m).unwrap_err();
        assert_eq!(err.to_string(), "cannot add length and mass");
        assert!(a.checked_cmp(m).is_err());
        let f = m * Quantity::new(9.81, Dim::ACCELERATION);
        assert_eq!(f.dim, Dim::FORCE);
        assert_eq!((f * a).dim, Dim::TORQUE);
        assert_eq!((f / m).dim, Dim::ACCELERATION);
        assert_eq!((-a).value, -0.1);
    }

    #[test]
    fn standard_gravity_is_exact_and_never_displayed() {
        let g = Quantity::with_unit(1.0, "gn").unwrap();
        assert_eq!(g.value, 9.806_65);
        assert_eq!(g.dim, Dim::ACCELERATION);
        // `g` is still the gram.
        assert_eq!(Quantity::with_unit(1.0, "g").unwrap().dim, Dim::MASS);
        // mass * (a + 1 gn) is a force: 2 kg * (0.5 m/s^2 + 1 gn) = 20.6133 N.
        let a = Quantity::with_unit(0.5, "m/s^2").unwrap();
        let f = Quantity::kilograms(2.0) * a.checked_add(g).unwrap();
        assert_eq!(f.dim, Dim::FORCE);
        assert!((f.value - 20.6133).abs() < 1e-12);
        // Accelerations print in m/s^2, whatever unit they were written in.
        assert_eq!(g.to_string(), "9.807 m/s^2");
        assert_eq!(
            Quantity::with_unit(3.0, "gn").unwrap().to_string(),
            "29.42 m/s^2"
        );
        assert_eq!(g.in_unit("gn"), Some(1.0));
    }

    #[test]
    fn exponents_saturate_instead_of_overflowing() {
        let d = Dim::new(100, 0, 0, 0) * Dim::new(100, 0, 0, 0);
        assert_eq!(d.length, i8::MAX);
        assert_eq!(Dim::new(i8::MIN, 0, 0, 0).inv().length, i8::MAX);
        assert!(resolve_unit(&[("m", 127), ("m", 127)]).is_ok());
    }

    #[test]
    fn dims_by_name_round_trip() {
        for name in Dim::names() {
            let d = Dim::from_name(name).unwrap();
            assert_eq!(d.name(), Some(name));
        }
        assert_eq!((Dim::FORCE * Dim::LENGTH), Dim::TORQUE);
        assert_eq!(Dim::FORCE / Dim::MASS, Dim::ACCELERATION);
    }
}
