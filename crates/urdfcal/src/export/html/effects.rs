//! The pages of a table of what each effect costs (`study --scenario paper-experiment
//! --effects-table --html/--markdown`).
//!
//! The table has one row per configuration of the twin's effects (every effect, all
//! but one, one alone, none) and one column per model (the nominal model, each method,
//! the full model's bound); a cell is the mean over the trials of the validation poses'
//! mean position error against the truth, in metres in [`EffectsTable`] and in mm with
//! three decimals on the pages (`-` where no trial gave a figure: the method failed in
//! every trial, or there is no bound). The pages show the figures they are given and
//! compute none: the terminal table, the JSON and the pages are the same numbers.
//!
//! [`effects_table_html`]: a self-contained page (the rules of [`super`]): the heading,
//! the set-up line, the table and the note under it. [`effects_table_markdown`]: the
//! same for issues and pull requests (table cells escape `|`).

use super::page::{milli, Page};
use std::fmt::Write as _;

/// What [`effects_table_html`] and [`effects_table_markdown`] show.
#[derive(Debug, Clone, Copy)]
pub struct EffectsTable<'a> {
    /// The page's heading.
    pub title: &'a str,
    /// The set-up line under it (trials, seeds, poses).
    pub subtitle: &'a str,
    /// The column heads after the row labels' column (one per model).
    pub columns: &'a [&'a str],
    /// One row per effects configuration: its label and the mean validation error
    /// against the truth per column (m; NaN where there is none).
    pub rows: &'a [(String, Vec<f64>)],
    /// A sentence under the table (e.g. how σ is floored without tracker noise).
    pub note: &'a str,
}

const LEAD: &str = "Mean validation error against the truth [mm] of each model, mean over the trials, with each configuration of the twin's effects (the tracker frame stays in every row).";

fn cells(t: &EffectsTable<'_>) -> Vec<Vec<String>> {
    t.rows
        .iter()
        .map(|(label, v)| {
            std::iter::once(label.clone())
                .chain((0..t.columns.len()).map(|k| milli(v.get(k).copied().unwrap_or(f64::NAN))))
                .collect()
        })
        .collect()
}

fn heads<'a>(t: &EffectsTable<'a>) -> Vec<&'a str> {
    std::iter::once("effects")
        .chain(t.columns.iter().copied())
        .collect()
}

/// The HTML page of an effects table (module docs).
pub fn effects_table_html(t: &EffectsTable<'_>) -> String {
    let mut p = Page::new(t.title, t.subtitle);
    p.open("effects", "What each effect costs");
    p.para(LEAD);
    p.table(&heads(t), 1, &cells(t));
    if !t.note.is_empty() {
        p.para(t.note);
    }
    p.close();
    p.finish(
        t.title,
        &format!(
            "Written by urdfcal {}. The JSON outputs are SI (m); this page shows mm.",
            env!("CARGO_PKG_VERSION")
        ),
    )
}

/// The Markdown page of an effects table (module docs).
pub fn effects_table_markdown(t: &EffectsTable<'_>) -> String {
    let cell = |s: &str| s.replace('|', "\\|").replace(['\n', '\r'], " ");
    let mut s = format!("## {}\n\n{}\n\n{LEAD}\n\n", cell(t.title), cell(t.subtitle));
    let h = heads(t);
    let _ = writeln!(
        s,
        "| {} |",
        h.iter().map(|x| cell(x)).collect::<Vec<_>>().join(" | ")
    );
    let align: Vec<&str> = (0..h.len())
        .map(|k| if k == 0 { "---" } else { "---:" })
        .collect();
    let _ = writeln!(s, "| {} |", align.join(" | "));
    for r in cells(t) {
        let _ = writeln!(
            s,
            "| {} |",
            r.iter().map(|x| cell(x)).collect::<Vec<_>>().join(" | ")
        );
    }
    if !t.note.is_empty() {
        let _ = writeln!(s, "\n{}", cell(t.note));
    }
    s
}
