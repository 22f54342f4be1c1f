//! `prehensile taxonomy [NAME] [--format text|dot|json] [--highlight NODE] [--kb DIR]`: a
//! taxonomy as an indented tree, Graphviz DOT or JSON. NAME is a taxonomy (`cutkosky`, the
//! default, or `feix`) or a node to show the subtree under it (`cutkosky.precision`). A node's
//! mapping to the other taxonomy is one of its attributes (`cutkosky: cutkosky.tripod`).

use std::path::PathBuf;

use clap::Args;

use super::Outcome;
use crate::taxonomy::{Format, RenderOptions};

#[derive(Args, Debug)]
pub struct TaxonomyArgs {
    /// A taxonomy name (`cutkosky`, `feix`), or TAXONOMY.NODE for a subtree (default: cutkosky)
    pub name: Option<String>,
    /// Output format
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Mark this node and its path from the root (`tripod`, `cutkosky.tripod`, `cutkosky#14`)
    #[arg(long, value_name = "NODE")]
    pub highlight: Option<String>,
    /// Load the knowledge base from this folder instead of the shipped one
    #[arg(long, value_name = "DIR")]
    pub kb: Option<PathBuf>,
}

pub fn run(args: TaxonomyArgs) -> Outcome {
    let kb = match super::choose::load_kb(args.kb.as_deref(), "taxonomy") {
        Ok(kb) => kb,
        Err(o) => return o,
    };
    let taxes = kb.taxonomies();
    let known = || taxes.names().join(", ");
    let (tax, root) = match &args.name {
        None => match taxes.primary() {
            Some(t) => (t, None),
            None => return super::input_error("taxonomy", "the knowledge base has no taxonomy"),
        },
        Some(name) => match taxes.get(name) {
            Some(t) => (t, None),
            None => match taxes.resolve(name) {
                Some((t, n)) => (t, Some(n)),
                None => {
                    return super::input_error(
                        "taxonomy",
                        format!("no taxonomy or node `{name}` (taxonomies: {})", known()),
                    );
                }
            },
        },
    };
    let highlight = match &args.highlight {
        None => None,
        Some(h) => match tax.lookup(h) {
            Some(n) => Some(n),
            None => {
                return super::input_error(
                    "taxonomy",
                    format!("taxonomy `{}` has no node `{h}`", tax.name()),
                );
            }
        },
    };
    if let (Some(r), Some(h)) = (root, highlight)
        && !tax.is_ancestor_or_self(r, h)
    {
        return super::input_error(
            "taxonomy",
            format!(
                "`{}` is not in the subtree shown (`{}`), so there is nothing to highlight",
                args.highlight.as_deref().unwrap_or_default(),
                args.name.as_deref().unwrap_or_default()
            ),
        );
    }
    print!(
        "{}",
        tax.render(args.format, &RenderOptions { root, highlight })
    );
    Outcome::Success
}
