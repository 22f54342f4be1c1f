//! Small phrases every section builder uses: a key-value row, a grasp's title, a rule's
//! location, English joins.

use crate::model::KeyValue;

pub(super) fn kv(key: &str, value: impl Into<String>) -> KeyValue {
    KeyValue {
        key: key.to_string(),
        value: value.into(),
    }
}

/// `Thumb-4 Finger (#6)`, or the node's name when it has no label.
pub(super) fn title(label: Option<&str>, name: &str, number: Option<u32>) -> String {
    let l = label.unwrap_or(name);
    match number {
        Some(n) => format!("{l} (#{n})"),
        None => l.to_string(),
    }
}

pub(super) fn location(l: &engine::Location) -> String {
    format!("{}:{}", l.file, l.line)
}

pub(super) fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

pub(super) fn join_and(parts: &[String]) -> String {
    match parts {
        [] => String::new(),
        [a] => a.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}
