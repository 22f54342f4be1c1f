//! The Markdown and HTML reports end to end: snapshots of the text and Markdown reports of a
//! mesh (the mug) and a primitive (the box beside a wall); the HTML and every SVG parsed as XML
//! with the structure each section promises; the diagrams' geometry against the plan (the box's
//! silhouettes, the friction cones' half-angle atan mu, the force-angle curve); the figure files
//! beside a Markdown report; no-grasp and excluded-branch reports;
//! escaping of hostile and of arbitrary text (a property); the same bytes every run; the size of
//! a 16k-triangle mesh's report.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use prehensile::engine::RunOptions;
use prehensile::kb::KnowledgeBase;
use prehensile::planner::{Plan, plan};
use prehensile::problem::{LoadOptions, load_file};
use prehensile::report::{self, Report};

fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_prehensile"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("prehensile-report-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The plan, the inference and the report of a problem file, through the library.
fn report_of(rel: &str) -> (Plan, Report) {
    let registry = prehensile::builtins::registry();
    let kb = KnowledgeBase::embedded(&registry).expect("the shipped knowledge base");
    let loaded = load_file(&repo(rel), &kb, &registry, &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{rel}: {}", e.render()));
    let inf = loaded
        .problem
        .infer(&kb, &RunOptions::default())
        .expect("inference");
    let p = plan(&loaded.problem, &inf).expect("plan");
    let r = report::build(Some(&p), &inf);
    (p, r)
}

fn parse(xml: &str) -> roxmltree::Document<'_> {
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    roxmltree::Document::parse_with_options(xml, opts).unwrap_or_else(|e| {
        let line = xml.lines().nth(e.pos().row as usize - 1).unwrap_or("");
        panic!("not well-formed XML: {e}\n{line}")
    })
}

const SVG: &str = "http://www.w3.org/2000/svg";
const XHTML: &str = "http://www.w3.org/1999/xhtml";

#[test]
fn text_and_markdown_snapshots() {
    for (name, file) in [
        ("mug", "examples/mug.grasp"),
        ("box_wall", "examples/box_wall.grasp"),
    ] {
        let text = run(&["plan", file]);
        assert_eq!(text.status.code(), Some(0), "{}", stderr(&text));
        insta::assert_snapshot!(format!("{name}_text"), stdout(&text));
        let md = run(&["plan", file, "--format", "md"]);
        assert_eq!(md.status.code(), Some(0), "{}", stderr(&md));
        insta::assert_snapshot!(format!("{name}_markdown"), stdout(&md));
    }
}

#[test]
fn html_is_one_well_formed_self_contained_page() {
    for file in ["examples/mug.grasp", "examples/box_wall.grasp"] {
        let o = run(&["plan", file, "--format", "html"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let html = stdout(&o);
        assert!(html.starts_with("<!DOCTYPE html>\n"));
        let doc = parse(&html);
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "html");
        assert_eq!(root.tag_name().namespace(), Some(XHTML));
        // Nothing to fetch: no script, no external reference, a policy that forbids loading.
        let mut ids = std::collections::BTreeSet::new();
        for n in doc.descendants().filter(|n| n.is_element()) {
            assert_ne!(n.tag_name().name(), "script", "{file}: a script");
            assert_ne!(n.tag_name().name(), "img", "{file}: an image");
            assert_ne!(n.tag_name().name(), "link", "{file}: a link element");
            for a in n.attributes() {
                if matches!(a.name(), "href" | "src") {
                    assert!(
                        a.value().starts_with('#'),
                        "{file}: {}={}",
                        a.name(),
                        a.value()
                    );
                }
                if a.name() == "id" {
                    assert!(
                        ids.insert(a.value().to_string()),
                        "{file}: id {} twice",
                        a.value()
                    );
                }
            }
            if let Some(style) = n.attribute("style") {
                assert!(!style.contains("url("), "{file}: {style}");
            }
        }
        assert!(
            doc.descendants().any(|n| n.tag_name().name() == "meta"
                && n.attribute("http-equiv") == Some("Content-Security-Policy")
                && n.attribute("content")
                    .is_some_and(|c| c.contains("default-src 'none'"))),
            "{file}: no content security policy"
        );
        // Every link of the navigation has its section.
        for a in doc.descendants().filter(|n| n.tag_name().name() == "a") {
            let target = a.attribute("href").unwrap_or("").trim_start_matches('#');
            assert!(ids.contains(target), "{file}: #{target} has no section");
        }
        for id in [
            "answer",
            "taxonomy",
            "evidence",
            "runner-up",
            "excluded",
            "grip",
            "force-angle",
            "margins",
            "phases",
            "rejected",
        ] {
            assert!(ids.contains(id), "{file}: no section {id}");
        }
        let svgs: Vec<_> = doc
            .descendants()
            .filter(|n| n.tag_name().name() == "svg")
            .collect();
        assert_eq!(svgs.len(), 3, "{file}: taxonomy, views, force angles");
        for s in &svgs {
            assert_eq!(s.tag_name().namespace(), Some(SVG));
            assert!(s.attribute("viewBox").is_some());
        }
    }
}

/// The SVG element with this id in a page.
fn svg_by_id<'a>(doc: &'a roxmltree::Document<'a>, id: &str) -> roxmltree::Node<'a, 'a> {
    doc.descendants()
        .find(|n| n.tag_name().name() == "svg" && n.attribute("id") == Some(id))
        .unwrap_or_else(|| panic!("no svg {id}"))
}

fn titles<'a>(n: roxmltree::Node<'a, 'a>) -> Vec<String> {
    n.descendants()
        .filter(|c| c.tag_name().name() == "title")
        .filter_map(|c| c.text().map(str::to_string))
        .collect()
}

#[test]
fn the_taxonomy_tree_marks_the_path_the_exclusions_and_the_beliefs() {
    // The ball: a tripod chosen, the hook excluded by rule.
    let (_, r) = report_of("examples/ball.grasp");
    let html = report::html::render(&r);
    let doc = parse(&html);
    let tx = svg_by_id(&doc, "tx");
    let tips = titles(tx);
    // One tooltip per node, plus the diagram's own title.
    assert_eq!(tips.len(), r.taxonomy.nodes.len() + 1);
    let chosen: Vec<&String> = tips
        .iter()
        .filter(|t| t.ends_with("; chosen") || t.contains("; chosen;"))
        .collect();
    assert_eq!(chosen.len(), 1, "{tips:#?}");
    assert!(chosen[0].contains("Tripod (#14)"), "{}", chosen[0]);
    let hook = tips
        .iter()
        .find(|t| t.starts_with("Hook, Platform, Push (#15)"))
        .expect("the hook's tooltip");
    assert!(
        hook.contains("excluded by rule hook_cannot_manipulate"),
        "{hook}"
    );
    assert!(hook.contains("nonprehensile.rules:"), "{hook}");
    let excluded = r
        .exclusions
        .iter()
        .find(|x| x.node == "cutkosky.hook_platform_push")
        .expect("listed");
    assert_eq!(excluded.firing.rule, "hook_cannot_manipulate");
    assert_eq!(excluded.grasps, ["Hook, Platform, Push (#15)"]);
    // The chosen path's nodes are drawn in the path colour, and only they.
    let on_path: Vec<&str> = r
        .taxonomy
        .nodes
        .iter()
        .filter(|n| {
            matches!(
                n.state,
                report::model::NodeState::OnPath | report::model::NodeState::Chosen
            )
        })
        .map(|n| n.name.as_str())
        .collect();
    assert_eq!(
        on_path,
        ["grasp", "precision", "precision_circular", "tripod"]
    );
    // The text stand-in says the same.
    let text = report::markdown::tree_text(&r.taxonomy);
    assert!(
        text.lines()
            .any(|l| l.starts_with("> ") && l.contains("tripod #14") && l.ends_with("chosen")),
        "{text}"
    );
    assert!(
        text.lines().any(|l| l.starts_with("x ")
            && l.contains("hook_platform_push")
            && l.contains("excluded by rule hook_cannot_manipulate")),
        "{text}"
    );
    let md = report::markdown::render(&r, &Default::default()).text;
    assert!(
        md.contains("## Excluded branches\n\n### Hook, Platform, Push (#15)"),
        "{md}"
    );
}

fn points(attr: &str) -> Vec<(f64, f64)> {
    attr.split_whitespace()
        .filter_map(|p| {
            let (x, y) = p.split_once(',')?;
            Some((x.parse().ok()?, y.parse().ok()?))
        })
        .collect()
}

#[test]
fn the_views_draw_the_plan_at_one_scale() {
    let (p, r) = report_of("examples/box_wall.grasp");
    let views = r
        .plan
        .as_ref()
        .and_then(|p| p.views.as_ref())
        .expect("views");
    assert_eq!(views.views.len(), 3);
    let side = |w: &[f64; 4]| (w[2] - w[0], w[3] - w[1]);
    let first = side(&views.views[0].window);
    for v in &views.views {
        let s = side(&v.window);
        assert!(
            (s.0 - first.0).abs() < 1e-12 && (s.1 - first.1).abs() < 1e-12,
            "one scale"
        );
        assert!((s.0 - s.1).abs() < 1e-12, "square windows");
    }
    // The 60 x 80 x 150 mm box: a rectangle in each view.
    let area = |ring: &[[f64; 2]]| {
        let n = ring.len();
        (0..n)
            .map(|i| {
                let (a, b) = (ring[i], ring[(i + 1) % n]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum::<f64>()
            .abs()
            * 0.5
    };
    for (v, want) in views
        .views
        .iter()
        .zip([0.06 * 0.08, 0.06 * 0.15, 0.08 * 0.15])
    {
        assert_eq!(v.object.len(), 1, "{}", v.name);
        assert!(
            (area(&v.object[0].1) - want).abs() < 1e-9,
            "{}: {}",
            v.name,
            area(&v.object[0].1)
        );
        assert_eq!(v.gripper.len(), 3, "two fingers and the palm");
        assert_eq!(v.obstacles.len(), 1, "the wall");
    }
    // The wall lies between the viewer and the box only in the side view (looking along -x).
    let in_front: Vec<bool> = views
        .views
        .iter()
        .map(|v| v.obstacles[0].in_front)
        .collect();
    assert_eq!(in_front, [false, false, true]);
    // Front view (x right, z up): the contacts at x = -/+30 mm, z = 75 mm; each cone's outline
    // spans atan(mu) either side of its normal (+x for a, -x for b), apex at the contact.
    let grip = p.grip.as_ref().expect("a grip");
    let front = &views.views[1];
    let phi = grip_mu(&p).atan();
    for cone in &front.cones {
        let c = grip
            .contacts
            .iter()
            .find(|c| c.finger == cone.finger)
            .expect("contact");
        assert!(
            (cone.contact[0] - c.point[0]).abs() < 1e-12
                && (cone.contact[1] - c.point[2]).abs() < 1e-12
        );
        let n = [c.normal[0], c.normal[2]];
        let widest = cone
            .outline
            .iter()
            .filter_map(|q| {
                let d = [q[0] - cone.contact[0], q[1] - cone.contact[1]];
                let len = d[0].hypot(d[1]);
                (len > 1e-9).then(|| ((d[0] * n[0] + d[1] * n[1]) / len).clamp(-1.0, 1.0).acos())
            })
            .fold(0.0, f64::max);
        assert!(
            (widest - phi).abs() < 1e-6,
            "cone half-angle {widest} against atan mu {phi}"
        );
    }
    // The approach +y is into the front view's page: drawn end-on, away from the viewer.
    assert_eq!(
        front.approach,
        Some(report::model::Arrow::EndOn {
            at: [grip.position[0], grip.position[2]],
            towards_viewer: false
        })
    );
    // The SVG draws what the model holds: the contacts as dots, one outline per box.
    let svg = report::svg::views::render(views, "pv", "the parcel");
    let doc = parse(&svg);
    let tips = titles(doc.root_element());
    assert_eq!(tips.iter().filter(|t| t.starts_with("contact ")).count(), 6);
    assert_eq!(
        tips.iter()
            .filter(|t| t.starts_with("friction cone"))
            .count(),
        6
    );
    assert_eq!(
        tips.iter()
            .filter(|t| *t == "finger a" || *t == "finger b" || *t == "palm")
            .count(),
        9
    );
    assert_eq!(
        tips.iter()
            .filter(|t| t.starts_with("obstacle wall"))
            .count(),
        3
    );
    assert_eq!(
        tips.iter().filter(|t| *t == "the support plane").count(),
        2,
        "front and side"
    );
}

fn grip_mu(p: &Plan) -> f64 {
    p.hand.friction
}

#[test]
fn the_force_angle_diagram_follows_the_curve() {
    let (p, r) = report_of("examples/box_wall.grasp");
    let fa = r
        .plan
        .as_ref()
        .and_then(|p| p.force_angle.as_ref())
        .expect("a curve");
    assert!((fa.phi - p.hand.friction.atan()).abs() < 1e-12);
    // Fearing: alpha_i(beta) = +-psi/2 + offset - beta.
    for s in &fa.samples {
        assert!((s.alpha1 - (fa.psi / 2.0 + fa.offset - s.beta)).abs() < 1e-9);
        assert!((s.alpha2 - (-fa.psi / 2.0 + fa.offset - s.beta)).abs() < 1e-9);
        assert_eq!(s.stick1, s.alpha1.abs() <= fa.phi + 1e-12);
    }
    let svg = report::svg::force_angle::render(fa, "fa");
    let doc = parse(&svg);
    let lines: Vec<Vec<(f64, f64)>> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "polyline")
        .map(|n| points(n.attribute("points").unwrap_or("")))
        .collect();
    assert_eq!(lines.len(), 2, "alpha1 and alpha2");
    for l in &lines {
        assert_eq!(l.len(), fa.samples.len());
        // alpha falls as beta grows: on screen, y grows with x, at a constant rate.
        let slopes: Vec<f64> = l
            .windows(2)
            .map(|w| (w[1].1 - w[0].1) / (w[1].0 - w[0].0))
            .collect();
        assert!(slopes.iter().all(|s| *s > 0.0), "{slopes:?}");
        assert!(
            slopes.iter().all(|s| (s - slopes[0]).abs() < 0.05),
            "{slopes:?}"
        );
    }
    let text: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
    assert!(text.contains(&"+phi = 38.66 deg"), "{text:?}");
    assert!(text.contains(&"both fingers stick"));
}

#[test]
fn markdown_writes_its_diagrams_beside_it() {
    let d = scratch("md");
    let out = d.join("parcel report.md");
    let o = run(&[
        "plan",
        "examples/box_wall.grasp",
        "--format",
        "md",
        "--output",
        out.to_str().unwrap_or(""),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "the report goes to the file");
    let md = std::fs::read_to_string(&out).expect("the report");
    for kind in ["taxonomy", "views", "force_angle"] {
        let name = format!("parcel report.{kind}.svg");
        assert!(md.contains(&format!("]({name})")), "{kind} not linked");
        let svg = std::fs::read_to_string(d.join(&name)).expect("the diagram");
        let doc = parse(&svg);
        assert_eq!(doc.root_element().tag_name().namespace(), Some(SVG));
    }
    // Without a file the figures are left out, the text stand-ins kept.
    let stdout_md = stdout(&run(&["plan", "examples/box_wall.grasp", "--format", "md"]));
    assert!(!stdout_md.contains(".svg)"));
    assert!(stdout_md.contains("```text\n* grasp"));
    // The same report, less the links and the blank line after each.
    let mut unlinked = Vec::new();
    let mut lines = md.lines();
    while let Some(l) = lines.next() {
        if l.starts_with("![") {
            lines.next();
        } else {
            unlinked.push(l);
        }
    }
    assert!(
        unlinked == stdout_md.lines().collect::<Vec<_>>(),
        "the report differs with and without the diagrams' links"
    );
}

#[test]
fn html_goes_to_the_output_file_and_no_grasp_still_reports() {
    let d = scratch("html");
    let out = d.join("corner.html");
    let o = run(&[
        "plan",
        "tests/data/planner/corner_mu05.grasp",
        "--format",
        "html",
        "--output",
        out.to_str().unwrap_or(""),
    ]);
    assert_eq!(o.status.code(), Some(1), "no grasp: {}", stderr(&o));
    let html = std::fs::read_to_string(&out).expect("written");
    let doc = parse(&html);
    let badge = doc
        .descendants()
        .find(|n| n.attribute("class").is_some_and(|c| c.starts_with("badge")))
        .and_then(|n| n.text())
        .unwrap_or("");
    assert_eq!(badge, "no grasp");
    assert!(html.contains("<code>friction_cone</code>"));
    assert!(
        !doc.descendants()
            .any(|n| n.attribute("id") == Some("force-angle")),
        "no grip, no curve"
    );
    // The object is still drawn, without a gripper.
    let (_, r) = report_of("tests/data/planner/corner_mu05.grasp");
    let views = r
        .plan
        .as_ref()
        .and_then(|p| p.views.as_ref())
        .expect("views");
    assert!(
        views
            .views
            .iter()
            .all(|v| v.gripper.is_empty() && v.cones.is_empty() && !v.object.is_empty())
    );
    assert!(r.answer.contains("but no grip was found"), "{}", r.answer);
    assert!(!html.contains("A third finger would hold it"), "{html}");
}

#[test]
fn a_third_finger_is_reported_where_two_cannot_hold() {
    let (p, r) = report_of("tests/data/planner/prism_mu05.grasp");
    let t = p
        .third_finger
        .as_ref()
        .expect("the prism gets third-finger advice");
    let words = r
        .plan
        .as_ref()
        .and_then(|x| x.rejections.third_finger.clone())
        .expect("in the report");
    assert!(words.starts_with("A third finger would hold it"), "{words}");
    assert!(words.contains("psi = 60 deg"), "{words}");
    assert!(
        words.contains(&format!("{} of {} points", t.feasible, t.candidates)),
        "{words}"
    );
    for (format, ext) in [("md", "md"), ("html", "html")] {
        let d = scratch(&format!("third-{ext}"));
        let out = d.join(format!("prism.{ext}"));
        let o = run(&[
            "plan",
            "tests/data/planner/prism_mu05.grasp",
            "--format",
            format,
            "--output",
            out.to_str().unwrap_or(""),
        ]);
        assert_eq!(o.status.code(), Some(1), "no grasp: {}", stderr(&o));
        let text = std::fs::read_to_string(&out).expect("written");
        assert!(text.contains("A third finger would hold it"), "{ext}");
        if ext == "html" {
            parse(&text);
        }
    }
}

#[test]
fn hostile_text_is_escaped() {
    let (_, mut r) = report_of("examples/box_wall.grasp");
    let nasty = "<script>alert('x')</script> & \"quotes\" | *stars* `ticks` ]( [link](x) \u{1}";
    r.title = nasty.to_string();
    r.answer = nasty.to_string();
    r.notes = vec![nasty.to_string()];
    if let Some(n) = r.taxonomy.nodes.first_mut() {
        n.label = nasty.to_string();
    }
    let html = report::html::render(&r);
    let doc = parse(&html);
    assert!(!doc.descendants().any(|n| n.tag_name().name() == "script"));
    let answer = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("answer"))
        .and_then(|n| n.text())
        .unwrap_or("");
    assert_eq!(answer, nasty.replace('\u{1}', "\u{fffd}"));
    let md = report::markdown::render(&r, &Default::default()).text;
    let line = md.lines().find(|l| l.contains("alert")).unwrap_or("");
    assert!(
        line.contains("\\<script>") && line.contains("\\|") && line.contains("\\*stars\\*"),
        "{line}"
    );
    assert!(
        line.contains("\\`ticks\\`") && line.contains("[link\\](x)"),
        "{line}"
    );
}

#[test]
fn the_same_bytes_every_run() {
    for f in ["examples/mug.grasp", "examples/box_wall.grasp"] {
        for format in ["md", "html"] {
            let a = run(&["plan", f, "--format", format]);
            let b = run(&["plan", f, "--format", format]);
            assert_eq!(a.status.code(), Some(0));
            assert_eq!(a.stdout, b.stdout, "{f} {format}");
        }
    }
}

#[test]
fn a_16k_triangle_mesh_gives_a_small_report() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/meshes/reference");
    let mesh = dir.join("ycb_PowerDrill.obj");
    if !mesh.is_file() {
        eprintln!(
            "skipped: {} is absent (the reference meshes are not in the repository)",
            mesh.display()
        );
        return;
    }
    let d = scratch("drill");
    let problem = d.join("drill.grasp");
    std::fs::write(
        &problem,
        format!(
            "object drill {{\n  mesh \"{}\"\n  scale 1 m\n  mass 900 g\n  material plastic\n}}\ntask lift {{ force: medium  dexterity: 30%  sensitivity: 30% }}\nhand robotiq_2f85\nscene table {{ support: plane(z: 0 mm) }}\n",
            mesh.display()
        ),
    )
    .expect("problem");
    let o = run(&["plan", problem.to_str().unwrap_or(""), "--format", "html"]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    let html = stdout(&o);
    parse(&html);
    assert!(html.len() < 300_000, "{} bytes", html.len());
}

fn box_report() -> &'static Report {
    static R: std::sync::OnceLock<Report> = std::sync::OnceLock::new();
    R.get_or_init(|| report_of("examples/box_wall.grasp").1)
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

    /// Any text in the model stays text: the page is well-formed XML whose answer paragraph
    /// holds the text as given (control characters XML forbids replaced), and in Markdown it is
    /// one line that opens no table cell.
    #[test]
    fn any_text_renders_as_text(s in "\\PC{0,40}|[<>&\"'|`*_\\[\\]()#\n\u{1}-\u{8}]{0,20}") {
        let mut r = box_report().clone();
        r.answer = s.clone();
        r.notes = vec![s.clone()];
        let html = report::html::render(&r);
        let doc = parse(&html);
        let answer: String = doc
            .descendants()
            .find(|n| n.attribute("class") == Some("answer"))
            .map(|n| n.descendants().filter(|d| d.is_text()).filter_map(|d| d.text()).collect())
            .unwrap_or_default();
        let want: String = s
            .chars()
            .map(|c| if (c as u32) < 0x20 && !matches!(c, '\n' | '\t' | '\r') { '\u{fffd}' } else { c })
            .collect();
        // XML normalises line ends to \n.
        proptest::prop_assert_eq!(answer, want.replace("\r\n", "\n").replace('\r', "\n"));
        let md = report::markdown::render(&r, &Default::default()).text;
        let note = md
            .split("## Notes\n\n- ")
            .nth(1)
            .unwrap_or("")
            .trim_end_matches('\n');
        proptest::prop_assert!(!note.contains('\n'), "{:?}", note);
        let bare_bars = note
            .char_indices()
            .filter(|(i, c)| *c == '|' && !note[..*i].ends_with('\\'))
            .count();
        proptest::prop_assert_eq!(bare_bars, 0, "{:?}", note);
    }
}
