//! The shipped rules against observed human grasps: `evaluate` on the repository's calibration
//! table (tests/data/human/yale_calibration.csv, Bullock, Feix & Dollar 2015 as revised by Li,
//! Tan & He 2020) must reach the figures recorded in tests/data/human/floors.json, so that a
//! rule change that lowers them fails CI.

use std::path::Path;

use prehensile::builtins::registry;
use prehensile::engine::RunOptions;
use prehensile::evaluation::{Mapping, Settings, evaluate, read_table, run_rows};
use prehensile::kb::KnowledgeBase;
use serde_json::Value;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

struct Setup {
    kb: KnowledgeBase,
    mapping: Mapping,
    rows: Vec<prehensile::evaluation::Row>,
    settings: Settings,
    floors: Value,
}

fn setup() -> Setup {
    // The rules in the tree, as CI sees them (the binary embeds the same files).
    let kb =
        KnowledgeBase::from_dir(root(), &registry()).expect("the shipped knowledge base loads");
    let table = "tests/data/human/yale_calibration.csv";
    let rows = read_table(table, &read(table)).expect("the table reads");
    let map = "tests/data/human/yale_calibration.map.json";
    let mapping = Mapping::parse(map, &read(map), &kb).expect("the mapping reads");
    let floors: Value =
        serde_json::from_str(&read("tests/data/human/floors.json")).expect("floors.json is JSON");
    let settings = Settings {
        taxonomy: floors["taxonomy"]
            .as_str()
            .expect("floors.json names the taxonomy the figures are in")
            .to_string(),
        min_observations: floors["min_observations"]
            .as_u64()
            .and_then(|n| u32::try_from(n).ok())
            .unwrap_or(5),
        run: RunOptions::default(),
    };
    Setup {
        kb,
        mapping,
        rows,
        settings,
        floors,
    }
}

#[test]
fn the_rules_reach_the_recorded_agreement_with_people() {
    let s = setup();
    let e = evaluate(&s.kb, &s.mapping, "yale", &s.rows, &s.settings).expect("evaluate runs");
    // The table the floors were measured on.
    assert_eq!(e.rows.len(), 476);
    assert_eq!(e.totals.rows, 151);
    assert_eq!(e.totals.observations, 5225);
    let totals = serde_json::to_value(&e.totals).expect("totals serialise");
    let mut failures = Vec::new();
    for (key, bound, above) in s
        .floors
        .get("floors")
        .and_then(Value::as_object)
        .into_iter()
        .flatten()
        .map(|(k, v)| (k, v, true))
        .chain(
            s.floors
                .get("ceilings")
                .and_then(Value::as_object)
                .into_iter()
                .flatten()
                .map(|(k, v)| (k, v, false)),
        )
    {
        let (Some(actual), Some(bound)) = (totals[key.as_str()].as_f64(), bound.as_f64()) else {
            failures.push(format!(
                "floors.json names `{key}`, which is no figure of the totals"
            ));
            continue;
        };
        let ok = if above {
            actual >= bound
        } else {
            actual <= bound
        };
        if !ok {
            failures.push(format!(
                "{key} is {actual:.4}, {} the recorded {bound}",
                if above { "below" } else { "above" }
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "the rules agree less with the observed grasps than recorded in tests/data/human/floors.json:\n  {}\n(run `prehensile evaluate tests/data/human/yale_calibration.csv --taxonomy {}` and see its per-rule table)",
        failures.join("\n  "),
        s.settings.taxonomy
    );
}

#[test]
fn rankings_recomputed_from_the_evidence_match_the_engine_on_every_row() {
    // calibrate relies on it: a factor changes no rule's firing.
    let s = setup();
    for taxonomy in ["cutkosky", "feix"] {
        if s.kb.taxonomies().get(taxonomy).is_none() {
            continue;
        }
        let settings = Settings {
            taxonomy: taxonomy.to_string(),
            ..s.settings.clone()
        };
        let runs = run_rows(&s.kb, &s.mapping, &s.rows, &settings).expect("the rows run");
        assert_eq!(runs.runs.len(), 476);
        assert_eq!(runs.mismatches(), 0, "in taxonomy {taxonomy}");
    }
}
