//! The taxonomy tree on petgraph: built from `taxonomy` blocks; queries (path to root,
//! ancestors, descendants, leaves, lowest common ancestor, lookup by name or number); text, DOT and
//! JSON renderings.
//!
//! One taxonomy may be spread over several blocks (and files): a second block with the same name
//! attaches its top-level nodes with `node x under cutkosky.parent { ... }`. [`Taxonomy::build`]
//! takes every block of one taxonomy, in declaration order, and reports duplicate names or
//! numbers, unknown parents and attachment cycles with the file and span of the offending node.

#![warn(missing_docs)]

mod attr;
mod mapping;
mod render;
mod taxonomies;

use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;

use petgraph::Direction;
use petgraph::graph::{DiGraph, NodeIndex};
use petgraph::visit::{Dfs, EdgeRef};
use serde::Serialize;

use dsl::ast::{NodeDecl, NodeKeyword, Span, TaxonomyDecl};

pub use attr::AttrValue;
pub use mapping::resolve_value as resolve_mapping;
pub use render::{Format, RenderOptions};
pub use taxonomies::Taxonomies;

/// A node of one taxonomy. Cheap to copy; valid only for the taxonomy that produced it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(NodeIndex<u32>);

impl NodeId {
    /// The node's index, dense in `0..taxonomy.len()`.
    pub fn index(self) -> usize {
        self.0.index()
    }
}

/// One node: an internal node (`node`) or a grasp type (`grasp`).
#[derive(Clone, Debug, Serialize)]
pub struct TaxNode {
    /// The identifier, unique within the taxonomy: `large_diameter`.
    pub name: String,
    /// The display label: `Large Diameter`.
    pub label: Option<String>,
    /// Cutkosky's number: `#1`.
    pub number: Option<u32>,
    /// Declared with `grasp` (a grasp type) rather than `node`.
    pub is_grasp: bool,
    /// Attributes in source order (`side: power`, `thumb: abducted`).
    pub attributes: Vec<(String, AttrValue)>,
    /// The file that declared the node (relative path as loaded).
    pub file: Arc<str>,
    /// The node's declaration in that file.
    pub span: Span,
    #[serde(skip)]
    parent: Option<NodeIndex<u32>>,
    #[serde(skip)]
    children: Vec<NodeIndex<u32>>,
    /// Position in declaration order (blocks in the order given, nodes in pre-order).
    #[serde(skip)]
    order: u32,
    #[serde(skip)]
    depth: u32,
}

impl TaxNode {
    /// The label if there is one, else the identifier.
    pub fn display_name(&self) -> &str {
        self.label.as_deref().unwrap_or(&self.name)
    }
}

/// One block of a taxonomy to build from, with the file it came from.
#[derive(Clone, Copy, Debug)]
pub struct TaxonomyBlock<'a> {
    /// The file's path as loaded, for errors and node sites.
    pub file: &'a str,
    /// The parsed `taxonomy` block.
    pub decl: &'a TaxonomyDecl,
}

/// A fault in the taxonomy's structure, located at the offending node.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TaxonomyError {
    /// Two nodes of one taxonomy share an identifier.
    #[error("node `{name}` is declared twice in taxonomy `{taxonomy}`")]
    DuplicateName {
        /// The taxonomy.
        taxonomy: String,
        /// The identifier declared twice.
        name: String,
        /// The file of the second declaration.
        file: String,
        /// The second declaration's name.
        span: Span,
        /// Where the first declaration is.
        first_file: String,
        /// The first declaration's name.
        first_span: Span,
    },
    /// Two nodes of one taxonomy share a number (`#3`).
    #[error("number #{number} is used twice in taxonomy `{taxonomy}` (`{first}` and `{second}`)")]
    DuplicateNumber {
        /// The taxonomy.
        taxonomy: String,
        /// The number used twice.
        number: u32,
        /// The node that had the number first.
        first: String,
        /// The node that repeats it.
        second: String,
        /// The file of the second node.
        file: String,
        /// The second node's number.
        span: Span,
    },
    /// `under` names a node the taxonomy does not have.
    #[error("node `{name}` attaches under `{parent}`, which taxonomy `{taxonomy}` does not have")]
    UnknownParent {
        /// The taxonomy.
        taxonomy: String,
        /// The node being attached.
        name: String,
        /// The parent as written.
        parent: String,
        /// The file of the `under`.
        file: String,
        /// The parent's name in the `under`.
        span: Span,
    },
    /// `under` would make a node its own ancestor.
    #[error(
        "node `{name}` attaches under `{parent}`, which is `{name}` itself or one of its descendants"
    )]
    Cycle {
        /// The node being attached.
        name: String,
        /// The parent as written.
        parent: String,
        /// The file of the `under`.
        file: String,
        /// The parent's name in the `under`.
        span: Span,
    },
    /// `under` names a node of another taxonomy.
    #[error("`under` names taxonomy `{given}`, but the block is taxonomy `{taxonomy}`")]
    WrongTaxonomy {
        /// The block's taxonomy.
        taxonomy: String,
        /// The taxonomy the `under` names.
        given: String,
        /// The file of the `under`.
        file: String,
        /// The parent's name in the `under`.
        span: Span,
    },
    /// The taxonomy's blocks declare no node.
    #[error("taxonomy `{taxonomy}` has no nodes")]
    Empty {
        /// The taxonomy.
        taxonomy: String,
    },
    /// A mapping attribute (`feix: 3`) names no node of the other taxonomy.
    #[error(
        "node `{name}` of taxonomy `{taxonomy}` maps to `{value}`, which is no node of taxonomy `{other}`"
    )]
    BadMapping {
        /// The taxonomy of the node holding the attribute.
        taxonomy: String,
        /// The node holding the attribute.
        name: String,
        /// The taxonomy the attribute's key names.
        other: String,
        /// The attribute's value as written.
        value: String,
        /// The file of the node.
        file: String,
        /// The node's declaration.
        span: Span,
    },
}

impl TaxonomyError {
    /// The file and span to point a diagnostic at, if the error has one.
    pub fn location(&self) -> Option<(&str, Span)> {
        match self {
            TaxonomyError::DuplicateName { file, span, .. }
            | TaxonomyError::DuplicateNumber { file, span, .. }
            | TaxonomyError::UnknownParent { file, span, .. }
            | TaxonomyError::Cycle { file, span, .. }
            | TaxonomyError::WrongTaxonomy { file, span, .. }
            | TaxonomyError::BadMapping { file, span, .. } => Some((file, *span)),
            TaxonomyError::Empty { .. } => None,
        }
    }
}

/// A taxonomy: a forest (usually one tree) of named nodes.
#[derive(Clone, Debug)]
pub struct Taxonomy {
    name: String,
    doc: Option<String>,
    graph: DiGraph<TaxNode, (), u32>,
    roots: Vec<NodeIndex<u32>>,
    by_name: HashMap<String, NodeIndex<u32>>,
    by_number: BTreeMap<u32, NodeIndex<u32>>,
    /// Every node in declaration order.
    order: Vec<NodeIndex<u32>>,
}

impl Taxonomy {
    /// Builds one taxonomy from all its blocks, in declaration order. Every block must carry the
    /// same name. All faults are reported, not just the first.
    pub fn build(blocks: &[TaxonomyBlock<'_>]) -> Result<Taxonomy, Vec<TaxonomyError>> {
        let name = blocks
            .first()
            .map(|b| b.decl.name.name.clone())
            .unwrap_or_default();
        let doc = blocks
            .iter()
            .find_map(|b| b.decl.doc.as_ref().map(|d| d.value.clone()));
        let mut b = Builder {
            tax: Taxonomy {
                name: name.clone(),
                doc,
                graph: DiGraph::default(),
                roots: Vec::new(),
                by_name: HashMap::new(),
                by_number: BTreeMap::new(),
                order: Vec::new(),
            },
            errors: Vec::new(),
            pending: Vec::new(),
        };
        for block in blocks {
            let file: Arc<str> = Arc::from(block.file);
            for node in &block.decl.nodes {
                let idx = b.add(node, None, &file);
                if let Some(under) = &node.under {
                    b.pending.push((idx, under.clone(), file.clone()));
                } else if let Some(idx) = idx {
                    b.tax.roots.push(idx);
                }
            }
        }
        b.attach_pending();
        let Builder {
            mut tax,
            mut errors,
            ..
        } = b;
        if tax.graph.node_count() == 0 {
            errors.push(TaxonomyError::Empty { taxonomy: name });
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        tax.finish();
        Ok(tax)
    }

    /// The taxonomy's name: `cutkosky`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The documentation string of the first block that has one.
    pub fn doc(&self) -> Option<&str> {
        self.doc.as_deref()
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.graph.node_count()
    }

    /// True when the taxonomy has no nodes (never true for a built taxonomy).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The top-level nodes, in declaration order.
    pub fn roots(&self) -> Vec<NodeId> {
        self.roots.iter().copied().map(NodeId).collect()
    }

    /// The node's data.
    pub fn node(&self, id: NodeId) -> &TaxNode {
        &self.graph[id.0]
    }

    /// The node's identifier.
    pub fn name_of(&self, id: NodeId) -> &str {
        &self.graph[id.0].name
    }

    /// `cutkosky.large_diameter`
    pub fn qualified(&self, id: NodeId) -> String {
        format!("{}.{}", self.name, self.graph[id.0].name)
    }

    /// Looks a node up by identifier.
    pub fn by_name(&self, name: &str) -> Option<NodeId> {
        self.by_name.get(name).copied().map(NodeId)
    }

    /// Looks a grasp up by its number (`#3`).
    pub fn by_number(&self, number: u32) -> Option<NodeId> {
        self.by_number.get(&number).copied().map(NodeId)
    }

    /// Looks a node up as a person would write it: `large_diameter`, `cutkosky.large_diameter`,
    /// `cutkosky#1`, `#1` or `1`. A qualified form must carry this taxonomy's name.
    pub fn lookup(&self, text: &str) -> Option<NodeId> {
        let text = text.trim();
        if let Some((tax, rest)) = text.split_once('.') {
            return (tax == self.name && !rest.contains(['.', '#']))
                .then(|| self.by_name(rest))
                .flatten();
        }
        if let Some((tax, num)) = text.split_once('#') {
            if !tax.is_empty() && tax != self.name {
                return None;
            }
            return num.parse::<u32>().ok().and_then(|n| self.by_number(n));
        }
        if let Ok(n) = text.parse::<u32>() {
            return self.by_number(n);
        }
        self.by_name(text)
    }

    /// The parent, or `None` for a root.
    pub fn parent(&self, id: NodeId) -> Option<NodeId> {
        self.graph[id.0].parent.map(NodeId)
    }

    /// The children in declaration order.
    pub fn children(&self, id: NodeId) -> Vec<NodeId> {
        self.graph[id.0]
            .children
            .iter()
            .copied()
            .map(NodeId)
            .collect()
    }

    /// Distance from the root (a root has depth 0).
    pub fn depth(&self, id: NodeId) -> u32 {
        self.graph[id.0].depth
    }

    /// Position in declaration order; the last tie-break of the grasp choice.
    pub fn order(&self, id: NodeId) -> u32 {
        self.graph[id.0].order
    }

    /// True when the node has no children.
    pub fn is_leaf(&self, id: NodeId) -> bool {
        self.graph[id.0].children.is_empty()
    }

    /// The ancestors, nearest first (parent, grandparent, ..., root).
    pub fn ancestors(&self, id: NodeId) -> Vec<NodeId> {
        let mut out = Vec::new();
        let mut cur = self.graph[id.0].parent;
        while let Some(p) = cur {
            out.push(NodeId(p));
            cur = self.graph[p].parent;
        }
        out
    }

    /// The path from the root down to the node, both included.
    pub fn path_from_root(&self, id: NodeId) -> Vec<NodeId> {
        let mut path = self.ancestors(id);
        path.reverse();
        path.push(id);
        path
    }

    /// The path from the node up to its root, both included.
    pub fn path_to_root(&self, id: NodeId) -> Vec<NodeId> {
        let mut path = vec![id];
        path.extend(self.ancestors(id));
        path
    }

    /// True when `ancestor` is `node` or one of its ancestors.
    pub fn is_ancestor_or_self(&self, ancestor: NodeId, node: NodeId) -> bool {
        let mut cur = Some(node.0);
        while let Some(c) = cur {
            if c == ancestor.0 {
                return true;
            }
            cur = self.graph[c].parent;
        }
        false
    }

    /// Every node below `id` (not `id` itself), in declaration order.
    pub fn descendants(&self, id: NodeId) -> Vec<NodeId> {
        let mut out = Vec::new();
        let mut dfs = Dfs::new(&self.graph, id.0);
        while let Some(n) = dfs.next(&self.graph) {
            if n != id.0 {
                out.push(NodeId(n));
            }
        }
        out.sort_by_key(|n| self.graph[n.0].order);
        out
    }

    /// The leaves at or below `id`, in declaration order (a leaf is its own only leaf).
    pub fn leaves_under(&self, id: NodeId) -> Vec<NodeId> {
        if self.is_leaf(id) {
            return vec![id];
        }
        self.descendants(id)
            .into_iter()
            .filter(|n| self.is_leaf(*n))
            .collect()
    }

    /// Every leaf of the taxonomy, in declaration order.
    pub fn leaves(&self) -> Vec<NodeId> {
        self.order
            .iter()
            .copied()
            .map(NodeId)
            .filter(|n| self.is_leaf(*n))
            .collect()
    }

    /// The grasp types: nodes declared with `grasp`, in declaration order; if the taxonomy
    /// declares none, its leaves. These are the candidates of a grasp choice.
    pub fn grasps(&self) -> Vec<NodeId> {
        let grasps: Vec<NodeId> = self
            .order
            .iter()
            .copied()
            .map(NodeId)
            .filter(|n| self.graph[n.0].is_grasp)
            .collect();
        if grasps.is_empty() {
            self.leaves()
        } else {
            grasps
        }
    }

    /// Every node in declaration order.
    pub fn nodes(&self) -> Vec<NodeId> {
        self.order.iter().copied().map(NodeId).collect()
    }

    /// The lowest common ancestor (a node counts as its own ancestor); `None` when the two
    /// lie in different trees of a forest.
    pub fn lowest_common_ancestor(&self, a: NodeId, b: NodeId) -> Option<NodeId> {
        let path_a = self.path_to_root(a);
        let mut cur = Some(b);
        while let Some(c) = cur {
            if path_a.contains(&c) {
                return Some(c);
            }
            cur = self.parent(c);
        }
        None
    }

    /// The edges parent -> child, for graph consumers.
    pub fn edges(&self) -> Vec<(NodeId, NodeId)> {
        let mut out: Vec<(NodeId, NodeId)> = self
            .graph
            .edge_references()
            .map(|e| (NodeId(e.source()), NodeId(e.target())))
            .collect();
        out.sort_by_key(|(p, c)| (self.order(*p), self.order(*c)));
        out
    }

    /// Computes parents, ordered children and depths from the graph's edges.
    fn finish(&mut self) {
        let indices: Vec<NodeIndex<u32>> = self.graph.node_indices().collect();
        for n in &indices {
            let parent = self
                .graph
                .neighbors_directed(*n, Direction::Incoming)
                .next();
            let mut children: Vec<NodeIndex<u32>> = self
                .graph
                .neighbors_directed(*n, Direction::Outgoing)
                .collect();
            children.sort_by_key(|c| self.graph[*c].order);
            let node = &mut self.graph[*n];
            node.parent = parent;
            node.children = children;
        }
        for n in &indices {
            let mut depth = 0;
            let mut cur = self.graph[*n].parent;
            while let Some(p) = cur {
                depth += 1;
                cur = self.graph[p].parent;
            }
            self.graph[*n].depth = depth;
        }
        self.order.sort_by_key(|n| self.graph[*n].order);
        self.roots.sort_by_key(|n| self.graph[*n].order);
    }
}

struct Builder {
    tax: Taxonomy,
    errors: Vec<TaxonomyError>,
    /// Top-level nodes that attach under a parent declared elsewhere.
    pending: Vec<(Option<NodeIndex<u32>>, dsl::ast::Path, Arc<str>)>,
}

impl Builder {
    /// Adds `decl` and its subtree in pre-order (iteratively: a deep file cannot overflow the
    /// stack); returns its index unless it was a duplicate.
    fn add(
        &mut self,
        decl: &NodeDecl,
        parent: Option<NodeIndex<u32>>,
        file: &Arc<str>,
    ) -> Option<NodeIndex<u32>> {
        let top = self.add_one(decl, parent, file);
        let mut stack: Vec<(&NodeDecl, Option<NodeIndex<u32>>)> = Vec::new();
        if let Some(t) = top {
            stack.extend(decl.children.iter().rev().map(|c| (c, Some(t))));
        }
        while let Some((d, p)) = stack.pop() {
            if let Some(i) = self.add_one(d, p, file) {
                stack.extend(d.children.iter().rev().map(|c| (c, Some(i))));
            }
        }
        top
    }

    /// Adds one node (not its children).
    fn add_one(
        &mut self,
        decl: &NodeDecl,
        parent: Option<NodeIndex<u32>>,
        file: &Arc<str>,
    ) -> Option<NodeIndex<u32>> {
        let name = decl.name.name.clone();
        if let Some(first) = self.tax.by_name.get(&name) {
            let first = &self.tax.graph[*first];
            self.errors.push(TaxonomyError::DuplicateName {
                taxonomy: self.tax.name.clone(),
                name,
                file: file.to_string(),
                span: decl.name.span,
                first_file: first.file.to_string(),
                first_span: first.span,
            });
            return None;
        }
        let order = u32::try_from(self.tax.order.len()).unwrap_or(u32::MAX);
        let node = TaxNode {
            name: name.clone(),
            label: decl.label.as_ref().map(|l| l.value.clone()),
            number: decl.number.map(|(n, _)| n),
            is_grasp: decl.keyword == NodeKeyword::Grasp,
            attributes: decl
                .props
                .iter()
                .map(|p| (p.key.name.clone(), AttrValue::from_expr(&p.value)))
                .collect(),
            file: file.clone(),
            span: decl.span,
            parent: None,
            children: Vec::new(),
            order,
            depth: 0,
        };
        let idx = self.tax.graph.add_node(node);
        self.tax.order.push(idx);
        self.tax.by_name.insert(name.clone(), idx);
        if let Some((number, span)) = decl.number {
            if let Some(first) = self.tax.by_number.get(&number) {
                self.errors.push(TaxonomyError::DuplicateNumber {
                    taxonomy: self.tax.name.clone(),
                    number,
                    first: self.tax.graph[*first].name.clone(),
                    second: name.clone(),
                    file: file.to_string(),
                    span,
                });
            } else {
                self.tax.by_number.insert(number, idx);
            }
        }
        if let Some(p) = parent {
            self.tax.graph.add_edge(p, idx, ());
        }
        Some(idx)
    }

    /// Attaches `under` nodes once every block is read, so a block may extend one declared later.
    fn attach_pending(&mut self) {
        let pending = std::mem::take(&mut self.pending);
        for (idx, under, file) in pending {
            let Some(idx) = idx else { continue };
            let child_name = self.tax.graph[idx].name.clone();
            let segs: Vec<&str> = under.segments.iter().map(|s| s.name.as_str()).collect();
            let parent_name = match segs.as_slice() {
                [tax, node] if *tax == self.tax.name => Some(*node),
                [tax, _] => {
                    self.errors.push(TaxonomyError::WrongTaxonomy {
                        taxonomy: self.tax.name.clone(),
                        given: (*tax).to_string(),
                        file: file.to_string(),
                        span: under.span,
                    });
                    continue;
                }
                [node] => Some(*node),
                _ => None,
            };
            let Some(parent) = parent_name.and_then(|n| self.tax.by_name.get(n).copied()) else {
                self.errors.push(TaxonomyError::UnknownParent {
                    taxonomy: self.tax.name.clone(),
                    name: child_name,
                    parent: under.dotted(),
                    file: file.to_string(),
                    span: under.span,
                });
                continue;
            };
            // A cycle would appear if the parent lies in the child's own subtree (including
            // subtrees attached earlier).
            if self.reaches(idx, parent) {
                self.errors.push(TaxonomyError::Cycle {
                    name: child_name,
                    parent: under.dotted(),
                    file: file.to_string(),
                    span: under.span,
                });
                continue;
            }
            self.tax.graph.add_edge(parent, idx, ());
        }
    }

    fn reaches(&self, from: NodeIndex<u32>, to: NodeIndex<u32>) -> bool {
        let mut dfs = Dfs::new(&self.tax.graph, from);
        while let Some(n) = dfs.next(&self.tax.graph) {
            if n == to {
                return true;
            }
        }
        false
    }
}

#[cfg(test)]
mod tests;
