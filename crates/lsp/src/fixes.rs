//! Quick fixes from the checker's "did you mean `X`?" notes: the misspelt word under the
//! diagnostic's primary label is replaced with the suggestion. When the label covers a dotted
//! name (`object.mas`) and the suggestion is one segment (`mass`), the segment closest to the
//! suggestion is the one replaced.

use dsl::ast::Span;

/// One replacement.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Fix {
    /// What to replace.
    pub span: Span,
    /// The text to put there.
    pub replacement: String,
}

/// The word a note suggests: `X` of "did you mean `X`?".
fn suggested(note: &str) -> Option<&str> {
    let rest = note.strip_prefix("did you mean `")?;
    let end = rest.find('`')?;
    let word = &rest[..end];
    (!word.is_empty()).then_some(word)
}

/// The fixes the notes of a diagnostic at `span` of `text` offer.
pub fn suggestions(text: &str, span: Span, notes: &[String]) -> Vec<Fix> {
    let Some(written) = text.get(span.start..span.end) else {
        return Vec::new();
    };
    notes
        .iter()
        .filter_map(|n| suggested(n))
        .filter_map(|s| {
            if s.contains('.') || !written.contains('.') {
                return (written != s).then(|| Fix {
                    span,
                    replacement: s.to_string(),
                });
            }
            // The dotted segment closest to the suggestion.
            let mut best: Option<(usize, usize, &str)> = None;
            let mut at = 0;
            for seg in written.split('.') {
                let d = distance(seg, s);
                if best.is_none_or(|(bd, _, _)| d < bd) {
                    best = Some((d, at, seg));
                }
                at += seg.len() + 1;
            }
            let (_, at, seg) = best?;
            let start = span.start + at;
            (seg != s).then(|| Fix {
                span: Span::new(start, start + seg.len()),
                replacement: s.to_string(),
            })
        })
        .collect()
}

/// Levenshtein distance over characters.
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = if ca == *cb {
                prev
            } else {
                1 + prev.min(row[j]).min(cur)
            };
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_the_closest_segment() {
        let text = "x object.mas > 1";
        let fixes = suggestions(text, Span::new(2, 12), &["did you mean `mass`?".into()]);
        assert_eq!(
            fixes,
            [Fix {
                span: Span::new(9, 12),
                replacement: "mass".into()
            }]
        );
        let fixes = suggestions(
            "cutkosky.precisoin",
            Span::new(0, 18),
            &["did you mean `cutkosky.precision`?".into()],
        );
        assert_eq!(fixes[0].span, Span::new(0, 18));
    }

    #[test]
    fn other_notes_offer_nothing() {
        assert!(suggestions("5 mmm", Span::new(2, 5), &["units are: mm".into()]).is_empty());
        assert!(suggestions("5 mmm", Span::new(2, 99), &["did you mean `mm`?".into()]).is_empty());
        assert_eq!(distance("kitten", "sitting"), 3);
    }
}
