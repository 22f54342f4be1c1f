//! Correspondences between the nodes of two taxonomies, written in the taxonomy files as an
//! attribute whose key is the other taxonomy's name: `cutkosky: cutkosky.medium_wrap` in a Feix
//! grasp, `feix: 3` (the other taxonomy's number) in a Cutkosky grasp. Only keys that name a
//! taxonomy of the same knowledge base are read this way; in a knowledge base without a `feix`
//! taxonomy, `feix: 3` is an ordinary attribute.
//!
//! A correspondence holds both ways, whichever file writes it; the checker
//! (`dsl::check::mapping`) reports values that name no node and the two files disagreeing.

use super::{AttrValue, NodeId, Taxonomy, TaxonomyError};

/// Every correspondence of a set of taxonomies: for taxonomy `t` and node `n`,
/// `links[t][n.index()]` lists the (taxonomy index, node) pairs it corresponds to, sorted.
#[derive(Clone, Debug, Default)]
pub(super) struct Links {
    links: Vec<Vec<Vec<(usize, NodeId)>>>,
}

/// What a mapping attribute's value names in `target`, if anything.
pub fn resolve_value(target: &Taxonomy, value: &AttrValue) -> Option<NodeId> {
    match value {
        AttrValue::Symbol(s) => match s.split_once('.') {
            Some((tax, node)) if tax == target.name() => target.by_name(node),
            Some(_) => None,
            None => target.by_name(s),
        },
        AttrValue::Number(q) if q.dim.is_dimensionless() && q.value.fract() == 0.0 => {
            let n = q.value;
            (n >= 1.0 && n <= f64::from(u32::MAX))
                .then(|| target.by_number(n as u32))
                .flatten()
        }
        _ => None,
    }
}

impl Links {
    /// Reads the mapping attributes of every node; values that name nothing are errors located
    /// at their node.
    pub(super) fn build(list: &[Taxonomy]) -> (Links, Vec<TaxonomyError>) {
        let mut links: Vec<Vec<Vec<(usize, NodeId)>>> =
            list.iter().map(|t| vec![Vec::new(); t.len()]).collect();
        let mut errors = Vec::new();
        for (ti, t) in list.iter().enumerate() {
            for id in t.nodes() {
                let node = t.node(id);
                for (key, value) in &node.attributes {
                    let Some(ui) = list.iter().position(|u| u.name() == key) else {
                        continue;
                    };
                    if ui == ti {
                        continue;
                    }
                    let Some(target) = list.get(ui) else { continue };
                    match resolve_value(target, value) {
                        Some(m) => {
                            if let Some(slot) =
                                links.get_mut(ti).and_then(|l| l.get_mut(id.index()))
                            {
                                slot.push((ui, m));
                            }
                            if let Some(slot) = links.get_mut(ui).and_then(|l| l.get_mut(m.index()))
                            {
                                slot.push((ti, id));
                            }
                        }
                        None => errors.push(TaxonomyError::BadMapping {
                            taxonomy: t.name().to_string(),
                            name: node.name.clone(),
                            other: key.clone(),
                            value: value.to_string(),
                            file: node.file.to_string(),
                            span: node.span,
                        }),
                    }
                }
            }
        }
        for per_tax in &mut links {
            for slot in per_tax {
                slot.sort();
                slot.dedup();
            }
        }
        (Links { links }, errors)
    }

    /// The nodes `id` of taxonomy `tax` corresponds to.
    pub(super) fn of(&self, tax: usize, id: NodeId) -> &[(usize, NodeId)] {
        self.links
            .get(tax)
            .and_then(|l| l.get(id.index()))
            .map(Vec::as_slice)
            .unwrap_or(&[])
    }
}
