//! Grasp names in Feix terms: the one place where observed grasp names and the engine's ranked
//! grasps meet.
//!
//! Observations name Feix GRASP grasps (Feix et al. 2016), in the Yale dataset's older spelling
//! or the 2016 one. The engine ranks the leaves of a taxonomy by number: the Feix taxonomy's
//! numbers are Feix numbers, and Cutkosky's 1-16 are Feix 1-16 one to one (Feix 2016 kept
//! Cutkosky's numbers; ../shared/DOMAIN.md section 1), so a ranked grasp's number is its Feix
//! number under either taxonomy. `platform` is Cutkosky's and outside the Feix taxonomy: it is
//! known but unmatched, so it can be observed and never predicted.

/// The 33 Feix grasps by number (index 0 is Feix 1), as DOMAIN.md lists them.
pub const FEIX_NAMES: [&str; 33] = [
    "Large Diameter",
    "Small Diameter",
    "Medium Wrap",
    "Adducted Thumb",
    "Light Tool",
    "Prismatic 4 Finger",
    "Prismatic 3 Finger",
    "Prismatic 2 Finger",
    "Palmar Pinch",
    "Power Disk",
    "Power Sphere",
    "Precision Disk",
    "Precision Sphere",
    "Tripod",
    "Fixed Hook",
    "Lateral",
    "Index Finger Extension",
    "Extension Type",
    "Distal Type",
    "Writing Tripod",
    "Tripod Variation",
    "Parallel Extension",
    "Adduction Grip",
    "Tip Pinch",
    "Lateral Tripod",
    "Sphere 4 Finger",
    "Quadpod",
    "Sphere 3 Finger",
    "Stick",
    "Palmar",
    "Ring",
    "Ventral",
    "Inferior Pincer",
];

/// The Yale dataset's older spellings that differ from the 2016 names
/// (../shared/data/human-grasps/README.md).
const OLD_SPELLINGS: [(&str, u8); 9] = [
    ("thumb 2 finger", 8),
    ("thumb 3 finger", 7),
    ("thumb 4 finger", 6),
    ("thumb index finger", 9),
    ("adduction", 23),
    ("sphere 3 finger", 28),
    ("sphere 4 finger", 26),
    ("fixed hook", 15),
    ("lateral pinch", 16),
];

/// Observed grasps outside the Feix taxonomy: counted as observations no prediction can match.
pub const UNMATCHED: [&str; 1] = ["platform"];

/// What an observed grasp name stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Grasp {
    /// A Feix grasp, by number (1..=33).
    Feix(u8),
    /// Known, but outside the taxonomy (`platform`).
    Unmatched,
}

impl Grasp {
    /// The display name: the Feix 2016 name, or the unmatched name.
    pub fn name(self) -> &'static str {
        match self {
            Grasp::Feix(n) => feix_name(n).unwrap_or("?"),
            Grasp::Unmatched => UNMATCHED[0],
        }
    }

    /// The grasp's Feix number, `None` for `platform`.
    pub fn feix(self) -> Option<u8> {
        match self {
            Grasp::Feix(n) => Some(n),
            Grasp::Unmatched => None,
        }
    }
}

/// Lower case, with hyphens, underscores and runs of spaces as one space.
fn normalise(name: &str) -> String {
    name.to_lowercase()
        .split(|c: char| c.is_whitespace() || c == '-' || c == '_')
        .filter(|w| !w.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The Feix name of number `n` (1..=33).
pub fn feix_name(n: u8) -> Option<&'static str> {
    FEIX_NAMES.get(usize::from(n).checked_sub(1)?).copied()
}

/// An observed grasp name (either spelling, any case, `-` or `_` for spaces) as a grasp.
pub fn parse_grasp(name: &str) -> Option<Grasp> {
    let key = normalise(name);
    if UNMATCHED.contains(&key.as_str()) {
        return Some(Grasp::Unmatched);
    }
    if let Some((_, n)) = OLD_SPELLINGS.iter().find(|(s, _)| *s == key) {
        return Some(Grasp::Feix(*n));
    }
    FEIX_NAMES
        .iter()
        .position(|f| normalise(f) == key)
        .and_then(|i| u8::try_from(i + 1).ok())
        .map(Grasp::Feix)
}

/// Taxonomies whose leaf numbers are Feix numbers (Cutkosky's 1-16 are Feix 1-16).
pub const COMPARABLE_TAXONOMIES: [&str; 2] = ["feix", "cutkosky"];

/// The Feix number of a ranked grasp of `taxonomy` with leaf number `number`.
pub fn feix_of(taxonomy: &str, number: Option<u32>) -> Option<u8> {
    let n = u8::try_from(number?).ok()?;
    match taxonomy {
        "feix" if (1..=33).contains(&n) => Some(n),
        "cutkosky" if (1..=16).contains(&n) => Some(n),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn old_and_new_spellings_name_the_same_grasp() {
        assert_eq!(parse_grasp("thumb-2 finger"), Some(Grasp::Feix(8)));
        assert_eq!(parse_grasp("Prismatic 2 Finger"), Some(Grasp::Feix(8)));
        assert_eq!(parse_grasp("lateral pinch"), Some(Grasp::Feix(16)));
        assert_eq!(parse_grasp("Lateral"), Some(Grasp::Feix(16)));
        assert_eq!(parse_grasp("medium_wrap"), Some(Grasp::Feix(3)));
        assert_eq!(parse_grasp("inferior pincer"), Some(Grasp::Feix(33)));
        assert_eq!(parse_grasp("platform"), Some(Grasp::Unmatched));
        assert_eq!(parse_grasp("tongs"), None);
    }

    #[test]
    fn every_feix_name_parses_to_its_number() {
        for n in 1..=33u8 {
            let name = feix_name(n).unwrap_or_default();
            assert_eq!(parse_grasp(name), Some(Grasp::Feix(n)), "{name}");
        }
    }

    #[test]
    fn cutkosky_numbers_beyond_16_are_not_feix() {
        assert_eq!(feix_of("cutkosky", Some(14)), Some(14));
        assert_eq!(feix_of("cutkosky", Some(17)), None);
        assert_eq!(feix_of("feix", Some(33)), Some(33));
        assert_eq!(feix_of("other", Some(3)), None);
    }
}
