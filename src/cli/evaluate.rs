//! `prehensile evaluate TABLE [--map FILE] [--format text|json|md|html] [--min-observations N]
//! [--taxonomy NAME] [--rows counted|all|none] [--kb DIR]`: runs the rule base over a table of
//! observed human grasps and reports how well its ranking agrees with them. Exit 0 with the
//! report, 2 on bad input.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};

use super::Outcome;
use crate::engine::RunOptions;
use crate::evaluation::render::{self, RowsShown};
use crate::evaluation::{
    DEFAULT_MIN_OBSERVATIONS, Mapping, Row, Settings, default_taxonomy, evaluate, read_table,
};
use crate::kb::KnowledgeBase;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum EvaluateFormat {
    #[default]
    Text,
    Json,
    Md,
    Html,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum RowsArg {
    /// The rows in the totals
    #[default]
    Counted,
    /// Every row
    All,
    /// No row list
    None,
}

impl From<RowsArg> for RowsShown {
    fn from(r: RowsArg) -> RowsShown {
        match r {
            RowsArg::Counted => RowsShown::Counted,
            RowsArg::All => RowsShown::All,
            RowsArg::None => RowsShown::None,
        }
    }
}

/// What `evaluate` and `calibrate` both read.
#[derive(Args, Debug, Clone)]
pub struct TableArgs {
    /// The observation table (.csv, or .json with "format": "prehensile.observations/1")
    pub table: PathBuf,
    /// The column mapping (default: the table's path with the extension .map.json)
    #[arg(long, value_name = "FILE")]
    pub map: Option<PathBuf>,
    /// Rows with fewer observed grasps are left out of the totals
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MIN_OBSERVATIONS)]
    pub min_observations: u32,
    /// The taxonomy to rank grasps in (default: feix when the knowledge base has it and the hand forms its grasps, else cutkosky)
    #[arg(long, value_name = "NAME")]
    pub taxonomy: Option<String>,
    #[command(flatten)]
    pub engine: super::choose::KbArgs,
}

#[derive(Args, Debug)]
pub struct EvaluateArgs {
    #[command(flatten)]
    pub input: TableArgs,
    /// Output format (html: self-contained, the confusion matrix as a heat map)
    #[arg(long, value_enum, default_value_t = EvaluateFormat::Text)]
    pub format: EvaluateFormat,
    /// Which rows to list
    #[arg(long, value_enum, default_value_t = RowsArg::Counted)]
    pub rows: RowsArg,
}

/// The inputs both commands read, loaded.
pub(crate) struct Loaded {
    pub kb: KnowledgeBase,
    pub mapping: Mapping,
    pub rows: Vec<Row>,
    pub settings: Settings,
    pub table_name: String,
}

fn map_path(args: &TableArgs) -> PathBuf {
    match &args.map {
        Some(m) => m.clone(),
        None => args.table.with_extension("map.json"),
    }
}

fn read(path: &Path, what: &str, command: &str) -> Result<String, Outcome> {
    std::fs::read_to_string(path).map_err(|e| {
        super::input_error(
            command,
            format!("cannot read the {what} {}: {e}", path.display()),
        )
    })
}

pub(crate) fn load(args: &TableArgs, command: &str) -> Result<Loaded, Outcome> {
    let kb = super::choose::load_kb(args.engine.kb.as_deref(), command)?;
    let table_name = args.table.display().to_string();
    let text = read(&args.table, "table", command)?;
    let rows = read_table(&table_name, &text).map_err(|e| super::input_error(command, e))?;
    if rows.is_empty() {
        return Err(super::input_error(
            command,
            format!("{table_name}: the table has no rows"),
        ));
    }
    let map = map_path(args);
    let map_text = read(&map, "column mapping", command).inspect_err(|_| {
        if args.map.is_none() {
            eprintln!(
                "prehensile {command}: note: the mapping defaults to the table's name with .map.json; give another with --map FILE"
            );
        }
    })?;
    let mapping = Mapping::parse(&map.display().to_string(), &map_text, &kb)
        .map_err(|e| super::input_error(command, e))?;
    let taxonomy = args
        .taxonomy
        .clone()
        .unwrap_or_else(|| default_taxonomy(&kb, mapping.hand()).to_string());
    let settings = Settings {
        taxonomy,
        min_observations: args.min_observations,
        run: RunOptions {
            firing_limit: args.engine.firing_limit,
            ..RunOptions::default()
        },
    };
    Ok(Loaded {
        kb,
        mapping,
        rows,
        settings,
        table_name,
    })
}

pub fn run(args: EvaluateArgs) -> Outcome {
    let l = match load(&args.input, "evaluate") {
        Ok(l) => l,
        Err(o) => return o,
    };
    let e = match evaluate(&l.kb, &l.mapping, &l.table_name, &l.rows, &l.settings) {
        Ok(e) => e,
        Err(e) => return super::input_error("evaluate", e),
    };
    let rows = RowsShown::from(args.rows);
    let out = match args.format {
        EvaluateFormat::Text => render::text(&e, rows),
        EvaluateFormat::Md => render::markdown(&e, rows),
        EvaluateFormat::Html => render::html(&e, rows),
        EvaluateFormat::Json => match render::json(&e) {
            Ok(s) => s,
            Err(err) => return super::input_error("evaluate", err),
        },
    };
    print!("{out}");
    Outcome::Success
}
