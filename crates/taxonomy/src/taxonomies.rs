//! The taxonomies of one knowledge base together, with the correspondences between their
//! nodes, which decide what evidence counts for a grasp and which listings make it formable.

use super::mapping::Links;
use super::{NodeId, Taxonomy, TaxonomyBlock, TaxonomyError};

/// Every taxonomy of a knowledge base, by name, with the correspondences between their nodes
/// (`mapping.rs`).
#[derive(Clone, Debug, Default)]
pub struct Taxonomies {
    list: Vec<Taxonomy>,
    links: Links,
}

impl Taxonomies {
    /// Builds every taxonomy from its blocks, grouping blocks by name in order of first
    /// appearance.
    pub fn build(blocks: &[TaxonomyBlock<'_>]) -> Result<Taxonomies, Vec<TaxonomyError>> {
        let mut names: Vec<&str> = Vec::new();
        for b in blocks {
            if !names.contains(&b.decl.name.name.as_str()) {
                names.push(&b.decl.name.name);
            }
        }
        let mut list = Vec::new();
        let mut errors = Vec::new();
        for name in names {
            let mine: Vec<TaxonomyBlock<'_>> = blocks
                .iter()
                .filter(|b| b.decl.name.name == name)
                .copied()
                .collect();
            match Taxonomy::build(&mine) {
                Ok(t) => list.push(t),
                Err(e) => errors.extend(e),
            }
        }
        let (links, bad) = Links::build(&list);
        errors.extend(bad);
        if errors.is_empty() {
            Ok(Taxonomies { list, links })
        } else {
            Err(errors)
        }
    }

    /// Wraps already-built taxonomies; mapping attributes that name no node are left out.
    pub fn from_list(list: Vec<Taxonomy>) -> Taxonomies {
        let (links, _) = Links::build(&list);
        Taxonomies { list, links }
    }

    /// The nodes of other taxonomies that node `id` of taxonomy `tax` corresponds to (its own
    /// mapping attributes and those of other taxonomies naming it), in taxonomy then node
    /// order.
    pub fn counterparts(&self, tax: &str, id: NodeId) -> Vec<(&Taxonomy, NodeId)> {
        let Some(ti) = self.index_of(tax) else {
            return Vec::new();
        };
        self.links
            .of(ti, id)
            .iter()
            .filter_map(|(ui, m)| self.list.get(*ui).map(|u| (u, *m)))
            .collect()
    }

    /// The nodes whose evidence counts for node `id` of taxonomy `tax`: the node and its
    /// ancestors, and for each of these its counterparts and their ancestors in the other
    /// taxonomies. Pairs of (taxonomy index, node), each once, sorted.
    pub fn evidence_sources(&self, tax: &str, id: NodeId) -> Vec<(usize, NodeId)> {
        let (Some(ti), Some(t)) = (self.index_of(tax), self.get(tax)) else {
            return Vec::new();
        };
        let mut out: Vec<(usize, NodeId)> = Vec::new();
        for a in t.path_to_root(id) {
            out.push((ti, a));
            self.push_counterparts(ti, a, &mut out);
        }
        out.sort();
        out.dedup();
        out
    }

    /// The nodes whose listing in a hand's `realises` or `approximates` makes node `id` of
    /// taxonomy `tax` formable: the node and its ancestors, and the counterparts of the node
    /// itself (not of its ancestors: a hand that forms every Cutkosky power grasp need not form
    /// the Feix power grasps Cutkosky lacks) with their ancestors.
    pub fn realisation_sources(&self, tax: &str, id: NodeId) -> Vec<(usize, NodeId)> {
        let (Some(ti), Some(t)) = (self.index_of(tax), self.get(tax)) else {
            return Vec::new();
        };
        let mut out: Vec<(usize, NodeId)> =
            t.path_to_root(id).into_iter().map(|a| (ti, a)).collect();
        self.push_counterparts(ti, id, &mut out);
        out.sort();
        out.dedup();
        out
    }

    /// Appends the counterparts of node `id` of the taxonomy at `ti`, each with its ancestors.
    fn push_counterparts(&self, ti: usize, id: NodeId, out: &mut Vec<(usize, NodeId)>) {
        for (ui, m) in self.links.of(ti, id) {
            if let Some(u) = self.list.get(*ui) {
                out.extend(u.path_to_root(*m).into_iter().map(|p| (*ui, p)));
            }
        }
    }

    /// The taxonomy with this name.
    pub fn get(&self, name: &str) -> Option<&Taxonomy> {
        self.list.iter().find(|t| t.name == name)
    }

    /// The position of a taxonomy (stable for one knowledge base).
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.list.iter().position(|t| t.name == name)
    }

    /// The taxonomy at `index`.
    pub fn at(&self, index: usize) -> Option<&Taxonomy> {
        self.list.get(index)
    }

    /// All taxonomies in order of first declaration.
    pub fn iter(&self) -> impl Iterator<Item = &Taxonomy> {
        self.list.iter()
    }

    /// Their names.
    pub fn names(&self) -> Vec<&str> {
        self.list.iter().map(|t| t.name()).collect()
    }

    /// How many taxonomies there are.
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// True when the knowledge base declares no taxonomy.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// The taxonomy used when none is named: `cutkosky` if present, else the first declared.
    pub fn primary(&self) -> Option<&Taxonomy> {
        self.get("cutkosky").or_else(|| self.list.first())
    }

    /// Resolves `cutkosky.tripod` or `cutkosky#14` to a taxonomy and node.
    pub fn resolve(&self, text: &str) -> Option<(&Taxonomy, NodeId)> {
        let text = text.trim();
        let split = text.find(['.', '#'])?;
        let (tax, _) = text.split_at(split);
        let t = self.get(tax)?;
        t.lookup(text).map(|n| (t, n))
    }
}
