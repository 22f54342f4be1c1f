//! Fact libraries of the knowledge base: hands, materials, the friction table and the slot
//! schema, read from `.facts` files.

use std::collections::BTreeMap;

use serde::Serialize;

use engine::{Location, Value};

/// One fact of a library entity, with where it is written.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LibraryFact {
    /// The slot.
    pub slot: String,
    /// Its value.
    pub value: Value,
    /// Where it is written.
    pub location: Location,
}

/// A hand or material of the library.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LibraryEntity {
    /// `hand` or `material`.
    pub kind: String,
    /// Its name.
    pub name: String,
    /// Its doc comment, if written.
    pub doc: Option<String>,
    /// Its facts, in source order.
    pub facts: Vec<LibraryFact>,
    /// Where it is declared.
    pub location: Location,
}

impl LibraryEntity {
    /// The value of a slot.
    pub fn get(&self, slot: &str) -> Option<&Value> {
        self.facts.iter().find(|f| f.slot == slot).map(|f| &f.value)
    }
}

/// One pair of the friction table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrictionEntry {
    /// One material of the pair.
    pub a: String,
    /// The other material.
    pub b: String,
    /// Static coefficient of friction.
    pub mu: f64,
    /// The `friction` block it is in (`graspit`).
    pub table: String,
    /// Where the pair is written.
    pub location: Location,
}

/// Static friction by unordered material pair.
#[derive(Clone, Debug, Default, Serialize)]
pub struct FrictionTable {
    entries: BTreeMap<(String, String), FrictionEntry>,
}

fn key(a: &str, b: &str) -> (String, String) {
    if a <= b {
        (a.to_string(), b.to_string())
    } else {
        (b.to_string(), a.to_string())
    }
}

impl FrictionTable {
    /// Adds a pair; if the pair is already there, keeps the first and returns it.
    pub fn insert(&mut self, entry: FrictionEntry) -> Result<(), FrictionEntry> {
        let k = key(&entry.a, &entry.b);
        match self.entries.get(&k) {
            Some(first) => Err(first.clone()),
            None => {
                self.entries.insert(k, entry);
                Ok(())
            }
        }
    }

    /// The coefficient between two materials, in either order.
    pub fn lookup(&self, a: &str, b: &str) -> Option<&FrictionEntry> {
        self.entries.get(&key(a, b))
    }

    /// Every pair, sorted.
    pub fn entries(&self) -> impl Iterator<Item = &FrictionEntry> {
        self.entries.values()
    }

    /// The number of pairs.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True when there are no pairs.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

/// One declared slot.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SlotInfo {
    /// The slot's name.
    pub name: String,
    /// The type as written: `length`, `one_of(low, medium, high)`, `list(node)`.
    pub ty: String,
    /// Its doc comment, if written.
    pub doc: Option<String>,
    /// Where it is declared.
    pub location: Location,
}

/// The schema of one entity kind (a `slots` block; several blocks of one kind merge).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KindSchema {
    /// The entity kind (`object`, `hand`).
    pub kind: String,
    /// The first block's doc comment, if written.
    pub doc: Option<String>,
    /// The slots, in declaration order.
    pub slots: Vec<SlotInfo>,
}

impl KindSchema {
    /// The declared slot with this name.
    pub fn slot(&self, name: &str) -> Option<&SlotInfo> {
        self.slots.iter().find(|s| s.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use engine::Name;

    fn entry(a: &str, b: &str, mu: f64) -> FrictionEntry {
        FrictionEntry {
            a: a.into(),
            b: b.into(),
            mu,
            table: "t".into(),
            location: Location {
                file: Name::from("f"),
                line: 1,
                col: 1,
            },
        }
    }

    #[test]
    fn friction_pairs_are_unordered() {
        let mut t = FrictionTable::default();
        t.insert(entry("rubber", "metal", 1.0)).unwrap();
        assert_eq!(t.lookup("metal", "rubber").map(|e| e.mu), Some(1.0));
        assert_eq!(t.lookup("rubber", "metal").map(|e| e.mu), Some(1.0));
        assert!(t.lookup("rubber", "glass").is_none());
        let dup = t.insert(entry("metal", "rubber", 0.9)).unwrap_err();
        assert_eq!(dup.mu, 1.0);
        assert_eq!(t.len(), 1);
    }
}
