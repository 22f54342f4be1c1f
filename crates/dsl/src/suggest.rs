//! "Did you mean ...?" hints, by edit distance (the `strsim` crate).

/// The candidate closest to `word`, if it is close enough to be a likely typo: at most a third
/// of the word's length in edits (at least one), or a difference only in letter case.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(1);
    let mut best: Option<(usize, &'a str)> = None;
    for c in candidates {
        if c == word {
            continue;
        }
        let d = if c.eq_ignore_ascii_case(word) {
            0
        } else {
            strsim::damerau_levenshtein(word, c)
        };
        if d <= limit && best.is_none_or(|(bd, bc)| d < bd || (d == bd && c < bc)) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// `Some("did you mean `mm`?")` when a candidate is close to `word`.
pub fn did_you_mean<'a>(
    word: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<String> {
    closest(word, candidates).map(|c| format!("did you mean `{c}`?"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_typos_only() {
        assert_eq!(closest("mmm", ["mm", "m", "kg"]), Some("mm"));
        assert_eq!(closest("whne", ["when", "then", "end"]), Some("when"));
        assert_eq!(
            closest("precisoin", ["precision", "power"]),
            Some("precision")
        );
        assert_eq!(closest("xyz", ["precision", "power"]), None);
        assert_eq!(closest("KG", ["kg"]), Some("kg"));
    }
}
