//! Answers to costly queries on one object model, kept with the model: the rules' `face_pairs`
//! builtin and the grip planner ask the same face-pair search of the same object, and on a 16k
//! triangle mesh it is the costliest step of both.
//!
//! An answer is keyed by the exact bits of every parameter of the query, so a hit returns what
//! computing again would. A clone of the model (and so a moved model, which is a changed clone)
//! starts empty.

use std::sync::{Arc, Mutex};

use super::facets::Facet;
use super::pairs::{FacePairParams, FacePairSearch};

/// Answers kept per query kind; a session that asks with ever new parameters (a REPL changing
/// the hand) keeps only the most recent.
const KEPT: usize = 8;

/// The parameters of a gripper face-pair search, as bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct PairsKey([u64; 8]);

impl PairsKey {
    pub(crate) fn new(angle_tolerance: f64, pad: [f64; 2], p: &FacePairParams) -> PairsKey {
        PairsKey(
            [
                angle_tolerance,
                pad[0],
                pad[1],
                p.max_angle,
                p.min_width,
                p.max_width,
                p.min_overlap_area,
                p.min_facet_area,
            ]
            .map(f64::to_bits),
        )
    }
}

/// The facets and the face-pair search of one query.
pub(crate) type PairsAnswer = Arc<(Vec<Facet>, FacePairSearch)>;

/// The kept answers of one model.
#[derive(Default)]
pub(crate) struct QueryCache {
    gripper_pairs: Mutex<Vec<(PairsKey, PairsAnswer)>>,
}

impl QueryCache {
    /// The kept answer for `key`, if any.
    pub(crate) fn gripper_pairs(&self, key: &PairsKey) -> Option<PairsAnswer> {
        // A poisoned lock only means a panic elsewhere: answer "not kept" and compute.
        let kept = self.gripper_pairs.lock().ok()?;
        kept.iter().find(|(k, _)| k == key).map(|(_, a)| a.clone())
    }

    /// Keeps `answer` for `key`, dropping the oldest beyond [`KEPT`].
    pub(crate) fn keep_gripper_pairs(&self, key: PairsKey, answer: PairsAnswer) {
        if let Ok(mut kept) = self.gripper_pairs.lock() {
            if kept.iter().any(|(k, _)| *k == key) {
                return;
            }
            if kept.len() >= KEPT {
                kept.remove(0);
            }
            kept.push((key, answer));
        }
    }

    /// How many answers are kept.
    pub(crate) fn len(&self) -> usize {
        self.gripper_pairs.lock().map_or(0, |k| k.len())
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
    use nalgebra::{Isometry3, Translation3, UnitQuaternion};

    use crate::{FacePairParams, MassSpec, ObjectModel, Primitive, gripper_face_pairs};

    fn model() -> ObjectModel {
        let p = Primitive::Box {
            size: [0.06, 0.08, 0.15],
        };
        ObjectModel::from_primitive(p, MassSpec::Mass(0.4)).unwrap()
    }

    #[test]
    fn a_kept_answer_is_the_computed_one() {
        let m = model();
        let params = FacePairParams::for_gripper(0.085, 0.8);
        let first = gripper_face_pairs(&m, 0.01, [0.02, 0.02], &params).unwrap();
        assert_eq!(m.kept_answers(), 1);
        assert!(!first.1.pairs.is_empty());
        let again = gripper_face_pairs(&m, 0.01, [0.02, 0.02], &params).unwrap();
        assert_eq!(m.kept_answers(), 1);
        assert_eq!(again, first);
        // A clone keeps nothing and computes the same.
        let fresh = m.clone();
        assert_eq!(fresh.kept_answers(), 0);
        assert_eq!(
            gripper_face_pairs(&fresh, 0.01, [0.02, 0.02], &params).unwrap(),
            first
        );
    }

    #[test]
    fn other_parameters_are_other_answers() {
        let m = model();
        let wide = FacePairParams::for_gripper(0.085, 0.8);
        let narrow = FacePairParams::for_gripper(0.07, 0.8);
        let a = gripper_face_pairs(&m, 0.01, [0.02, 0.02], &wide).unwrap();
        let b = gripper_face_pairs(&m, 0.01, [0.02, 0.02], &narrow).unwrap();
        let c = gripper_face_pairs(&m, 0.01, [0.03, 0.02], &narrow).unwrap();
        assert_eq!(m.kept_answers(), 3);
        // The 80 mm pair fits 85 mm but not 70 mm.
        assert!(a.1.pairs.len() > b.1.pairs.len());
        assert_eq!(
            b,
            gripper_face_pairs(&m.clone(), 0.01, [0.02, 0.02], &narrow).unwrap()
        );
        assert_eq!(
            c,
            gripper_face_pairs(&m.clone(), 0.01, [0.03, 0.02], &narrow).unwrap()
        );
    }

    #[test]
    fn a_moved_model_does_not_reuse_the_answer() {
        let m = model();
        let params = FacePairParams::for_gripper(0.085, 0.8);
        let here = gripper_face_pairs(&m, 0.01, [0.02, 0.02], &params).unwrap();
        let moved = m.transformed(&Isometry3::from_parts(
            Translation3::new(0.1, 0.0, 0.0),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3),
        ));
        let there = gripper_face_pairs(&moved, 0.01, [0.02, 0.02], &params).unwrap();
        assert_ne!(here.0[0].centroid, there.0[0].centroid);
    }

    #[test]
    fn only_the_most_recent_answers_are_kept() {
        let m = model();
        for k in 0..(super::KEPT + 3) {
            let params = FacePairParams::for_gripper(0.085 + 0.001 * k as f64, 0.8);
            gripper_face_pairs(&m, 0.01, [0.02, 0.02], &params).unwrap();
        }
        assert_eq!(m.kept_answers(), super::KEPT);
    }
}
