//! The observation table: one row per (object, task), with the object's dimensions, mass,
//! rigidity and shape, the task, and the grasps people were seen to use, with counts.
//!
//! Two forms, the same columns (docs/KNOWLEDGE.md, "The calibration table"):
//! - CSV with a header line, RFC 4180 quoting; `grasps` is `name:count;name:count;...`;
//! - JSON `{"format": "prehensile.observations/1", "rows": [{"object": "...", ...}]}`, each
//!   row an object of the same columns (numbers or strings), `grasps` either that string or a
//!   list of `[name, count]` pairs.
//!
//! Required columns: `object`, `a_cm`, `b_cm`, `c_cm`, `mass_g`, `n`, `grasps`; every other
//! column is kept as text for the column mapping to match on. A column holding counts of labels
//! (`force` is `weight:204;interaction:1` in the Yale table) is read as its most frequent label.

use std::collections::BTreeMap;

use super::EvaluationError;
use super::feix::{Grasp, parse_grasp};

/// One observed grasp type in a row.
#[derive(Clone, Debug, PartialEq)]
pub struct Observed {
    /// As the table spells it.
    pub name: String,
    /// The grasp it names in Feix terms, or unmatched.
    pub grasp: Grasp,
    /// How often it was observed.
    pub count: u32,
}

/// One row of the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Where the row is: the CSV line (1-based, the header is line 1) or the JSON row (1-based).
    pub line: usize,
    /// The object's name.
    pub object: String,
    /// The object's three dimensions in cm, as given (the Yale table: largest first).
    pub dims_cm: [f64; 3],
    /// Mass in grams.
    pub mass_g: f64,
    /// Every other column as text (label-count columns as their most frequent label).
    pub columns: BTreeMap<String, String>,
    /// Grasps observed in all.
    pub n: u32,
    /// Observed grasps, most frequent first (ties in the table's order).
    pub grasps: Vec<Observed>,
}

impl Row {
    /// The most frequent observed grasp (the first listed on a tie).
    pub fn majority(&self) -> Option<Grasp> {
        self.grasps.first().map(|g| g.grasp)
    }

    /// How many observations were of `grasp`.
    pub fn count_of(&self, grasp: Grasp) -> u32 {
        self.grasps
            .iter()
            .filter(|o| o.grasp == grasp)
            .map(|o| o.count)
            .sum()
    }

    /// A column's text (the mapping's `when` reads these).
    pub fn column(&self, name: &str) -> Option<&str> {
        match name {
            "object" => Some(&self.object),
            _ => self.columns.get(name).map(String::as_str),
        }
    }

    /// A label for messages: `line 12 (spray bottle, holding)`.
    pub fn label(&self) -> String {
        match self.columns.get("task_group") {
            Some(t) => format!("line {} ({}, {t})", self.line, self.object),
            None => format!("line {} ({})", self.line, self.object),
        }
    }
}

/// The rows of a table file, by its form: JSON when the text starts with `{`, CSV otherwise.
pub fn read_table(file: &str, text: &str) -> Result<Vec<Row>, EvaluationError> {
    if text.trim_start().starts_with('{') {
        read_json(file, text)
    } else {
        read_csv(file, text)
    }
}

fn bad(file: &str, line: usize, message: impl Into<String>) -> EvaluationError {
    EvaluationError::Table {
        file: file.to_string(),
        line,
        message: message.into(),
    }
}

/// Splits CSV text into records of fields (RFC 4180: quoted fields may hold commas, doubled
/// quotes and line breaks). Each record comes with the line it starts on.
fn csv_records(file: &str, text: &str) -> Result<Vec<(usize, Vec<String>)>, EvaluationError> {
    let mut records = Vec::new();
    let mut fields = Vec::new();
    let mut field = String::new();
    let mut line = 1;
    let mut start = 1;
    let mut quoted = false;
    let mut chars = text.chars().peekable();
    let mut any = false;
    while let Some(c) = chars.next() {
        if quoted {
            match c {
                '"' if chars.peek() == Some(&'"') => {
                    chars.next();
                    field.push('"');
                }
                '"' => quoted = false,
                '\n' => {
                    line += 1;
                    field.push(c);
                }
                _ => field.push(c),
            }
            continue;
        }
        match c {
            '"' if field.is_empty() => {
                quoted = true;
                any = true;
            }
            ',' => {
                fields.push(std::mem::take(&mut field));
                any = true;
            }
            '\r' => {}
            '\n' => {
                if any || !field.is_empty() {
                    fields.push(std::mem::take(&mut field));
                    records.push((start, std::mem::take(&mut fields)));
                }
                any = false;
                line += 1;
                start = line;
            }
            _ => {
                field.push(c);
                any = true;
            }
        }
    }
    if quoted {
        return Err(bad(file, start, "a quoted field is not closed"));
    }
    if any || !field.is_empty() {
        fields.push(field);
        records.push((start, fields));
    }
    Ok(records)
}

fn read_csv(file: &str, text: &str) -> Result<Vec<Row>, EvaluationError> {
    let records = csv_records(file, text)?;
    let mut it = records.into_iter();
    let Some((_, header)) = it.next() else {
        return Err(bad(file, 1, "the table is empty (no header line)"));
    };
    let header: Vec<String> = header.iter().map(|h| h.trim().to_string()).collect();
    check_header(file, &header)?;
    let mut rows = Vec::new();
    for (line, fields) in it {
        if fields.len() != header.len() {
            return Err(bad(
                file,
                line,
                format!(
                    "{} fields where the header has {}",
                    fields.len(),
                    header.len()
                ),
            ));
        }
        let cells: BTreeMap<String, String> = header
            .iter()
            .cloned()
            .zip(fields.into_iter().map(|f| f.trim().to_string()))
            .collect();
        rows.push(row(file, line, cells)?);
    }
    Ok(rows)
}

/// The columns every table has.
pub const REQUIRED: [&str; 7] = ["object", "a_cm", "b_cm", "c_cm", "mass_g", "n", "grasps"];

fn check_header(file: &str, header: &[String]) -> Result<(), EvaluationError> {
    for r in REQUIRED {
        if !header.iter().any(|h| h == r) {
            return Err(bad(
                file,
                1,
                format!("no `{r}` column (a table needs {})", REQUIRED.join(", ")),
            ));
        }
    }
    Ok(())
}

fn read_json(file: &str, text: &str) -> Result<Vec<Row>, EvaluationError> {
    let doc: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| bad(file, e.line(), format!("not valid JSON: {e}")))?;
    let format = doc.get("format").and_then(|f| f.as_str());
    if format != Some(OBSERVATIONS_FORMAT) {
        return Err(bad(
            file,
            1,
            format!("a JSON table has \"format\": \"{OBSERVATIONS_FORMAT}\""),
        ));
    }
    let Some(list) = doc.get("rows").and_then(|r| r.as_array()) else {
        return Err(bad(file, 1, "a JSON table has a \"rows\" list"));
    };
    let mut rows = Vec::with_capacity(list.len());
    for (i, r) in list.iter().enumerate() {
        let line = i + 1;
        let Some(obj) = r.as_object() else {
            return Err(bad(file, line, "a row is an object of columns"));
        };
        let mut cells = BTreeMap::new();
        for (k, v) in obj {
            let text = match (k.as_str(), v) {
                (_, serde_json::Value::String(s)) => s.clone(),
                (_, serde_json::Value::Number(n)) => n.to_string(),
                (_, serde_json::Value::Bool(b)) => b.to_string(),
                ("grasps", serde_json::Value::Array(pairs)) => {
                    let mut parts = Vec::new();
                    for p in pairs {
                        match p.as_array().map(Vec::as_slice) {
                            Some([serde_json::Value::String(name), count]) if count.is_u64() => {
                                parts.push(format!("{name}:{count}"))
                            }
                            _ => {
                                return Err(bad(
                                    file,
                                    line,
                                    "`grasps` is a list of [name, count] pairs",
                                ));
                            }
                        }
                    }
                    parts.join(";")
                }
                _ => {
                    return Err(bad(
                        file,
                        line,
                        format!("column `{k}` holds a string or a number"),
                    ));
                }
            };
            cells.insert(k.clone(), text);
        }
        let header: Vec<String> = cells.keys().cloned().collect();
        check_header(file, &header).map_err(|_| {
            bad(
                file,
                line,
                format!("a row needs the columns {}", REQUIRED.join(", ")),
            )
        })?;
        rows.push(row(file, line, cells)?);
    }
    Ok(rows)
}

/// The JSON table's format tag.
pub const OBSERVATIONS_FORMAT: &str = "prehensile.observations/1";

/// `label:count;label:count` pairs, or `None` when the text is not of that form.
fn label_counts(text: &str) -> Option<Vec<(String, u32)>> {
    if !text.contains(':') {
        return None;
    }
    text.split(';')
        .filter(|p| !p.trim().is_empty())
        .map(|p| {
            let (name, count) = p.rsplit_once(':')?;
            let count: u32 = count.trim().parse().ok()?;
            Some((name.trim().to_string(), count))
        })
        .collect()
}

fn row(
    file: &str,
    line: usize,
    mut cells: BTreeMap<String, String>,
) -> Result<Row, EvaluationError> {
    let mut number = |key: &str| -> Result<f64, EvaluationError> {
        let text = cells.remove(key).unwrap_or_default();
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
            _ => Err(bad(
                file,
                line,
                format!("`{key}` must be a number at least 0, got `{text}`"),
            )),
        }
    };
    let dims_cm = [number("a_cm")?, number("b_cm")?, number("c_cm")?];
    let mass_g = number("mass_g")?;
    let object = cells.remove("object").unwrap_or_default();
    if object.is_empty() {
        return Err(bad(file, line, "`object` is empty"));
    }
    let n_text = cells.remove("n").unwrap_or_default();
    let n: u32 = n_text.parse().map_err(|_| {
        bad(
            file,
            line,
            format!("`n` must be a whole number, got `{n_text}`"),
        )
    })?;
    let grasps_text = cells.remove("grasps").unwrap_or_default();
    let Some(pairs) = label_counts(&grasps_text) else {
        return Err(bad(
            file,
            line,
            format!("`grasps` is `name:count;name:count;...`, got `{grasps_text}`"),
        ));
    };
    let mut grasps = Vec::with_capacity(pairs.len());
    for (name, count) in pairs {
        let Some(grasp) = parse_grasp(&name) else {
            return Err(bad(
                file,
                line,
                format!(
                    "unknown grasp `{name}`: give a Feix GRASP name (`Medium Wrap`, `Prismatic 2 Finger`), the Yale spelling (`thumb-2 finger`) or `platform`"
                ),
            ));
        };
        grasps.push(Observed { name, grasp, count });
    }
    // Most frequent first; a stable sort keeps the table's order on ties.
    grasps.sort_by_key(|o| std::cmp::Reverse(o.count));
    let total: u32 = grasps.iter().map(|o| o.count).sum();
    if total != n {
        return Err(bad(
            file,
            line,
            format!("`n` is {n} but the grasp counts add up to {total}"),
        ));
    }
    for v in cells.values_mut() {
        if let Some(counts) = label_counts(v)
            && let Some(top) = counts
                .iter()
                .enumerate()
                .max_by_key(|(i, (_, c))| (*c, std::cmp::Reverse(*i)))
        {
            *v = top.1.0.clone();
        }
    }
    Ok(Row {
        line,
        object,
        dims_cm,
        mass_g,
        columns: cells,
        n,
        grasps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "object,a_cm,b_cm,c_cm,mass_g,force,task_group,n,grasps\n";

    #[test]
    fn csv_rows_read_with_quotes_and_label_counts() {
        let text = format!(
            "{HEAD}\"mug, blue\",10,8,8,300,weight:3;interaction:5,holding,5,medium wrap:2;thumb-2 finger:3\n"
        );
        let rows = read_table("t.csv", &text).unwrap_or_default();
        assert_eq!(rows.len(), 1);
        let r = &rows[0];
        assert_eq!(r.object, "mug, blue");
        assert_eq!(r.line, 2);
        assert_eq!(r.column("force"), Some("interaction"));
        assert_eq!(r.majority(), Some(Grasp::Feix(8)));
        assert_eq!(r.count_of(Grasp::Feix(3)), 2);
    }

    #[test]
    fn a_count_that_does_not_add_up_is_refused_at_its_line() {
        let text = format!("{HEAD}mug,10,8,8,300,weight:1,holding,4,medium wrap:3\n");
        let err = read_table("t.csv", &text).err().map(|e| e.to_string());
        assert_eq!(
            err.as_deref(),
            Some("t.csv:2: `n` is 4 but the grasp counts add up to 3")
        );
    }

    #[test]
    fn unknown_grasps_and_missing_columns_are_errors() {
        let text = format!("{HEAD}mug,10,8,8,300,weight:1,holding,1,tongs:1\n");
        assert!(
            read_table("t.csv", &text)
                .err()
                .is_some_and(|e| e.to_string().contains("unknown grasp `tongs`"))
        );
        let err = read_table("t.csv", "object,a_cm\nmug,1\n").err();
        assert!(err.is_some_and(|e| e.to_string().contains("no `b_cm` column")));
    }

    #[test]
    fn json_rows_read_like_csv_rows() {
        let text = r#"{"format": "prehensile.observations/1", "rows": [
            {"object": "mug", "a_cm": 10, "b_cm": 8, "c_cm": 8, "mass_g": 300,
             "task_group": "holding", "n": 5, "grasps": [["medium wrap", 2], ["thumb-2 finger", 3]]}]}"#;
        let rows = read_table("t.json", text).unwrap_or_default();
        assert_eq!(rows.len(), 1);
        assert_eq!(rows[0].dims_cm, [10.0, 8.0, 8.0]);
        assert_eq!(rows[0].majority(), Some(Grasp::Feix(8)));
    }
}
