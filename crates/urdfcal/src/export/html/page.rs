//! The page skeleton of the HTML reports: one self-contained document with its style
//! sheet inline, sections, tables and inline SVG figures. Every text is escaped
//! ([`esc`]); nothing refers to another file or to the network.

use std::fmt::Write as _;

/// Escapes text for HTML character data and attribute values (`& < > " '`; control
/// characters other than tab and line breaks are dropped).
pub fn esc(text: &str) -> String {
    urdfcal_plot::escape_xml(text)
}

/// Millimetres (or milliradians) with three decimals from metres (radians); `-` when
/// not finite.
/// How a parameter of unit `u` is shown: the printed unit and the factor from SI.
pub(crate) fn unit_display(u: crate::params::Unit) -> (&'static str, f64) {
    use crate::params::Unit;
    match u {
        Unit::Metre => ("mm", 1e3),
        Unit::Radian => ("mrad", 1e3),
        Unit::RadianPerNewtonMetre => ("mrad/(N·m)", 1e3),
        Unit::MetrePerNewton => ("mm/N", 1e3),
        Unit::Kilogram => ("kg", 1.0),
    }
}

/// `x · factor` with three decimals, `-` when not finite.
pub(crate) fn scaled(x: f64, factor: f64) -> String {
    if x.is_finite() {
        format!("{:.3}", x * factor)
    } else {
        "-".into()
    }
}

pub(crate) fn milli(x: f64) -> String {
    if x.is_finite() {
        format!("{:.3}", x * 1e3)
    } else {
        "-".into()
    }
}

/// The style sheet: system fonts, a readable measure, tables with right-aligned
/// numbers, a coloured verdict banner; charts scale down to the page width.
const STYLE: &str = r#"
:root { --ink:#1d2430; --muted:#5b6472; --line:#d9dee6; --bg:#f6f7f9; --ok:#1a7f37; --bad:#b42318; --warn:#9a6700; }
* { box-sizing: border-box; }
body { margin:0; background:var(--bg); color:var(--ink); font:15px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", Helvetica, Arial, sans-serif; }
main { max-width:1180px; margin:0 auto; padding:24px 28px 48px; }
header h1 { font-size:22px; margin:0 0 4px; }
header p { margin:0; color:var(--muted); }
.verdict { margin:18px 0 8px; padding:12px 16px; border-radius:6px; border-left:6px solid var(--muted); background:#fff; font-size:15.5px; }
.verdict.ok { border-color:var(--ok); } .verdict.bad { border-color:var(--bad); } .verdict.warn { border-color:var(--warn); }
.verdict b { font-size:16px; }
.verdict.ok b { color:var(--ok); } .verdict.bad b { color:var(--bad); } .verdict.warn b { color:var(--warn); }
.kpis { display:flex; flex-wrap:wrap; gap:10px; margin:10px 0 4px; }
.kpi { background:#fff; border:1px solid var(--line); border-radius:6px; padding:8px 14px; min-width:150px; }
.kpi .v { font-size:20px; font-weight:600; font-variant-numeric:tabular-nums; }
.kpi .l { color:var(--muted); font-size:12.5px; }
section { background:#fff; border:1px solid var(--line); border-radius:6px; padding:14px 18px; margin:16px 0; }
section h2 { font-size:17px; margin:0 0 10px; }
section p { margin:6px 0; }
ul.warnings { margin:6px 0; padding-left:20px; } ul.warnings li { color:var(--warn); }
table { border-collapse:collapse; margin:6px 0 8px; font-size:13.5px; font-variant-numeric:tabular-nums; }
th, td { padding:4px 10px; border-bottom:1px solid var(--line); text-align:left; vertical-align:top; }
th { background:#eef1f5; font-weight:600; }
tr.groups th { background:#e3e8ef; text-align:center; border-left:2px solid #fff; }
td.n, th.n { text-align:right; white-space:nowrap; }
td:first-child { white-space:nowrap; }
td.why { color:var(--muted); font-size:12.5px; }
tr.fixed td { color:var(--muted); }
tr.best td { font-weight:600; }
.wrap { overflow-x:auto; }
figure { margin:10px 0; }
figure svg { display:block; max-width:100%; height:auto; }
figcaption { color:var(--muted); font-size:13px; margin-top:2px; }
.grid { display:grid; grid-template-columns:repeat(auto-fit, minmax(520px, 1fr)); gap:12px; }
footer { color:var(--muted); font-size:12.5px; margin-top:20px; }
code { font-family:ui-monospace, "DejaVu Sans Mono", Menlo, Consolas, monospace; font-size:12.5px; }
"#;

/// One HTML document under construction.
pub(crate) struct Page {
    body: String,
    charts: usize,
    groups: Vec<(String, usize)>,
}

/// How the verdict banner is coloured.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Tone {
    Ok,
    Bad,
    Warn,
}

impl Page {
    /// A page with a heading and a line under it (both plain text, escaped).
    pub(crate) fn new(title: &str, subtitle: &str) -> Page {
        let mut body = String::new();
        let _ = writeln!(
            body,
            "<header><h1>{}</h1><p>{}</p></header>",
            esc(title),
            esc(subtitle)
        );
        Page {
            body,
            charts: 0,
            groups: Vec::new(),
        }
    }

    /// The one-line verdict: `head` in bold, then `text`.
    pub(crate) fn verdict(&mut self, tone: Tone, head: &str, text: &str) {
        let class = match tone {
            Tone::Ok => "ok",
            Tone::Bad => "bad",
            Tone::Warn => "warn",
        };
        let _ = writeln!(
            self.body,
            r#"<div class="verdict {class}" id="verdict"><b>{}</b> {}</div>"#,
            esc(head),
            esc(text)
        );
    }

    /// Key figures as tiles: (value, label).
    pub(crate) fn kpis(&mut self, items: &[(String, String)]) {
        if items.is_empty() {
            return;
        }
        self.body.push_str(r#"<div class="kpis">"#);
        for (v, l) in items {
            let _ = write!(
                self.body,
                r#"<div class="kpi"><div class="v">{}</div><div class="l">{}</div></div>"#,
                esc(v),
                esc(l)
            );
        }
        self.body.push_str("</div>\n");
    }

    /// Opens a section titled `title` (escaped).
    pub(crate) fn open(&mut self, id: &str, title: &str) {
        let _ = writeln!(
            self.body,
            r#"<section id="{}"><h2>{}</h2>"#,
            esc(id),
            esc(title)
        );
    }

    /// Closes the open section.
    pub(crate) fn close(&mut self) {
        self.body.push_str("</section>\n");
    }

    /// A paragraph of plain text (escaped).
    pub(crate) fn para(&mut self, text: &str) {
        let _ = writeln!(self.body, "<p>{}</p>", esc(text));
    }

    /// A list of warnings (plain text, escaped).
    pub(crate) fn warnings(&mut self, items: &[String]) {
        if items.is_empty() {
            return;
        }
        self.body.push_str(r#"<ul class="warnings">"#);
        for w in items {
            let _ = write!(self.body, "<li>{}</li>", esc(w));
        }
        self.body.push_str("</ul>\n");
    }

    /// A table; columns from `right_from` on are numbers (right-aligned). A row whose
    /// first cell starts with `\u{1}` gets the class in the text up to the next `\u{1}`
    /// (e.g. `"\u{1}fixed\u{1}name"`), which is not shown.
    pub(crate) fn table(&mut self, header: &[&str], right_from: usize, rows: &[Vec<String>]) {
        self.table_cols(header, right_from..header.len(), rows);
    }

    /// [`Page::table`] with the number columns `nums` (the others are text).
    pub(crate) fn table_cols(
        &mut self,
        header: &[&str],
        nums: std::ops::Range<usize>,
        rows: &[Vec<String>],
    ) {
        self.body.push_str("<div class=\"wrap\"><table><thead>");
        if !self.groups.is_empty() {
            self.body.push_str("<tr class=\"groups\">");
            for (g, span) in std::mem::take(&mut self.groups) {
                let _ = write!(self.body, r#"<th colspan="{span}">{}</th>"#, esc(&g));
            }
            self.body.push_str("</tr>");
        }
        self.body.push_str("<tr>");
        for (k, h) in header.iter().enumerate() {
            let class = if nums.contains(&k) {
                r#" class="n""#
            } else {
                ""
            };
            let _ = write!(self.body, "<th{class}>{}</th>", esc(h));
        }
        self.body.push_str("</tr></thead><tbody>\n");
        for r in rows {
            let (class, first) = match r.first().and_then(|c| c.strip_prefix('\u{1}')) {
                Some(rest) => match rest.split_once('\u{1}') {
                    Some((cls, text)) => (format!(r#" class="{}""#, esc(cls)), text.to_string()),
                    None => (String::new(), rest.to_string()),
                },
                None => (String::new(), r.first().cloned().unwrap_or_default()),
            };
            let _ = write!(self.body, "<tr{class}>");
            for k in 0..header.len() {
                let text = if k == 0 {
                    first.as_str()
                } else {
                    r.get(k).map_or("", String::as_str)
                };
                let c = if nums.contains(&k) {
                    r#" class="n""#
                } else {
                    ""
                };
                let _ = write!(self.body, "<td{c}>{}</td>", esc(text));
            }
            self.body.push_str("</tr>\n");
        }
        self.body.push_str("</tbody></table></div>\n");
    }

    /// A row of column groups above the next table's header: (title, columns spanned).
    pub(crate) fn column_groups(&mut self, groups: &[(&str, usize)]) {
        self.groups = groups.iter().map(|(g, n)| (g.to_string(), *n)).collect();
    }

    /// An inline SVG chart (from `urdfcal-plot`) with a caption. The XML namespace
    /// declaration is dropped: the HTML parser puts `<svg>` in the SVG namespace itself,
    /// and the page then names no URL at all.
    pub(crate) fn figure(&mut self, svg: &str, caption: &str) {
        self.charts += 1;
        let svg = svg.replacen(r#" xmlns="http://www.w3.org/2000/svg""#, "", 1);
        let _ = writeln!(
            self.body,
            r#"<figure class="chart" data-chart="{}">{}<figcaption>{}</figcaption></figure>"#,
            self.charts,
            svg.trim_end(),
            esc(caption)
        );
    }

    /// Starts a grid of figures side by side (closed by [`Page::end_grid`]).
    pub(crate) fn grid(&mut self) {
        self.body.push_str("<div class=\"grid\">\n");
    }

    /// Ends the grid.
    pub(crate) fn end_grid(&mut self) {
        self.body.push_str("</div>\n");
    }

    /// The whole document; `title` goes into `<title>`, `footer` (plain text) last.
    pub(crate) fn finish(self, title: &str, footer: &str) -> String {
        format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <meta name=\"generator\" content=\"urdfcal {}\">\n<title>{}</title>\n\
             <style>{STYLE}</style>\n</head>\n<body>\n<main>\n{}<footer>{}</footer>\n</main>\n</body>\n</html>\n",
            env!("CARGO_PKG_VERSION"),
            esc(title),
            self.body,
            esc(footer)
        )
    }
}
