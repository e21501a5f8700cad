//! `report.html`: the forecast folder as one self-contained web page — the summary
//! (`summary.md` rendered to HTML), every plot the folder holds (its SVG file inlined),
//! sortable tables of the worst wheel positions, the worst single wheels and the most worn
//! rails at the horizon, and relative links to the folder's files.
//!
//! * **Self-contained.** No network access and nothing outside the folder: no external
//!   script, style sheet, font or image; the CSS and the sorting script (≈ 40 lines) are
//!   inline; the SVGs are inlined without their `xmlns` attribute (the HTML parser puts an
//!   `<svg>` element in the SVG namespace itself), so the page contains no URL at all; the
//!   only links are relative file names of the folder and `#` anchors (and `data:,` as the
//!   icon, so a browser does not ask for `favicon.ico`).
//! * **Deterministic.** The page is built from the forecast's data in fixed order (layout
//!   order, sample order, ties broken by index), numbers are formatted by Rust's `{:e}`
//!   (shortest round trip) and fixed-decimal formats, and nothing depends on the clock, the
//!   thread count or a hash map: the same result gives the same bytes. The summary part is
//!   exactly `summary.md` rendered, so a merge of shards gives the page of a single run
//!   except where their `summary.md` differ (the shard line, the cache counts).
//! * **Markdown.** `summary.md` is written by [`super::planner_summary`] in a small subset
//!   of Markdown (ATX headings, paragraphs, `-` lists nested by two-space indents, pipe
//!   tables with alignment rows, inline code, `**strong**`, `*em*`, backslash escapes).
//!   [`markdown_html`] renders that subset (plus fenced code blocks and ordered lists) by
//!   hand rather than through a crate such as pulldown-cmark: the input is our own
//!   generator's, the renderer is ≈ 300 lines, it turns code spans naming a file of the
//!   folder into links, and the page's bytes cannot change with a dependency's version
//!   (the report's byte-for-byte reproducibility is a project rule); it adds nothing to the
//!   build. Raw HTML in the Markdown is escaped, not passed through.
//! * **Tables.** Top [`TABLE_ROWS`] rows each, at the last snapshot: wheel positions
//!   (classes) by mean flange thickness Sd ascending (as [`Forecast::worst_class`]), single
//!   wheels (sample × vehicle × position, the `wheel_measures` rows) by Sd ascending, rails
//!   by median side wear descending ([`Forecast::rails_by_side_wear`]). A click on a column
//!   header sorts by it (ascending, again descending); undefined values ("–") sort last.
//!
//! Units as in the tables: mm, mm², km, days, MGt (10⁶ gross tonnes); inputs are SI.

use std::fmt::Write as _;
use std::path::PathBuf;

use crate::planner::aggregate::{binomial_fraction, records_in_order, Forecast};
use crate::planner::record::{PlanResult, SampleOutcome};
use crate::profile::MM;
use crate::units::{KM as M_PER_KM, MGT_T as T_PER_MGT};

/// Name of the page in the forecast folder.
pub const REPORT_FILE: &str = "report.html";
/// Rows of each table of the page (the worst first).
pub const TABLE_ROWS: usize = 20;
/// Deepest nesting of emphasis the inline renderer follows (deeper is written literally).
const MAX_INLINE_DEPTH: usize = 8;

/// The page could not be written.
#[derive(Debug, thiserror::Error)]
pub enum HtmlReportError {
    #[error("{path}: cannot read the plot to inline it in report.html: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: is not an SVG file (it does not start with <svg), cannot inline it")]
    NotSvg { path: PathBuf },
}

/// A plot of the folder: its file name and its SVG text.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotSvg {
    pub name: String,
    pub svg: String,
}

impl PlotSvg {
    /// Reads the SVG file `name` from `dir`.
    pub fn read(dir: &std::path::Path, name: &str) -> Result<PlotSvg, HtmlReportError> {
        let path = dir.join(name);
        let svg = std::fs::read_to_string(&path).map_err(|source| HtmlReportError::Read {
            path: path.clone(),
            source,
        })?;
        if !svg.trim_start().starts_with("<svg") {
            return Err(HtmlReportError::NotSvg { path });
        }
        Ok(PlotSvg {
            name: name.to_string(),
            svg,
        })
    }
}

/// HTML text with `&`, `<`, `>`, `"` and `'` escaped (safe in text and quoted attributes).
pub fn escape(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        push_escaped(&mut s, c);
    }
    s
}

fn push_escaped(s: &mut String, c: char) {
    match c {
        '&' => s.push_str("&amp;"),
        '<' => s.push_str("&lt;"),
        '>' => s.push_str("&gt;"),
        '"' => s.push_str("&quot;"),
        '\'' => s.push_str("&#39;"),
        _ => s.push(c),
    }
}

/// A relative link target for a file name: characters other than ASCII letters, digits,
/// `.`, `_` and `-` are percent-encoded (the folder's names have none).
fn href(name: &str) -> String {
    let mut s = String::new();
    for b in name.bytes() {
        if b.is_ascii_alphanumeric() || matches!(b, b'.' | b'_' | b'-') {
            s.push(b as char);
        } else {
            let _ = write!(s, "%{b:02X}");
        }
    }
    s
}

// ---------------------------------------------------------------------------------------
// Markdown subset
// ---------------------------------------------------------------------------------------

/// A heading of the rendered Markdown.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Heading {
    pub level: usize,
    /// The `id` attribute given to it.
    pub id: String,
    /// Its text without markup.
    pub text: String,
}

/// Markdown rendered to HTML, with its headings.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RenderedMarkdown {
    pub html: String,
    pub headings: Vec<Heading>,
}

/// Renders the Markdown subset of the module documentation to HTML. Headings get ids
/// `<id_prefix><slug>` (a counter appended to repeats); code spans whose text is one of
/// `files` become relative links to it.
pub fn markdown_html(md: &str, files: &[String], id_prefix: &str) -> RenderedMarkdown {
    let mut r = Renderer {
        out: String::new(),
        files,
        id_prefix,
        headings: Vec::new(),
        paragraph: Vec::new(),
        lists: Vec::new(),
    };
    let lines: Vec<&str> = md.lines().collect();
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        let trimmed = line.trim();
        if let Some(fence) = fence_of(trimmed) {
            r.close_blocks();
            let mut code = Vec::new();
            i += 1;
            while i < lines.len() && !lines[i].trim().starts_with(fence) {
                code.push(lines[i]);
                i += 1;
            }
            i += 1; // the closing fence (or the end)
            r.out.push_str("<pre><code>");
            for l in code {
                r.out.push_str(&escape(l));
                r.out.push('\n');
            }
            r.out.push_str("</code></pre>\n");
            continue;
        }
        if trimmed.is_empty() {
            r.close_blocks();
            i += 1;
            continue;
        }
        if let Some((level, text)) = heading_of(trimmed) {
            r.close_blocks();
            r.heading(level, text);
            i += 1;
            continue;
        }
        if trimmed.starts_with('|') {
            if let Some(align) = lines.get(i + 1).and_then(|l| alignment_row(l)) {
                r.close_blocks();
                let header = split_cells(trimmed);
                let mut rows = Vec::new();
                i += 2;
                while i < lines.len() && lines[i].trim().starts_with('|') {
                    rows.push(split_cells(lines[i].trim()));
                    i += 1;
                }
                r.table(&header, &align, &rows);
                continue;
            }
        }
        if let Some(item) = list_item_of(line) {
            r.flush_paragraph();
            r.list_item(item);
            i += 1;
            continue;
        }
        if r.lists.is_empty() {
            r.paragraph.push(trimmed);
        } else {
            // A lazy continuation line of the open list item.
            r.out.push('\n');
            r.out.push_str(&inline(trimmed, files, 0));
        }
        i += 1;
    }
    r.close_blocks();
    RenderedMarkdown {
        html: r.out,
        headings: r.headings,
    }
}

/// The fence of a fenced code block's first line.
fn fence_of(trimmed: &str) -> Option<&'static str> {
    if trimmed.starts_with("```") {
        Some("```")
    } else if trimmed.starts_with("~~~") {
        Some("~~~")
    } else {
        None
    }
}

/// An ATX heading: 1–6 `#` and a space (or nothing).
fn heading_of(trimmed: &str) -> Option<(usize, &str)> {
    let level = trimmed.chars().take_while(|&c| c == '#').count();
    if level == 0 || level > 6 {
        return None;
    }
    let rest = &trimmed[level..];
    if !(rest.is_empty() || rest.starts_with(' ')) {
        return None;
    }
    Some((level, rest.trim().trim_end_matches('#').trim_end()))
}

/// Alignment of a table column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Align {
    None,
    Left,
    Right,
    Centre,
}

/// The alignment row of a pipe table (`|---|---:|:-:|`), if `line` is one.
fn alignment_row(line: &str) -> Option<Vec<Align>> {
    let trimmed = line.trim();
    if !trimmed.starts_with('|') {
        return None;
    }
    let cells = split_cells(trimmed);
    let mut align = Vec::with_capacity(cells.len());
    for c in &cells {
        let left = c.starts_with(':');
        let right = c.ends_with(':');
        let dashes = c.trim_start_matches(':').trim_end_matches(':');
        if dashes.is_empty() || !dashes.chars().all(|ch| ch == '-') {
            return None;
        }
        align.push(match (left, right) {
            (true, true) => Align::Centre,
            (false, true) => Align::Right,
            (true, false) => Align::Left,
            (false, false) => Align::None,
        });
    }
    Some(align)
}

/// The cells of a table row: split at pipes not escaped by a backslash, the outer pipes
/// dropped, each cell trimmed (escapes are kept for the inline renderer).
fn split_cells(trimmed: &str) -> Vec<String> {
    let inner = trimmed.strip_prefix('|').unwrap_or(trimmed);
    let mut cells = Vec::new();
    let mut cell = String::new();
    let mut chars = inner.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' => {
                cell.push(c);
                if let Some(n) = chars.next() {
                    cell.push(n);
                }
            }
            '|' => cells.push(std::mem::take(&mut cell).trim().to_string()),
            _ => cell.push(c),
        }
    }
    // Text after the last pipe is a cell only if the row does not end with a pipe.
    if !cell.trim().is_empty() {
        cells.push(cell.trim().to_string());
    }
    cells
}

/// A list item line: its indent (spaces; a tab counts 4), whether it is ordered, its text.
#[derive(Debug, Clone, Copy)]
struct ListItem<'a> {
    indent: usize,
    ordered: bool,
    text: &'a str,
}

fn list_item_of(line: &str) -> Option<ListItem<'_>> {
    let indent: usize = line
        .chars()
        .take_while(|c| *c == ' ' || *c == '\t')
        .map(|c| if c == '\t' { 4 } else { 1 })
        .sum();
    let rest = line.trim_start();
    for marker in ["- ", "* ", "+ "] {
        if let Some(text) = rest.strip_prefix(marker) {
            return Some(ListItem {
                indent,
                ordered: false,
                text: text.trim(),
            });
        }
    }
    let digits = rest.chars().take_while(char::is_ascii_digit).count();
    if (1..=9).contains(&digits) {
        let after = &rest[digits..];
        if let Some(text) = after
            .strip_prefix(". ")
            .or_else(|| after.strip_prefix(") "))
        {
            return Some(ListItem {
                indent,
                ordered: true,
                text: text.trim(),
            });
        }
    }
    None
}

struct Renderer<'a> {
    out: String,
    files: &'a [String],
    id_prefix: &'a str,
    headings: Vec<Heading>,
    paragraph: Vec<&'a str>,
    /// Open lists, outermost first: (indent of their items, ordered).
    lists: Vec<(usize, bool)>,
}

impl<'a> Renderer<'a> {
    fn close_blocks(&mut self) {
        self.flush_paragraph();
        while let Some((_, ordered)) = self.lists.pop() {
            self.out.push_str(if ordered {
                "</li>\n</ol>\n"
            } else {
                "</li>\n</ul>\n"
            });
        }
    }

    fn flush_paragraph(&mut self) {
        if self.paragraph.is_empty() {
            return;
        }
        let text = self.paragraph.join("\n");
        self.paragraph.clear();
        let _ = writeln!(self.out, "<p>{}</p>", inline(&text, self.files, 0));
    }

    fn heading(&mut self, level: usize, text: &str) {
        let plain = plain_text(text);
        let mut id = format!("{}{}", self.id_prefix, slug(&plain));
        let base = id.clone();
        let mut n = 1;
        while self.headings.iter().any(|h| h.id == id) {
            n += 1;
            id = format!("{base}-{n}");
        }
        let _ = writeln!(
            self.out,
            "<h{level} id=\"{}\">{}</h{level}>",
            escape(&id),
            inline(text, self.files, 0)
        );
        self.headings.push(Heading {
            level,
            id,
            text: plain,
        });
    }

    fn list_item(&mut self, item: ListItem<'_>) {
        let open = |ordered: bool| if ordered { "<ol>\n" } else { "<ul>\n" };
        let close = |ordered: bool| {
            if ordered {
                "</li>\n</ol>\n"
            } else {
                "</li>\n</ul>\n"
            }
        };
        // Close lists indented deeper than this item.
        while let Some(&(indent, ordered)) = self.lists.last() {
            if indent > item.indent {
                self.lists.pop();
                self.out.push_str(close(ordered));
            } else {
                break;
            }
        }
        match self.lists.last().copied() {
            Some((indent, ordered)) if indent == item.indent && ordered == item.ordered => {
                self.out.push_str("</li>\n");
            }
            Some((indent, ordered)) if indent == item.indent => {
                // Same level, other kind of list: a new list.
                self.lists.pop();
                self.out.push_str(close(ordered));
                self.out.push_str(open(item.ordered));
                self.lists.push((item.indent, item.ordered));
            }
            other => {
                // Deeper than the open item (a nested list inside it), or the first item.
                if other.is_some() {
                    self.out.push('\n');
                }
                self.out.push_str(open(item.ordered));
                self.lists.push((item.indent, item.ordered));
            }
        }
        let _ = write!(self.out, "<li>{}", inline(item.text, self.files, 0));
    }

    fn table(&mut self, header: &[String], align: &[Align], rows: &[Vec<String>]) {
        let columns = header.len();
        let class = |c: usize| match align.get(c).copied().unwrap_or(Align::None) {
            Align::Right => " class=\"r\"",
            Align::Centre => " class=\"c\"",
            Align::Left | Align::None => "",
        };
        self.out
            .push_str("<div class=\"scroll\"><table>\n<thead><tr>");
        for (c, h) in header.iter().enumerate() {
            let _ = write!(
                self.out,
                "<th{}>{}</th>",
                class(c),
                inline(h, self.files, 0)
            );
        }
        self.out.push_str("</tr></thead>\n<tbody>\n");
        for row in rows {
            self.out.push_str("<tr>");
            for c in 0..columns {
                let text = row.get(c).map_or("", String::as_str);
                let _ = write!(
                    self.out,
                    "<td{}>{}</td>",
                    class(c),
                    inline(text, self.files, 0)
                );
            }
            self.out.push_str("</tr>\n");
        }
        self.out.push_str("</tbody>\n</table></div>\n");
    }
}

/// A heading's text without markup: backticks and emphasis markers dropped, escapes
/// resolved.
fn plain_text(text: &str) -> String {
    let mut s = String::new();
    let mut chars = text.chars();
    while let Some(c) = chars.next() {
        match c {
            '\\' => s.extend(chars.next()),
            '`' | '*' => {}
            _ => s.push(c),
        }
    }
    s
}

/// An id from a heading's text: lower-case ASCII letters and digits, other runs as `-`.
fn slug(text: &str) -> String {
    let mut s = String::new();
    for c in text.chars() {
        if c.is_ascii_alphanumeric() {
            s.push(c.to_ascii_lowercase());
        } else if !s.is_empty() && !s.ends_with('-') {
            s.push('-');
        }
    }
    let s = s.trim_end_matches('-').to_string();
    if s.is_empty() {
        "section".into()
    } else {
        s
    }
}

/// Length of the run of `c` starting at `i`.
fn run_length(chars: &[char], i: usize, c: char) -> usize {
    chars[i..].iter().take_while(|&&x| x == c).count()
}

/// Index of the backtick run of exactly `n` that closes a code span opened before `from`.
fn closing_backticks(chars: &[char], from: usize, n: usize) -> Option<usize> {
    let mut j = from;
    while j < chars.len() {
        if chars[j] == '`' {
            let r = run_length(chars, j, '`');
            if r == n {
                return Some(j);
            }
            j += r;
        } else {
            j += 1;
        }
    }
    None
}

/// Index of the delimiter run of exactly `n` × `c` that closes an emphasis opened before
/// `from`: preceded by a non-space, and for `_` not followed by a letter or digit. Code
/// spans and escapes are skipped.
fn closing_delimiter(chars: &[char], from: usize, c: char, n: usize) -> Option<usize> {
    let mut j = from;
    while j < chars.len() {
        match chars[j] {
            '\\' => j += 2,
            '`' => {
                let r = run_length(chars, j, '`');
                j = closing_backticks(chars, j + r, r).map_or(j + r, |k| k + r);
            }
            x if x == c => {
                let r = run_length(chars, j, c);
                let after = chars.get(j + r);
                let right_flanking = j > from && !chars[j - 1].is_whitespace();
                let word_after = after.is_some_and(|a| a.is_alphanumeric());
                if r == n && right_flanking && !(c == '_' && word_after) {
                    return Some(j);
                }
                j += r;
            }
            _ => j += 1,
        }
    }
    None
}

/// Renders inline Markdown (escapes, code spans, strong and emphasis); everything else is
/// escaped text.
fn inline(text: &str, files: &[String], depth: usize) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len() + 16);
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        match c {
            '\\' if chars.get(i + 1).is_some_and(|n| n.is_ascii_punctuation()) => {
                push_escaped(&mut out, chars[i + 1]);
                i += 2;
            }
            '`' => {
                let n = run_length(&chars, i, '`');
                match closing_backticks(&chars, i + n, n) {
                    Some(end) => {
                        let mut code: String = chars[i + n..end].iter().collect();
                        if code.len() >= 2
                            && code.starts_with(' ')
                            && code.ends_with(' ')
                            && !code.trim().is_empty()
                        {
                            code = code[1..code.len() - 1].to_string();
                        }
                        if files.contains(&code) {
                            let _ = write!(
                                out,
                                "<a href=\"{}\"><code>{}</code></a>",
                                href(&code),
                                escape(&code)
                            );
                        } else {
                            let _ = write!(out, "<code>{}</code>", escape(&code));
                        }
                        i = end + n;
                    }
                    None => {
                        out.extend(std::iter::repeat_n('`', n));
                        i += n;
                    }
                }
            }
            '*' | '_' => {
                let run = run_length(&chars, i, c);
                let n = run.min(2);
                let next = chars.get(i + n);
                let left_flanking = next.is_some_and(|x| !x.is_whitespace());
                let word_before = i > 0 && chars[i - 1].is_alphanumeric();
                let close = if run <= 2 && left_flanking && !(c == '_' && word_before) {
                    closing_delimiter(&chars, i + n, c, n)
                } else {
                    None
                };
                match close {
                    Some(end) if depth < MAX_INLINE_DEPTH => {
                        let inner: String = chars[i + n..end].iter().collect();
                        let tag = if n == 2 { "strong" } else { "em" };
                        let _ = write!(out, "<{tag}>{}</{tag}>", inline(&inner, files, depth + 1));
                        i = end + n;
                    }
                    _ => {
                        out.extend(std::iter::repeat_n(c, run));
                        i += run;
                    }
                }
            }
            _ => {
                push_escaped(&mut out, c);
                i += 1;
            }
        }
    }
    out
}

// ---------------------------------------------------------------------------------------
// Tables of the page
// ---------------------------------------------------------------------------------------

/// A cell of a sortable table.
#[derive(Debug, Clone, PartialEq)]
enum Cell {
    Text(String),
    /// A value shown with `digits` decimals ("–" when not finite); sorted by its value.
    Num(f64, usize),
    /// A whole number.
    Int(u64),
    /// Shown as the text, sorted as the number (e.g. "straight" as +∞).
    Labelled(String, f64),
}

/// One sortable table of the page.
#[derive(Debug, Clone, PartialEq)]
struct SortableTable {
    id: &'static str,
    title: String,
    note: String,
    /// Header text and whether the column is numeric.
    headers: Vec<(&'static str, bool)>,
    rows: Vec<Vec<Cell>>,
}

/// A number with `digits` decimals, or "–" when undefined (as in `summary.md`).
fn num(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        "–".into()
    }
}

/// The sort key of a numeric cell: shortest round-trip exponent form, empty when undefined.
fn sort_key(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else if v.is_infinite() {
        let name = if v > 0.0 { "Infinity" } else { "-Infinity" };
        name.to_string()
    } else {
        format!("{v:e}")
    }
}

fn table_html(t: &SortableTable, out: &mut String) {
    let _ = writeln!(out, "<h3 id=\"{}\">{}</h3>", t.id, escape(&t.title));
    let _ = writeln!(out, "<p class=\"note\">{}</p>", t.note);
    if t.rows.is_empty() {
        let _ = writeln!(out, "<p>No data at the horizon.</p>");
    }
    let _ = write!(
        out,
        "<div class=\"scroll\"><table class=\"sortable\" id=\"table-{}\">\n<thead><tr>",
        t.id
    );
    for (h, numeric) in &t.headers {
        if *numeric {
            let _ = write!(
                out,
                "<th scope=\"col\" class=\"r\" data-type=\"num\" tabindex=\"0\">{}</th>",
                escape(h)
            );
        } else {
            let _ = write!(out, "<th scope=\"col\" tabindex=\"0\">{}</th>", escape(h));
        }
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for row in &t.rows {
        out.push_str("<tr>");
        for cell in row {
            match cell {
                Cell::Text(s) => {
                    let _ = write!(out, "<td>{}</td>", escape(s));
                }
                Cell::Num(v, d) => {
                    let _ = write!(
                        out,
                        "<td class=\"r\" data-v=\"{}\">{}</td>",
                        sort_key(*v),
                        num(*v, *d)
                    );
                }
                Cell::Int(v) => {
                    let _ = write!(out, "<td class=\"r\" data-v=\"{v}\">{v}</td>");
                }
                Cell::Labelled(s, v) => {
                    let _ = write!(
                        out,
                        "<td class=\"r\" data-v=\"{}\">{}</td>",
                        sort_key(*v),
                        escape(s)
                    );
                }
            }
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody>\n</table></div>\n");
}

/// A link to a file of the folder, if it is one of `files`, else its name in code.
fn file_link(name: &str, files: &[String]) -> String {
    if files.iter().any(|f| f == name) {
        format!(
            "<a href=\"{}\"><code>{}</code></a>",
            href(name),
            escape(name)
        )
    } else {
        format!("<code>{}</code>", escape(name))
    }
}

/// Wheel positions (classes) at the horizon, lowest mean Sd first.
fn wheel_positions(f: &Forecast, files: &[String]) -> SortableTable {
    let mut rows = Vec::new();
    if let Some(last) = f.last_snapshot() {
        let mut classes: Vec<(usize, f64)> = f
            .layout
            .wheel_classes
            .iter()
            .enumerate()
            .filter_map(|(c, _)| Some((c, f.wheel_measures.get(c)?.get(last)?.sd.mean)))
            .collect();
        // Undefined means last; ties by class index.
        classes.sort_by(|a, b| {
            (!a.1.is_finite())
                .cmp(&!b.1.is_finite())
                .then(a.1.total_cmp(&b.1))
                .then(a.0.cmp(&b.0))
        });
        for &(c, _) in classes.iter().take(TABLE_ROWS) {
            let info = &f.layout.wheel_classes[c];
            let m = &f.wheel_measures[c][last];
            let (fraction, days) = f.time_to_limit.get(c).map_or((f64::NAN, f64::NAN), |t| {
                (binomial_fraction(t.reached, t.wheels).0, t.days.p50)
            });
            rows.push(vec![
                Cell::Text(info.label.clone()),
                Cell::Text(info.vehicle_type.clone()),
                Cell::Num(m.sd.mean / MM, 2),
                Cell::Num(m.sd.sd / MM, 2),
                Cell::Num(m.sd.p05 / MM, 2),
                Cell::Num(m.sd.p95 / MM, 2),
                Cell::Num(m.sh.mean / MM, 2),
                Cell::Num(m.qr.mean / MM, 2),
                Cell::Num(m.radius_loss.mean / MM, 3),
                Cell::Int(m.sd.count),
                Cell::Num(100.0 * fraction, 1),
                Cell::Num(days, 0),
            ]);
        }
    }
    SortableTable {
        id: "worst-wheel-positions",
        title: "Worst wheel positions (lowest mean flange thickness Sd)".into(),
        note: format!(
            "Per wheel position (vehicle type / axle / side), pooled over the vehicles and the \
             samples; the worst {TABLE_ROWS} at most. All positions and snapshots: {}, {}.",
            file_link("measure_bands.csv", files),
            file_link("time_to_limit.csv", files)
        ),
        headers: vec![
            ("wheel position", false),
            ("vehicle type", false),
            ("Sd mean [mm]", true),
            ("Sd sd [mm]", true),
            ("Sd p05 [mm]", true),
            ("Sd p95 [mm]", true),
            ("Sh mean [mm]", true),
            ("qR mean [mm]", true),
            ("radius loss mean [mm]", true),
            ("wheels pooled", true),
            ("reaching a limit [%]", true),
            ("median time to limit [days]", true),
        ],
        rows,
    }
}

/// Single wheels (sample × vehicle × position) at the horizon, lowest Sd first.
fn worst_wheels(result: &PlanResult, f: &Forecast, files: &[String]) -> SortableTable {
    let layout = &result.layout;
    let mut rows = Vec::new();
    if let Some(last) = f.last_snapshot() {
        let mut found = Vec::new();
        for r in records_in_order(result) {
            let SampleOutcome::Done(out) = &r.outcome else {
                continue;
            };
            for m in out.wheel_measures.iter().filter(|m| m.snapshot == last) {
                if m.sd_m.is_finite() {
                    found.push((r.sample, m));
                }
            }
        }
        found.sort_by(|a, b| {
            a.1.sd_m
                .total_cmp(&b.1.sd_m)
                .then(a.0.cmp(&b.0))
                .then(a.1.vehicle.cmp(&b.1.vehicle))
                .then(a.1.class.cmp(&b.1.class))
        });
        for (sample, m) in found.into_iter().take(TABLE_ROWS) {
            let vehicle = layout
                .vehicles
                .get(m.vehicle)
                .map_or("?", |v| v.id.as_str());
            let class = layout
                .wheel_classes
                .get(m.class)
                .map_or("?", |c| c.label.as_str());
            rows.push(vec![
                Cell::Int(u64::from(sample)),
                Cell::Text(vehicle.to_string()),
                Cell::Text(class.to_string()),
                Cell::Num(m.distance_m / M_PER_KM, 0),
                Cell::Num(m.distance_since_turning_m / M_PER_KM, 0),
                Cell::Num(m.sd_m / MM, 2),
                Cell::Num(m.sh_m / MM, 2),
                Cell::Num(m.qr_m / MM, 2),
                Cell::Num(m.diameter_m / MM, 1),
                Cell::Num(m.radius_loss_m / MM, 3),
            ]);
        }
    }
    SortableTable {
        id: "worst-wheels",
        title: "Worst single wheels (lowest flange thickness Sd)".into(),
        note: format!(
            "One row per wheel of one vehicle in one sample; the worst {TABLE_ROWS} at most. \
             Every wheel and snapshot: {}.",
            file_link("wheel_measures.csv", files)
        ),
        headers: vec![
            ("sample", true),
            ("vehicle", false),
            ("wheel position", false),
            ("km", true),
            ("km since turning", true),
            ("Sd [mm]", true),
            ("Sh [mm]", true),
            ("qR [mm]", true),
            ("diameter [mm]", true),
            ("radius loss [mm]", true),
        ],
        rows,
    }
}

/// Rails at the horizon, highest median side wear first.
fn worst_rails(result: &PlanResult, f: &Forecast, files: &[String]) -> SortableTable {
    let mut rows = Vec::new();
    if let Some(last) = f.last_snapshot() {
        // Mean tonnage per rail at the horizon over the samples that did not fail.
        let mut tonnes = vec![(0.0_f64, 0_u64); f.layout.rails.len()];
        for r in records_in_order(result) {
            let SampleOutcome::Done(out) = &r.outcome else {
                continue;
            };
            for m in out.rail_measures.iter().filter(|m| m.snapshot == last) {
                if let Some(t) = tonnes.get_mut(m.rail) {
                    t.0 += m.tonnes;
                    t.1 += 1;
                }
            }
        }
        for r in f.rails_by_side_wear().into_iter().take(TABLE_ROWS) {
            let info = &f.layout.rails[r];
            let m = &f.rail_measures[r][last];
            let (sum, n) = tonnes.get(r).copied().unwrap_or((0.0, 0));
            let mgt = if n > 0 {
                sum / n as f64 / T_PER_MGT
            } else {
                f64::NAN
            };
            let radius = match info.min_radius_m {
                Some(v) => Cell::Num(v, 0),
                None => Cell::Labelled("straight".into(), f64::INFINITY),
            };
            rows.push(vec![
                Cell::Text(info.label.clone()),
                radius,
                Cell::Num(mgt, 3),
                Cell::Num(m.side.p50 / MM, 3),
                Cell::Num(m.side.p95 / MM, 3),
                Cell::Num(m.side.mean / MM, 3),
                Cell::Num(m.side.sd / MM, 3),
                Cell::Num(m.vertical.p50 / MM, 3),
                Cell::Num(m.wear_45.p50 / MM, 3),
                Cell::Num(m.worn_area.p50 / (MM * MM), 2),
            ]);
        }
    }
    SortableTable {
        id: "worst-rails",
        title: "Most worn rails (highest median side wear)".into(),
        note: format!(
            "Rail = section / track / side; spread over the samples; the worst {TABLE_ROWS} at \
             most. Every rail, sample and snapshot: {}.",
            file_link("rail_measures.csv", files)
        ),
        headers: vec![
            ("rail", false),
            ("min radius [m]", true),
            ("tonnage mean [MGt]", true),
            ("side wear p50 [mm]", true),
            ("side wear p95 [mm]", true),
            ("side wear mean [mm]", true),
            ("side wear sd [mm]", true),
            ("vertical wear p50 [mm]", true),
            ("45° wear p50 [mm]", true),
            ("worn area p50 [mm²]", true),
        ],
        rows,
    }
}

// ---------------------------------------------------------------------------------------
// The page
// ---------------------------------------------------------------------------------------

const STYLE: &str = "\
body{font-family:system-ui,\"Segoe UI\",Roboto,\"DejaVu Sans\",Arial,sans-serif;line-height:1.45;\
color:#1b1b1b;background:#fff;max-width:1200px;margin:0 auto;padding:0 1.5rem 3rem}
nav{position:sticky;top:0;z-index:1;background:#fff;border-bottom:1px solid #ccc;padding:.5rem 0}
nav a{margin-right:1.2rem}
[id]{scroll-margin-top:3rem}
a{color:#0b5394}
h1{font-size:1.6rem;margin-top:1.2rem}
h2{font-size:1.3rem;margin-top:2.2rem;border-bottom:1px solid #ddd;padding-bottom:.2rem}
h3{font-size:1.1rem;margin-top:1.6rem}
code{font-family:\"DejaVu Sans Mono\",Consolas,monospace;font-size:.9em;background:#f2f2f2;\
padding:0 .2em;border-radius:3px}
pre{background:#f2f2f2;padding:.5rem;overflow-x:auto}
.scroll{overflow-x:auto;margin:.4rem 0 1rem}
table{border-collapse:collapse;font-size:.88rem}
th,td{border:1px solid #ccc;padding:.2rem .5rem;vertical-align:top}
th{background:#eef1f5;text-align:left}
.r{text-align:right;font-variant-numeric:tabular-nums}
.c{text-align:center}
tbody tr:nth-child(even){background:#f8f9fa}
table.sortable th{cursor:pointer;user-select:none;white-space:nowrap}
table.sortable th:hover{background:#dde3ea}
table.sortable th[aria-sort=ascending]::after{content:\" \\25B2\"}
table.sortable th[aria-sort=descending]::after{content:\" \\25BC\"}
.note{color:#444;font-size:.9rem;margin:.2rem 0}
figure.plot{margin:1.5rem 0}
figure.plot svg{display:block;max-width:100%;height:auto;border:1px solid #e2e2e2}
figcaption{font-size:.9rem;color:#444;margin-bottom:.3rem}
";

/// Sorts a table by a clicked header: numbers by `data-v` (empty = undefined, always last),
/// text by its characters; ties keep the original order, so the result is deterministic.
const SCRIPT: &str = "\
(function () {
  function key(cell, numeric) {
    var v = cell.hasAttribute('data-v') ? cell.getAttribute('data-v') : cell.textContent;
    if (!numeric) { return v; }
    return v === '' ? NaN : parseFloat(v);
  }
  function sortBy(table, th, col) {
    var numeric = th.getAttribute('data-type') === 'num';
    var up = th.getAttribute('aria-sort') !== 'ascending';
    var heads = table.tHead.rows[0].cells;
    for (var h = 0; h < heads.length; h++) { heads[h].removeAttribute('aria-sort'); }
    th.setAttribute('aria-sort', up ? 'ascending' : 'descending');
    var body = table.tBodies[0];
    var rows = Array.prototype.slice.call(body.rows).map(function (r, i) {
      return { row: r, i: i, k: key(r.cells[col], numeric) };
    });
    rows.sort(function (a, b) {
      var x = a.k, y = b.k, c;
      if (numeric && isNaN(x) !== isNaN(y)) { return isNaN(x) ? 1 : -1; }
      if (numeric && isNaN(x)) { c = 0; } else { c = x < y ? -1 : (x > y ? 1 : 0); }
      return (up ? c : -c) || a.i - b.i;
    });
    rows.forEach(function (r) { body.appendChild(r.row); });
  }
  var tables = document.querySelectorAll('table.sortable');
  Array.prototype.forEach.call(tables, function (table) {
    var heads = table.tHead.rows[0].cells;
    Array.prototype.forEach.call(heads, function (th, col) {
      th.addEventListener('click', function () { sortBy(table, th, col); });
      th.addEventListener('keydown', function (e) {
        if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); sortBy(table, th, col); }
      });
    });
  });
})();
";

/// The SVG text of a plot ready to inline: no XML prologue, no `xmlns` attribute on the
/// root (HTML needs none), and `role="img"` with the file name as its label.
fn inline_svg(plot: &PlotSvg) -> String {
    let text = plot.svg.trim();
    let start = text.find("<svg").unwrap_or(0);
    let text = &text[start..];
    let Some(end) = text.find('>') else {
        return text.to_string();
    };
    let open = text[..end]
        .replace(" xmlns=\"http://www.w3.org/2000/svg\"", "")
        .replace(" xmlns:xlink=\"http://www.w3.org/1999/xlink\"", "");
    let open = open.trim_end_matches('/');
    let self_closing = text[..end].ends_with('/');
    format!(
        "{open} role=\"img\" aria-label=\"{}\"{}>{}",
        escape(&plot.name),
        if self_closing { "/" } else { "" },
        &text[end + 1..]
    )
}

/// The whole page. `summary_md` is the text of `summary.md`; `plots` the folder's SVG plots
/// in the order written; `files` every file of the folder (links are made only to these).
pub fn report_html(
    result: &PlanResult,
    forecast: &Forecast,
    summary_md: &str,
    plots: &[PlotSvg],
    files: &[String],
) -> String {
    let summary = markdown_html(summary_md, files, "s-");
    let title = summary
        .headings
        .iter()
        .find(|h| h.level == 1)
        .map_or_else(|| "Wear forecast".to_string(), |h| h.text.clone());
    let day = forecast
        .layout
        .snapshot_days
        .last()
        .copied()
        .unwrap_or(f64::NAN);
    let mut s = String::new();
    s.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    s.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    let _ = writeln!(s, "<title>{}</title>", escape(&title));
    s.push_str("<link rel=\"icon\" href=\"data:,\">\n");
    let _ = write!(s, "<style>\n{STYLE}</style>\n</head>\n<body>\n");
    s.push_str("<nav><a href=\"#summary\">Summary</a><a href=\"#plots\">Plots</a>");
    s.push_str("<a href=\"#tables\">Worst wheels and rails</a>");
    if let Some(h) = summary.headings.iter().find(|h| h.text == "Files") {
        let _ = write!(s, "<a href=\"#{}\">Files</a>", escape(&h.id));
    }
    s.push_str("</nav>\n");
    let _ = write!(s, "<section id=\"summary\">\n{}</section>\n", summary.html);
    let _ = writeln!(s, "<section id=\"plots\">\n<h2>Plots</h2>");
    if plots.is_empty() {
        s.push_str("<p>No plot was written (no data to draw).</p>\n");
    }
    for p in plots {
        let what = super::planner_summary::describe_file(&p.name);
        let _ = write!(
            s,
            "<figure class=\"plot\" id=\"plot-{}\">\n<figcaption>{}{}{}</figcaption>\n{}\n</figure>\n",
            escape(&slug(&p.name)),
            file_link(&p.name, files),
            if what.is_empty() { "" } else { " — " },
            escape(what.strip_prefix("plot: ").unwrap_or(what)),
            inline_svg(p)
        );
    }
    s.push_str("</section>\n");
    let _ = writeln!(
        s,
        "<section id=\"tables\">\n<h2>Worst wheels and rails at the horizon (day {})</h2>",
        num(day, 0)
    );
    s.push_str(
        "<p class=\"note\">Click a column header to sort by it (again to reverse); \
         undefined values (–) sort last.</p>\n",
    );
    for t in [
        wheel_positions(forecast, files),
        worst_wheels(result, forecast, files),
        worst_rails(result, forecast, files),
    ] {
        table_html(&t, &mut s);
    }
    s.push_str("</section>\n");
    let _ = write!(s, "<script>\n{SCRIPT}</script>\n</body>\n</html>\n");
    s
}
