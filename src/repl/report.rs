//! The one place `report PATH` meets the report module (src/report, docs/REPORTS.md).

use std::path::Path;

use crate::engine::Inference;
use crate::planner::Plan;
use crate::problem::Problem;

/// Writes the report of the last inference (and of the plan, when `plan` ran since) to `path`
/// (Markdown for `.md`, with its diagrams beside it; HTML for `.html`) and returns what to
/// print: the files written.
pub(crate) fn write_session_report(
    problem: &Problem,
    inference: &Inference,
    plan: Option<&Plan>,
    path: &Path,
) -> Result<String, String> {
    let mut report = crate::report::build(plan, inference);
    if report.file.is_empty() {
        report.file = problem.file.clone();
    }
    let written = crate::report::write(&report, path).map_err(|e| e.to_string())?;
    let names: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    Ok(match names.split_first() {
        Some((first, [])) => format!("wrote {first}"),
        Some((first, rest)) => format!("wrote {first} (diagrams: {})", rest.join(", ")),
        None => "wrote nothing".to_string(),
    })
}
