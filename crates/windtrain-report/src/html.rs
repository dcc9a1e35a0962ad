//! The self-contained `report.html`: every figure as inline SVG, every table, each next to what
//! the paper reports, the trend it claims and a plain line on whether this model reproduces it.

use std::fmt::Write;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::svg::esc;

/// Whether the model reproduces a claimed trend.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Agreement {
    /// The trend is reproduced.
    Reproduced,
    /// Partly reproduced (some parts of the claim hold, others do not).
    Partly,
    /// Not reproduced.
    NotReproduced,
    /// Cannot be judged from this run (e.g. the effect is below the numerical noise).
    Undecided,
}

impl Agreement {
    fn word(self) -> &'static str {
        match self {
            Agreement::Reproduced => "reproduced",
            Agreement::Partly => "partly reproduced",
            Agreement::NotReproduced => "NOT reproduced",
            Agreement::Undecided => "cannot be judged",
        }
    }

    fn colour(self) -> &'static str {
        match self {
            Agreement::Reproduced => "#1a7f37",
            Agreement::Partly => "#9a6700",
            Agreement::NotReproduced => "#cf222e",
            Agreement::Undecided => "#57606a",
        }
    }
}

/// The model's verdict on one claimed trend.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// The trend the paper claims, in a sentence.
    pub claim: String,
    /// Whether this model reproduces it.
    pub agreement: Agreement,
    /// What this model shows, with the numbers behind the verdict.
    pub evidence: String,
}

/// A table: header row and body rows of text cells.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Table {
    /// Caption, with units.
    pub caption: String,
    /// Header cells.
    pub header: Vec<String>,
    /// Body rows.
    pub rows: Vec<Vec<String>>,
}

/// One section of the report (a figure group or a table of the paper).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    /// Anchor id, e.g. `fig12`.
    pub id: String,
    /// Heading, e.g. `Figures 12-15: global load sharing over support stiffness`.
    pub title: String,
    /// What was run (scenario, durations, grid), one paragraph.
    pub setup: String,
    /// Figures as SVG strings.
    pub figures: Vec<String>,
    /// Tables.
    pub tables: Vec<Table>,
    /// What the paper reports (numbers), one paragraph.
    pub paper_reports: String,
    /// Verdicts on the claimed trends.
    pub verdicts: Vec<Verdict>,
}

fn table_html(out: &mut String, t: &Table) {
    let _ = write!(
        out,
        "<table><caption>{}</caption><thead><tr>",
        esc(&t.caption)
    );
    for h in &t.header {
        let _ = write!(out, "<th>{}</th>", esc(h));
    }
    out.push_str("</tr></thead><tbody>");
    for r in &t.rows {
        out.push_str("<tr>");
        for c in r {
            let _ = write!(out, "<td>{}</td>", esc(c));
        }
        out.push_str("</tr>");
    }
    out.push_str("</tbody></table>");
}

/// The whole page as a string.
pub fn render(title: &str, intro: &[String], sections: &[Section]) -> String {
    let mut out = String::new();
    let _ = write!(
        out,
        "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>\
body{{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}}\
table{{border-collapse:collapse;margin:1em 0}}td,th{{border:1px solid #bbb;padding:3px 8px;text-align:right}}\
caption{{text-align:left;font-weight:bold;padding:4px 0}}th{{background:#f2f2f2}}\
.paper{{background:#f6f8fa;border-left:4px solid #888;padding:.5em 1em}}\
.verdict{{border-left:4px solid;padding:.3em 1em;margin:.5em 0}}svg{{max-width:100%;height:auto}}\
.figs{{display:flex;flex-wrap:wrap;gap:8px}}nav a{{margin-right:1em}}</style></head><body>",
        esc(title)
    );
    let _ = write!(out, "<h1>{}</h1>", esc(title));
    for p in intro {
        let _ = write!(out, "<p>{}</p>", esc(p));
    }
    out.push_str("<nav>");
    for s in sections {
        let _ = write!(out, "<a href=\"#{}\">{}</a>", esc(&s.id), esc(&s.id));
    }
    out.push_str("</nav>");
    for s in sections {
        let _ = write!(out, "<h2 id=\"{}\">{}</h2>", esc(&s.id), esc(&s.title));
        if !s.setup.is_empty() {
            let _ = write!(out, "<p><b>Run:</b> {}</p>", esc(&s.setup));
        }
        out.push_str("<div class=\"figs\">");
        for f in &s.figures {
            out.push_str("<figure>");
            out.push_str(f);
            out.push_str("</figure>");
        }
        out.push_str("</div>");
        for t in &s.tables {
            table_html(&mut out, t);
        }
        if !s.paper_reports.is_empty() {
            let _ = write!(
                out,
                "<div class=\"paper\"><b>The paper reports:</b> {}</div>",
                esc(&s.paper_reports)
            );
        }
        for v in &s.verdicts {
            let _ = write!(
                out,
                "<div class=\"verdict\" style=\"border-color:{c}\"><b>Claim:</b> {}<br><b style=\"color:{c}\">This model: {}.</b> {}</div>",
                esc(&v.claim),
                v.agreement.word(),
                esc(&v.evidence),
                c = v.agreement.colour()
            );
        }
    }
    out.push_str("</body></html>\n");
    out
}

/// Write the page to `path` whole (its folder created; through `windtrain_core::fsio`, so a
/// reader never sees half a page). The caller names the file in its own error.
pub fn write_report(
    path: &Path,
    title: &str,
    intro: &[String],
    sections: &[Section],
) -> std::io::Result<()> {
    if let Some(dir) = path.parent()
        && !dir.as_os_str().is_empty()
    {
        std::fs::create_dir_all(dir)?;
    }
    windtrain_core::fsio::write_atomic(path, render(title, intro, sections).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn page_holds_figures_tables_and_verdicts() {
        let s = Section {
            id: "t3".into(),
            title: "Table 3".into(),
            setup: "shear only".into(),
            figures: vec!["<svg></svg>".into()],
            tables: vec![Table {
                caption: "SL (-)".into(),
                header: vec!["alpha".into(), "SL".into()],
                rows: vec![vec!["0.1".into(), "1.2".into()]],
            }],
            paper_reports: "SL rises <slightly>".into(),
            verdicts: vec![Verdict {
                claim: "rises".into(),
                agreement: Agreement::NotReproduced,
                evidence: "flat".into(),
            }],
        };
        let html = render("r", &["intro".into()], &[s]);
        assert!(html.contains("<svg></svg>"));
        assert!(html.contains("<td>1.2</td>"));
        assert!(html.contains("NOT reproduced"));
        assert!(html.contains("&lt;slightly&gt;"));
    }
}
