//! Answers to costly queries on one object model, kept with the model: the rules' `face_pairs`
//! builtin and the grip planner ask the same face-pair search of the same object, and on a 16k
//! triangle mesh it is the costliest step of both.
//!
//! An answer is keyed by its type (the query kind) and the exact bits of every parameter of the
//! query, so a hit returns what computing again would. A clone of the model (and so a moved
//! model, which is a changed clone) starts empty. The cache knows no query: each query's module
//! makes its key and stores its own answer type, so the model that holds the cache depends on
//! no query module.

use std::any::{Any, TypeId};
use std::sync::{Arc, Mutex};

/// Answers kept per query kind; a session that asks with ever new parameters (a REPL changing
/// the hand) keeps only the most recent.
const KEPT: usize = 8;

/// A query's parameters, as the bits of each `f64`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct QueryKey(Vec<u64>);

impl QueryKey {
    /// The key of a query with these parameters.
    pub(crate) fn of(parameters: &[f64]) -> QueryKey {
        QueryKey(parameters.iter().map(|p| p.to_bits()).collect())
    }
}

/// One kept answer.
struct Kept {
    kind: TypeId,
    key: QueryKey,
    answer: Arc<dyn Any + Send + Sync>,
}

/// The kept answers of one model.
#[derive(Default)]
pub(crate) struct QueryCache {
    kept: Mutex<Vec<Kept>>,
}

impl QueryCache {
    /// The kept answer of type `T` for `key`, if any.
    pub(crate) fn get<T: Any + Send + Sync>(&self, key: &QueryKey) -> Option<Arc<T>> {
        // A poisoned lock only means a panic elsewhere: answer "not kept" and compute.
        let kept = self.kept.lock().ok()?;
        let kind = TypeId::of::<T>();
        let hit = kept.iter().find(|k| k.kind == kind && k.key == *key)?;
        hit.answer.clone().downcast::<T>().ok()
    }

    /// Keeps `answer` for `key`, dropping the oldest answer of its kind beyond [`KEPT`].
    pub(crate) fn keep<T: Any + Send + Sync>(&self, key: QueryKey, answer: Arc<T>) {
        let Ok(mut kept) = self.kept.lock() else {
            return;
        };
        let kind = TypeId::of::<T>();
        if kept.iter().any(|k| k.kind == kind && k.key == key) {
            return;
        }
        if kept.iter().filter(|k| k.kind == kind).count() >= KEPT
            && let Some(oldest) = kept.iter().position(|k| k.kind == kind)
        {
            kept.remove(oldest);
        }
        kept.push(Kept { kind, key, answer });
    }

    /// How many answers are kept.
    pub(crate) fn len(&self) -> usize {
        self.kept.lock().map_or(0, |k| k.len())
    }
}

impl Clone for QueryCache {
    fn clone(&self) -> QueryCache {
        QueryCache::default()
    }
}

impl std::fmt::Debug for QueryCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "QueryCache({} kept)", self.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn answers_are_kept_by_kind_and_key() {
        let cache = QueryCache::default();
        let key = QueryKey::of(&[0.5, -0.0]);
        cache.keep(key.clone(), Arc::new(7u32));
        assert_eq!(cache.get::<u32>(&key).as_deref(), Some(&7));
        // Another kind under the same key, and the same kind under another key, are misses.
        assert_eq!(cache.get::<u64>(&key), None);
        assert_eq!(cache.get::<u32>(&QueryKey::of(&[0.5, 0.0])), None);
        // Keeping again under a kept key keeps the first answer.
        cache.keep(key.clone(), Arc::new(8u32));
        assert_eq!(cache.get::<u32>(&key).as_deref(), Some(&7));
        assert_eq!(cache.len(), 1);
        assert_eq!(cache.clone().len(), 0);
    }

    #[test]
    fn each_kind_keeps_its_most_recent_answers() {
        let cache = QueryCache::default();
        cache.keep(QueryKey::of(&[-1.0]), Arc::new("other kind"));
        for k in 0..(KEPT + 3) {
            cache.keep(QueryKey::of(&[k as f64]), Arc::new(k));
        }
        assert_eq!(cache.len(), KEPT + 1);
        assert_eq!(cache.get::<usize>(&QueryKey::of(&[2.0])), None);
        assert_eq!(
            cache.get::<usize>(&QueryKey::of(&[3.0])).as_deref(),
            Some(&3)
        );
        assert!(cache.get::<&str>(&QueryKey::of(&[-1.0])).is_some());
    }
}
