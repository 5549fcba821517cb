//! The page: sections of text, tables and figures rendered into one
//! self-contained folder — `index.html` and its SVG figures — that opens
//! from disk with no server and no network.

use std::fmt::Write as _;

use rowdyn::Table;

use crate::error::check_finite_text;
use crate::figures::Figure;
use crate::ReportError;

/// A section of the page: heading, text, tables and figures.
#[derive(Debug, Clone, Default)]
pub struct Section {
    /// Heading.
    pub title: String,
    /// Paragraphs (plain text).
    pub text: Vec<String>,
    /// Tables.
    pub tables: Vec<Table>,
    /// Figures.
    pub figures: Vec<Figure>,
}

impl Section {
    /// A section of text alone.
    pub fn text(title: &str, text: Vec<String>) -> Section {
        Section { title: title.to_owned(), text, ..Section::default() }
    }
}

/// A whole report: its title, the paragraphs above the contents, and the sections.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// The page's title.
    pub title: String,
    /// Paragraphs before the sections.
    pub intro: Vec<String>,
    /// The sections, in order.
    pub sections: Vec<Section>,
}

/// One file of a rendered report, named relative to its folder.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReportFile {
    /// File name (`index.html`, `gate-force.svg`).
    pub name: String,
    /// Its text.
    pub contents: String,
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

const STYLE: &str = "body{font-family:Helvetica,Arial,sans-serif;max-width:980px;margin:0 auto;padding:12px;color:#222;line-height:1.45}\
h1{font-size:1.6em}h2{border-bottom:2px solid #0072B2;padding-bottom:4px;margin-top:2em}\
figure{margin:1.2em 0}figure img{width:100%;height:auto;border:1px solid #ddd}figcaption{font-size:.9em;color:#555}\
table{border-collapse:collapse;margin:1em 0;font-size:.95em;display:block;overflow-x:auto}th,td{border:1px solid #ccc;padding:4px 8px;text-align:right}\
th{background:#f0f4f8}td:first-child,th:first-child{text-align:left}caption{text-align:left;font-weight:bold;padding:4px 0}\
.note{color:#555;font-size:.9em}@media print{h2{page-break-before:auto}figure{page-break-inside:avoid}}";

/// Checks, once the page has loaded, that every figure decoded; the result
/// sits on `<body data-figures=… data-errors=…>` for headless tests and is
/// shown at the bottom for a person.
const CHECK_SCRIPT: &str = "var rowdynErrors=0;window.addEventListener('error',function(){rowdynErrors++;},true);\
window.addEventListener('load',function(){var imgs=document.querySelectorAll('img');var ok=0;\
for(var i=0;i<imgs.length;i++){if(imgs[i].complete&&imgs[i].naturalWidth>0){ok++;}}\
document.body.setAttribute('data-figures',ok===imgs.length?'ok':'broken');document.body.setAttribute('data-figures-loaded',ok+'/'+imgs.length);\
document.body.setAttribute('data-errors',String(rowdynErrors));var p=document.getElementById('figure-check');\
if(p){p.textContent=ok+' of '+imgs.length+' figures loaded'+(rowdynErrors?', '+rowdynErrors+' errors':'');}});";

/// A table as HTML: caption, a header of its columns with their units, one
/// row per row, the notes below.
pub fn table_html(html: &mut String, table: &Table) {
    let _ = write!(html, "<table id=\"{}\"><caption>{}</caption><thead><tr>", escape(&table.id), escape(&table.caption));
    for column in &table.columns {
        let _ = write!(html, "<th>{}</th>", escape(&column.to_string()));
    }
    html.push_str("</tr></thead><tbody>");
    for row in &table.rows {
        html.push_str("<tr>");
        for cell in row {
            let _ = write!(html, "<td>{}</td>", escape(&cell.to_string()));
        }
        html.push_str("</tr>");
    }
    html.push_str("</tbody></table>\n");
    for note in &table.notes {
        let _ = writeln!(html, "<p class=\"note\">{}</p>", escape(note));
    }
}

impl Report {
    /// The page and its figures as files: every figure's SVG, then `index.html`.
    ///
    /// # Errors
    /// [`ReportError::NonFinite`] for a figure (or the page) that would show a
    /// non-finite number.
    pub fn render(&self) -> Result<Vec<ReportFile>, ReportError> {
        let mut files = Vec::new();
        let mut html = String::with_capacity(64 * 1024);
        let _ = write!(
            html,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
<title>{}</title><style>{STYLE}</style><script>{CHECK_SCRIPT}</script></head><body>\n<h1>{}</h1>\n",
            escape(&self.title),
            escape(&self.title)
        );
        for p in &self.intro {
            let _ = writeln!(html, "<p>{}</p>", escape(p));
        }
        html.push_str("<nav><ul>");
        for (k, s) in self.sections.iter().enumerate() {
            let _ = write!(html, "<li><a href=\"#section-{k}\">{}</a></li>", escape(&s.title));
        }
        html.push_str("</ul></nav>\n");
        for (k, section) in self.sections.iter().enumerate() {
            let _ = writeln!(html, "<section id=\"section-{k}\"><h2>{}</h2>", escape(&section.title));
            for p in &section.text {
                let _ = writeln!(html, "<p>{}</p>", escape(p));
            }
            for table in &section.tables {
                table_html(&mut html, table);
            }
            for figure in &section.figures {
                let file = format!("{}.svg", figure.name);
                files.push(ReportFile { name: file.clone(), contents: figure.checked_svg()? });
                let _ = writeln!(
                    html,
                    "<figure id=\"figure-{}\"><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>",
                    escape(&figure.name),
                    escape(&file),
                    escape(figure.title()),
                    escape(&figure.caption)
                );
            }
            html.push_str("</section>\n");
        }
        html.push_str("<p id=\"figure-check\" class=\"note\"></p>\n</body></html>\n");
        check_finite_text("index.html", &html)?;
        files.push(ReportFile { name: "index.html".to_owned(), contents: html });
        Ok(files)
    }
}
