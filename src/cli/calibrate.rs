//! `prehensile calibrate TABLE [--map FILE] [--folds K] [--min-objects N] [--keep-sharpness]
//! [--format text|json] [--write --kb DIR]`:
//! fits the rules' certainty factors to a table of observed grasps (the rules' structure fixed),
//! prints the suggested factors, the gain, and k-fold cross-validation by object beside the fit.
//! With `--write`, rewrites the numbers in the rule files of `--kb DIR` through the formatter.
//! Exit 0, or 2 on bad input.

use std::path::Path;

use clap::{Args, ValueEnum};

use super::Outcome;
use super::evaluate::{TableArgs, load};
use crate::builtins::registry;
use crate::dsl::workspace::write_atomic;
use crate::evaluation::calibrate::{
    Calibration, CalibrationSettings, DEFAULT_MIN_OBJECTS, Figures, calibrate, rewrite,
};
use crate::evaluation::{evaluate, run_rows};
use crate::kb::KnowledgeBase;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum CalibrateFormat {
    #[default]
    Text,
    Json,
}

#[derive(Args, Debug)]
pub struct CalibrateArgs {
    #[command(flatten)]
    pub input: TableArgs,
    /// Folds of the cross-validation by object
    #[arg(long, value_name = "K", default_value_t = 5)]
    pub folds: usize,
    /// Fit a rule's factor only when the rule gave evidence on rows of at least N objects
    /// (fewer: left as written, so no factor is fitted to one object)
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MIN_OBJECTS)]
    pub min_objects: usize,
    /// Keep the softmax sharpness k the rules give (planner.belief_sharpness, else the
    /// engine's default) instead of fitting it
    #[arg(long)]
    pub keep_sharpness: bool,
    /// Output format
    #[arg(long, value_enum, default_value_t = CalibrateFormat::Text)]
    pub format: CalibrateFormat,
    /// Rewrite the fitted numbers into the rule files of --kb DIR (comments and layout kept)
    #[arg(long, requires = "kb")]
    pub write: bool,
}

fn pct(v: f64) -> String {
    format!("{:.1}%", 100.0 * v)
}

fn text(c: &Calibration) -> String {
    let mut s = format!(
        "calibration on {}: taxonomy {}, rows with at least {} observations; {} factors (of rules with evidence on at least {} objects; {} others left as written) and the softmax sharpness k fitted by coordinate search ({} passes), {}-fold cross-validation by object\n",
        c.table,
        c.taxonomy,
        c.min_observations,
        c.parameters,
        c.min_objects,
        c.too_few_objects,
        c.passes,
        c.folds
    );
    s.push_str(&format!(
        "{:<30} {:>10} {:>10} {:>16}\n",
        "", "current", "fit", "cross-validated"
    ));
    let line = |label: &str, f: &dyn Fn(&Figures) -> String| {
        format!(
            "{label:<30} {:>10} {:>10} {:>16}\n",
            f(&c.current),
            f(&c.fit),
            f(&c.cross_validation)
        )
    };
    s.push_str(&line("log-likelihood", &|f| {
        format!("{:.1}", f.log_likelihood)
    }));
    s.push_str(&line("log-loss per observation", &|f| {
        format!("{:.3}", f.totals.log_loss)
    }));
    s.push_str(&line("first choice observed", &|f| {
        pct(f.totals.first_observed)
    }));
    s.push_str(&line("first choice covers", &|f| pct(f.totals.coverage)));
    s.push_str(&line("majority in the top 3", &|f| {
        pct(f.totals.top3_agreement)
    }));
    s.push_str(&line("mean reciprocal rank", &|f| {
        format!("{:.3}", f.totals.mean_reciprocal_rank)
    }));
    s.push_str(&format!(
        "gain: log-likelihood {:+.1} on the fitted rows, {:+.1} held out\n",
        c.fit.log_likelihood - c.current.log_likelihood,
        c.cross_validation.log_likelihood - c.current.log_likelihood
    ));
    s.push_str(&format!(
        "softmax sharpness k: {} -> {} (the folds fitted {})\n",
        c.sharpness,
        c.fitted_sharpness,
        c.fold_sharpness
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    ));
    if c.changes.is_empty() {
        s.push_str("suggested factors: none changes\n");
    } else {
        s.push_str(&format!("suggested factors ({}):\n", c.changes.len()));
        for ch in &c.changes {
            s.push_str(&format!(
                "  {} ({}): suggest {} cf {} -> {}\n",
                ch.rule, ch.location, ch.node, ch.from, ch.to
            ));
        }
    }
    s
}

/// Writes the fitted numbers into the files of `dir`, after checking that the rewritten rules
/// give the figures the fit predicted.
fn write_back(
    kb: &KnowledgeBase,
    dir: &Path,
    c: &Calibration,
    l: &super::evaluate::Loaded,
    structure: &crate::evaluation::Structure,
) -> Result<usize, String> {
    let sharpness = (c.fitted_sharpness != c.sharpness).then_some(c.fitted_sharpness);
    let files = rewrite(kb, &structure.params, &c.values, sharpness).map_err(|e| e.to_string())?;
    let mut sources = kb.sources();
    for (path, text) in &files {
        if let Some(s) = sources.iter_mut().find(|s| s.0 == *path) {
            s.1.clone_from(text);
        }
    }
    let rebuilt = KnowledgeBase::from_sources(sources, &registry())
        .map_err(|e| format!("the rewritten rules do not load: {e}"))?;
    let check = evaluate(&rebuilt, &l.mapping, &l.table_name, &l.rows, &l.settings)
        .map_err(|e| e.to_string())?;
    if (check.totals.log_loss - c.fit.totals.log_loss).abs() > 1e-6 {
        return Err(format!(
            "the rewritten rules give log-loss {:.6}, the fit predicted {:.6}: nothing written",
            check.totals.log_loss, c.fit.totals.log_loss
        ));
    }
    for (path, text) in &files {
        let target = dir.join(path);
        write_atomic(&target, text)
            .map_err(|e| format!("cannot write {}: {e}", target.display()))?;
    }
    Ok(files.len())
}

pub fn run(args: CalibrateArgs) -> Outcome {
    let l = match load(&args.input, "calibrate") {
        Ok(l) => l,
        Err(o) => return o,
    };
    let runs = match run_rows(&l.kb, &l.mapping, &l.rows, &l.settings) {
        Ok(r) => r,
        Err(e) => return super::input_error("calibrate", e),
    };
    let mismatched = runs.mismatches();
    if mismatched > 0 {
        eprintln!(
            "prehensile calibrate: warning: recomputing the ranking from the evidence differs from the engine on {mismatched} rows; the fit may be off there"
        );
    }
    let settings = CalibrationSettings {
        min_observations: l.settings.min_observations,
        folds: args.folds,
        min_objects: args.min_objects,
        fit_sharpness: !args.keep_sharpness,
    };
    let c = match calibrate(&runs, &l.rows, &l.table_name, settings) {
        Ok(c) => c,
        Err(e) => return super::input_error("calibrate", e),
    };
    match args.format {
        CalibrateFormat::Text => print!("{}", text(&c)),
        CalibrateFormat::Json => match serde_json::to_string_pretty(&c) {
            Ok(s) => println!("{s}"),
            Err(e) => return super::input_error("calibrate", e),
        },
    }
    if args.write
        && let Some(dir) = args.input.engine.kb.as_deref()
    {
        match write_back(&l.kb, dir, &c, &l, &runs.structure) {
            Ok(n) => eprintln!(
                "prehensile calibrate: wrote {} factor{} into {n} file{} under {}",
                c.changes.len(),
                if c.changes.len() == 1 { "" } else { "s" },
                if n == 1 { "" } else { "s" },
                dir.display()
            ),
            Err(e) => return super::input_error("calibrate", e),
        }
    }
    Outcome::Success
}
