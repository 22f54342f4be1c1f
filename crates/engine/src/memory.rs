//! Working memory: entities and their facts (`entity.slot = value`), each with its provenance
//! and a version stamp that changes whenever its value does.

use super::builtins::FactSource;
use super::hash::FxMap;
use super::ir::{Program, SlotRef, Sym};
use super::value::{EntityRef, Name, Provenance, Value};

pub(crate) type FactId = u32;

#[derive(Clone, Debug)]
pub(crate) struct EntityInfo {
    pub kind: Name,
    pub name: Name,
    /// Single-entity kinds exist from the start; they are present once the problem gives them
    /// or a rule derives one of their facts.
    pub present: bool,
}

#[derive(Clone, Debug)]
pub(crate) struct Fact {
    pub entity: u32,
    pub slot: Name,
    pub value: Value,
    pub provenance: Provenance,
    pub version: u64,
}

/// The result of writing a fact.
pub(crate) struct Write {
    pub changed: bool,
    pub previous: Option<Value>,
}

#[derive(Clone, Debug)]
pub(crate) struct Memory<'p> {
    pub prog: &'p Program,
    pub entities: Vec<EntityInfo>,
    by_kind: FxMap<Name, Vec<u32>>,
    by_ref: FxMap<(Name, Name), u32>,
    pub facts: Vec<Fact>,
    index: FxMap<(u32, Sym), FactId>,
    /// Slots no rule mentions get ids after the program's own.
    late_slots: FxMap<Name, Sym>,
    late_names: Vec<Name>,
    clock: u64,
}

impl<'p> Memory<'p> {
    pub fn new(prog: &'p Program) -> Memory<'p> {
        let entities: Vec<EntityInfo> = prog
            .roots
            .iter()
            .map(|k| EntityInfo {
                kind: k.clone(),
                name: k.clone(),
                present: false,
            })
            .collect();
        let mut by_ref = FxMap::default();
        for (i, e) in entities.iter().enumerate() {
            if let Ok(i) = u32::try_from(i) {
                by_ref.insert((e.kind.clone(), e.name.clone()), i);
            }
        }
        Memory {
            prog,
            entities,
            by_kind: FxMap::default(),
            by_ref,
            facts: Vec::new(),
            index: FxMap::default(),
            late_slots: FxMap::default(),
            late_names: Vec::new(),
            clock: 0,
        }
    }

    fn root(&self, kind: &str) -> Option<u32> {
        if self.prog.plural.contains(kind) {
            return None;
        }
        self.prog
            .roots
            .iter()
            .position(|r| &**r == kind)
            .and_then(|i| u32::try_from(i).ok())
    }

    /// The entity of this kind and name, created if new. A single-entity kind has one entity,
    /// which takes the name given.
    pub fn entity(&mut self, kind: &str, name: &str) -> u32 {
        if let Some(id) = self.root(kind) {
            if let Some(e) = self.entities.get_mut(id as usize) {
                let old = (e.kind.clone(), e.name.clone());
                e.name = Name::from(name);
                e.present = true;
                let new = (e.kind.clone(), e.name.clone());
                self.by_ref.remove(&old);
                self.by_ref.insert(new, id);
            }
            return id;
        }
        let key = (Name::from(kind), Name::from(name));
        if let Some(id) = self.by_ref.get(&key) {
            return *id;
        }
        let id = u32::try_from(self.entities.len()).unwrap_or(u32::MAX);
        self.entities.push(EntityInfo {
            kind: key.0.clone(),
            name: key.1.clone(),
            present: true,
        });
        self.by_kind.entry(key.0.clone()).or_default().push(id);
        self.by_ref.insert(key, id);
        id
    }

    /// The entities of a kind, in creation order.
    pub fn of_kind(&self, kind: &str) -> Vec<u32> {
        if let Some(id) = self.root(kind) {
            return match self.entities.get(id as usize) {
                Some(e) if e.present => vec![id],
                _ => Vec::new(),
            };
        }
        self.by_kind.get(kind).cloned().unwrap_or_default()
    }

    pub fn find(&self, r: &EntityRef) -> Option<u32> {
        self.by_ref.get(&(r.kind.clone(), r.name.clone())).copied()
    }

    pub fn entity_ref(&self, id: u32) -> Option<EntityRef> {
        self.entities.get(id as usize).map(|e| EntityRef {
            kind: e.kind.clone(),
            name: e.name.clone(),
        })
    }

    pub fn is_present(&self, id: u32) -> bool {
        self.entities.get(id as usize).is_some_and(|e| e.present)
    }

    fn slot_id(&self, name: &str) -> Option<Sym> {
        self.prog
            .slots
            .get(name)
            .or_else(|| self.late_slots.get(name).copied())
    }

    /// The slot's id and shared name, made for a slot no rule mentions.
    fn slot_id_mut(&mut self, name: &str) -> (Sym, Name) {
        if let Some(s) = self.prog.slots.get(name) {
            let n = self
                .prog
                .slots
                .name(s)
                .cloned()
                .unwrap_or_else(|| Name::from(name));
            return (s, n);
        }
        if let Some(s) = self.late_slots.get(name) {
            let i = (*s as usize).saturating_sub(self.prog.slots.len());
            let n = self
                .late_names
                .get(i)
                .cloned()
                .unwrap_or_else(|| Name::from(name));
            return (*s, n);
        }
        let id = Sym::try_from(self.prog.slots.len() + self.late_names.len()).unwrap_or(Sym::MAX);
        let n = Name::from(name);
        self.late_slots.insert(n.clone(), id);
        self.late_names.push(n.clone());
        (id, n)
    }

    pub fn lookup(&self, entity: u32, slot: &SlotRef) -> Option<FactId> {
        let sym = match slot.sym {
            Some(s) => s,
            None => self.slot_id(&slot.name)?,
        };
        self.index.get(&(entity, sym)).copied()
    }

    pub fn lookup_name(&self, entity: u32, slot: &str) -> Option<FactId> {
        let sym = self.slot_id(slot)?;
        self.index.get(&(entity, sym)).copied()
    }

    pub fn fact(&self, id: FactId) -> Option<&Fact> {
        self.facts.get(id as usize)
    }

    /// Writes `entity.slot = value`. A value equal to the current one changes nothing (no new
    /// version), so a rule re-deriving the same value does not wake the rules that read it.
    pub fn write(
        &mut self,
        entity: u32,
        slot: &str,
        value: Value,
        provenance: Provenance,
    ) -> Write {
        if let Some(e) = self.entities.get_mut(entity as usize) {
            e.present = true;
        }
        let (sym, name) = self.slot_id_mut(slot);
        if let Some(id) = self.index.get(&(entity, sym)).copied()
            && let Some(f) = self.facts.get_mut(id as usize)
        {
            let same = f.value.equals(&value).unwrap_or(false)
                && std::mem::discriminant(&f.value) == std::mem::discriminant(&value);
            if same {
                return Write {
                    changed: false,
                    previous: Some(f.value.clone()),
                };
            }
            self.clock += 1;
            let previous = std::mem::replace(&mut f.value, value);
            f.provenance = provenance;
            f.version = self.clock;
            return Write {
                changed: true,
                previous: Some(previous),
            };
        }
        self.clock += 1;
        let id = FactId::try_from(self.facts.len()).unwrap_or(FactId::MAX);
        self.facts.push(Fact {
            entity,
            slot: name,
            value,
            provenance,
            version: self.clock,
        });
        self.index.insert((entity, sym), id);
        Write {
            changed: true,
            previous: None,
        }
    }

    /// True for the single entity of a kind (`object`), false for one of many (`obstacle`).
    pub fn is_single(&self, entity: u32) -> bool {
        self.entities
            .get(entity as usize)
            .is_some_and(|e| self.root(&e.kind) == Some(entity))
    }

    /// `object.mass`, or `obstacle(wall).height` for an entity of a kind with many.
    pub fn fact_name(&self, entity: u32, slot: &str) -> String {
        match self.entities.get(entity as usize) {
            Some(e) if self.root(&e.kind) == Some(entity) => format!("{}.{slot}", e.kind),
            Some(e) => format!("{}({}).{slot}", e.kind, e.name),
            None => format!("?.{slot}"),
        }
    }
}

impl FactSource for Memory<'_> {
    fn fact(&self, entity: &EntityRef, slot: &str) -> Option<Value> {
        let id = self.find(entity)?;
        let f = self.lookup_name(id, slot)?;
        self.facts.get(f as usize).map(|f| f.value.clone())
    }
}
