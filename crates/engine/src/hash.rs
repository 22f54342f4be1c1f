//! The hasher of the engine's internal maps (dense ids and short names): foldhash's fast hasher
//! with a fixed seed, so that a map's iteration order is the same on every run. Not resistant to
//! crafted collisions, which cost only time here: no map is keyed by anything an attacker
//! controls beyond the names in the knowledge base and problem files.

use std::collections::{HashMap, HashSet};

use foldhash::fast::FixedState;

/// A hash map with the engine's fixed-seed hasher.
pub(crate) type FxMap<K, V> = HashMap<K, V, FixedState>;
/// A hash set with the engine's fixed-seed hasher.
pub(crate) type FxSet<K> = HashSet<K, FixedState>;
