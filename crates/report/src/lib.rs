//! The explanation model and its renderers: Markdown and HTML reports with SVG diagrams.
//! (The plain-text and JSON forms of a plan are the planner's: `planner::text`, `Plan::to_json`.)
//!
//! [`build`] assembles a [`Report`] (plain data, [`model`]) from the planner's plan and the
//! engine's inference; [`markdown::render`] and [`html::render`] turn it into text;
//! [`write()`] writes it to a file, choosing the format by the file's extension. docs/REPORTS.md
//! says what each section shows and how to read the diagrams.
//!
//! ```no_run
//! # fn demo(plan: &planner::Plan, inf: &engine::Inference) {
//! let report = prehensile_report::build(Some(plan), inf);
//! let html = prehensile_report::html::render(&report);
//! # let _ = html;
//! # }
//! ```

#![warn(missing_docs)]

mod build;
mod format;
pub mod html;
pub mod markdown;
pub mod model;
pub mod svg;

use std::path::{Path, PathBuf};

pub use build::build;
pub use markdown::{Figure, Markdown, MarkdownOptions};
pub use model::Report;

/// A report's format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReportFormat {
    /// Markdown (`.md`, `.markdown`).
    Markdown,
    /// HTML (`.html`, `.htm`, `.xhtml`).
    Html,
}

impl ReportFormat {
    /// The format a path's extension names: `.md` or `.markdown`, `.html` or `.htm`.
    pub fn from_path(path: &Path) -> Option<ReportFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "md" | "markdown" => Some(ReportFormat::Markdown),
            "html" | "htm" | "xhtml" => Some(ReportFormat::Html),
            _ => None,
        }
    }
}

/// Why a report could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("{}: cannot tell the report's format from the extension: use .md or .html", path.display())]
    /// The extension names no format.
    UnknownFormat {
        /// The path given.
        path: PathBuf,
    },
    /// The file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        #[source]
        /// What the system said.
        source: std::io::Error,
    },
}

/// The stem the diagrams beside a Markdown report are named after: `mug` for `out/mug.md`.
pub fn figure_stem(path: &Path) -> String {
    path.file_stem()
        .and_then(|s| s.to_str())
        .filter(|s| !s.is_empty())
        .unwrap_or("report")
        .to_string()
}

/// The Markdown of a report written to `path`: with its diagrams named after the file.
pub fn markdown_for(report: &Report, path: &Path) -> Markdown {
    markdown::render(
        report,
        &MarkdownOptions {
            figure_stem: Some(figure_stem(path)),
        },
    )
}

fn write_file(path: &Path, text: &str) -> Result<(), ReportError> {
    std::fs::write(path, text).map_err(|source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes the report to `path` in `format` (Markdown also writes its diagrams beside it) and
/// returns every file written, the report first.
pub fn write_as(
    report: &Report,
    format: ReportFormat,
    path: &Path,
) -> Result<Vec<PathBuf>, ReportError> {
    match format {
        ReportFormat::Html => {
            write_file(path, &html::render(report))?;
            Ok(vec![path.to_path_buf()])
        }
        ReportFormat::Markdown => {
            let md = markdown_for(report, path);
            write_file(path, &md.text)?;
            let dir = path.parent().unwrap_or(Path::new(""));
            let mut written = vec![path.to_path_buf()];
            for f in &md.figures {
                let p = dir.join(&f.file_name);
                write_file(&p, &f.svg)?;
                written.push(p);
            }
            Ok(written)
        }
    }
}

/// Writes the report to `path`, the format chosen by its extension.
pub fn write(report: &Report, path: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let format = ReportFormat::from_path(path).ok_or_else(|| ReportError::UnknownFormat {
        path: path.to_path_buf(),
    })?;
    write_as(report, format, path)
}
