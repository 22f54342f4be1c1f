//! The taxonomy as a tidy layered tree, root at the top and the grasps in one row at the
//! bottom, left to right from power to precision as Cutkosky drew it. The chosen path is drawn
//! in blue; excluded branches are grey and dashed, with the excluding rule in the tooltip;
//! grasps the hand cannot form are grey. Each grasp shows its number, label, belief (as a
//! number and a bar) and rank.

use super::super::format::num;
use super::super::model::{NodeState, Tree, TreeNode};
use super::{Svg, text_width, wrap};

const COLUMN: f64 = 70.0;
const LEVEL: f64 = 50.0;
const MARGIN: f64 = 22.0;
const TOP: f64 = 16.0;
const BOX_H: f64 = 22.0;
const LEAF_W: f64 = 64.0;
const LABEL_SIZE: f64 = 10.5;

const BLUE: &str = "#1f5fbf";
const BLUE_PALE: &str = "#dce8fb";
const INK: &str = "#333333";
const GREY: &str = "#a0a0a0";
const GREY_PALE: &str = "#f0f0f0";
const RED: &str = "#b03030";
const GREEN: &str = "#2e8b57";

struct Layout {
    x: Vec<f64>,
    y: Vec<f64>,
    leaf_row: f64,
    width: f64,
}

fn is_leaf(n: &TreeNode) -> bool {
    n.is_grasp || n.children.is_empty()
}

fn layout(t: &Tree) -> Layout {
    let n = t.nodes.len();
    let mut x = vec![0.0; n];
    let mut y = vec![0.0; n];
    let max_internal = t
        .nodes
        .iter()
        .filter(|n| !is_leaf(n))
        .map(|n| n.depth)
        .max()
        .unwrap_or(0);
    let leaf_row = TOP + f64::from(max_internal + 1) * LEVEL + 10.0;
    // Leaves in pre-order (the declaration order) take one column each.
    let mut col = 0.0;
    for (i, node) in t.nodes.iter().enumerate() {
        if is_leaf(node) {
            x[i] = MARGIN + COLUMN * (col + 0.5);
            y[i] = leaf_row;
            col += 1.0;
        } else {
            y[i] = TOP + f64::from(node.depth) * LEVEL;
        }
    }
    // Internal nodes centre over their children, deepest first (children come after parents).
    for i in (0..n).rev() {
        let Some(node) = t.nodes.get(i) else { continue };
        if is_leaf(node) {
            continue;
        }
        let xs: Vec<f64> = node
            .children
            .iter()
            .filter_map(|c| x.get(*c).copied())
            .collect();
        if let (Some(lo), Some(hi)) = (
            xs.iter().copied().reduce(f64::min),
            xs.iter().copied().reduce(f64::max),
        ) {
            x[i] = 0.5 * (lo + hi);
        }
    }
    Layout {
        x,
        y,
        leaf_row,
        width: 2.0 * MARGIN + COLUMN * col.max(1.0),
    }
}

fn colours(state: NodeState) -> (&'static str, &'static str, &'static str) {
    // (stroke, fill, text)
    match state {
        NodeState::Chosen => (BLUE, BLUE, "#ffffff"),
        NodeState::OnPath => (BLUE, BLUE_PALE, INK),
        NodeState::Excluded | NodeState::NotRealisable => (GREY, GREY_PALE, "#8a8a8a"),
        NodeState::Open => (INK, "#ffffff", INK),
    }
}

fn tooltip(n: &TreeNode) -> String {
    let mut s = match n.number {
        Some(k) => format!("{} (#{k}), {}", n.label, n.name),
        None => format!("{}, {}", n.label, n.name),
    };
    s.push_str(&format!(
        ": belief {} (for {}, against {})",
        num(n.belief),
        num(n.positive),
        num(n.negative)
    ));
    if let Some(r) = n.rank {
        s.push_str(&format!("; rank {r}"));
    }
    if let Some(r) = &n.realisation {
        s.push_str(&format!("; {r}"));
    }
    match n.state {
        NodeState::Chosen => s.push_str("; chosen"),
        NodeState::OnPath => s.push_str("; on the chosen path"),
        _ => {}
    }
    if !n.evidence.is_empty() {
        s.push_str(&format!("; evidence here: {}", n.evidence.join(", ")));
    }
    if let Some(x) = &n.excluded_by {
        s.push_str(&format!("; {x}"));
    }
    s
}

fn edge(svg: &mut Svg, parent: (f64, f64), child: (f64, f64), state: NodeState) {
    let (stroke, width, dash) = match state {
        NodeState::Chosen | NodeState::OnPath => (BLUE, 2.5, ""),
        NodeState::Excluded => (GREY, 1.0, " stroke-dasharray=\"4 3\""),
        NodeState::NotRealisable => (GREY, 1.0, ""),
        NodeState::Open => ("#777777", 1.0, ""),
    };
    let y_mid = parent.1 + 0.5 * BOX_H + 12.0;
    svg.polyline(
        &[
            (parent.0, parent.1 + 0.5 * BOX_H),
            (parent.0, y_mid),
            (child.0, y_mid),
            (child.0, child.1 - 0.5 * BOX_H),
        ],
        &format!(
            "stroke=\"{stroke}\" stroke-width=\"{}\"{dash}",
            super::super::format::px(width)
        ),
    );
}

/// A node's box, `width` wide and centred on (x, y), with corners of radius `rx`: drawn bold in
/// the state `bold`, dashed when the rules excluded the node.
fn node_box(svg: &mut Svg, n: &TreeNode, x: f64, width: f64, y: f64, rx: u32, bold: NodeState) {
    let (stroke, fill, _) = colours(n.state);
    svg.rect(
        x - 0.5 * width,
        y - 0.5 * BOX_H,
        width,
        BOX_H,
        &format!(
            "rx=\"{rx}\" fill=\"{fill}\" stroke=\"{stroke}\" stroke-width=\"{}\"{}",
            if n.state == bold { "2" } else { "1" },
            if n.state == NodeState::Excluded {
                " stroke-dasharray=\"4 3\""
            } else {
                ""
            }
        ),
    );
}

fn internal(svg: &mut Svg, n: &TreeNode, x: f64, y: f64) {
    let (_, _, text) = colours(n.state);
    let w = text_width(&n.label, 11.0) + 14.0;
    svg.group("", &tooltip(n));
    node_box(svg, n, x, w, y, 5, NodeState::OnPath);
    svg.text(
        x,
        y + 4.0,
        &format!("text-anchor=\"middle\" fill=\"{text}\""),
        &n.label,
    );
    svg.end_group();
}

fn leaf(svg: &mut Svg, n: &TreeNode, x: f64, y: f64) {
    let (_, _, text) = colours(n.state);
    svg.group("", &tooltip(n));
    let head = n
        .number
        .map_or_else(|| "-".to_string(), |k| format!("#{k}"));
    node_box(svg, n, x, LEAF_W, y, 11, NodeState::Chosen);
    svg.text(
        x,
        y + 4.0,
        &format!("text-anchor=\"middle\" font-weight=\"bold\" fill=\"{text}\""),
        &head,
    );
    let label_fill = match n.state {
        NodeState::Excluded | NodeState::NotRealisable => "#8a8a8a",
        NodeState::Chosen => BLUE,
        _ => INK,
    };
    let mut ly = y + 0.5 * BOX_H + 13.0;
    for line in wrap(&n.label, COLUMN - 6.0, LABEL_SIZE).iter().take(3) {
        svg.text(
            x,
            ly,
            &format!(
                "text-anchor=\"middle\" font-size=\"{LABEL_SIZE}\" fill=\"{label_fill}\"{}",
                if n.state == NodeState::Chosen {
                    " font-weight=\"bold\""
                } else {
                    ""
                }
            ),
            line,
        );
        ly += 12.0;
    }
    // The belief: a bar from the middle (right for belief, left against) and the number.
    let by = y + 0.5 * BOX_H + 50.0;
    let half = 0.5 * (COLUMN - 14.0);
    svg.line(
        x - half,
        by,
        x + half,
        by,
        "stroke=\"#d0d0d0\" stroke-width=\"5\"",
    );
    let b = n.belief.clamp(-1.0, 1.0);
    if b.abs() > 1e-9 {
        let colour = if b > 0.0 { GREEN } else { RED };
        svg.line(
            x,
            by,
            x + b * half,
            by,
            &format!("stroke=\"{colour}\" stroke-width=\"5\""),
        );
    }
    svg.line(
        x,
        by - 4.0,
        x,
        by + 4.0,
        "stroke=\"#666666\" stroke-width=\"1\"",
    );
    let status = match n.state {
        NodeState::Excluded => "excluded".to_string(),
        NodeState::NotRealisable => "cannot form".to_string(),
        _ => n.rank.map(|r| format!("rank {r}")).unwrap_or_default(),
    };
    svg.text(
        x,
        by + 15.0,
        &format!("text-anchor=\"middle\" font-weight=\"bold\" fill=\"{label_fill}\""),
        &num(n.belief),
    );
    svg.text(
        x,
        by + 27.0,
        &format!("text-anchor=\"middle\" font-size=\"{LABEL_SIZE}\" fill=\"{label_fill}\""),
        &status,
    );
    svg.end_group();
}

fn legend(svg: &mut Svg, y: f64) {
    let items: [(&str, &str, &str, &str); 5] = [
        (BLUE, BLUE, "", "chosen grasp"),
        (BLUE, BLUE_PALE, "", "on the chosen path"),
        (INK, "#ffffff", "", "in the running"),
        (
            GREY,
            GREY_PALE,
            " stroke-dasharray=\"4 3\"",
            "excluded (hover: the rule)",
        ),
        (GREY, GREY_PALE, "", "the hand cannot form it"),
    ];
    let mut x = MARGIN;
    for (stroke, fill, dash, label) in items {
        svg.rect(
            x,
            y - 9.0,
            18.0,
            12.0,
            &format!("rx=\"3\" fill=\"{fill}\" stroke=\"{stroke}\"{dash}"),
        );
        svg.text(x + 24.0, y + 1.0, &format!("fill=\"{INK}\""), label);
        x += 30.0 + text_width(label, 11.0) + 18.0;
    }
    svg.line(
        x,
        y - 3.0,
        x + 22.0,
        y - 3.0,
        &format!("stroke=\"{GREEN}\" stroke-width=\"5\""),
    );
    svg.text(
        x + 28.0,
        y + 1.0,
        &format!("fill=\"{INK}\""),
        "belief (right: for, left: against; hover a node for its evidence)",
    );
}

/// The taxonomy diagram.
pub fn render(t: &Tree, id: &str) -> String {
    let l = layout(t);
    let height = l.leaf_row + 0.5 * BOX_H + 112.0;
    let chosen = t
        .chosen
        .and_then(|c| t.nodes.get(c))
        .map(|n| format!("; the chosen grasp, {}, and its path in blue", n.label))
        .unwrap_or_default();
    let mut svg = Svg::new(
        l.width.max(760.0),
        height,
        id,
        &format!("The {} taxonomy", t.name),
        &format!(
            "Layered tree of the {} grasp taxonomy, power grasps on the left, precision on the right, with each grasp's belief{chosen}.",
            t.name
        ),
    );
    svg.rect(0.0, 0.0, l.width.max(760.0), height, "fill=\"#ffffff\"");
    for (i, n) in t.nodes.iter().enumerate() {
        if let Some(p) = n.parent
            && let (Some(px), Some(py), Some(cx), Some(cy)) =
                (l.x.get(p), l.y.get(p), l.x.get(i), l.y.get(i))
        {
            edge(&mut svg, (*px, *py), (*cx, *cy), n.state);
        }
    }
    for (i, n) in t.nodes.iter().enumerate() {
        let (Some(x), Some(y)) = (l.x.get(i).copied(), l.y.get(i).copied()) else {
            continue;
        };
        if is_leaf(n) {
            leaf(&mut svg, n, x, y);
        } else {
            internal(&mut svg, n, x, y);
        }
    }
    legend(&mut svg, height - 14.0);
    svg.finish()
}
