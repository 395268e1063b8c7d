//! `report.md`, the self-contained `report.html` (figures inline, base64) and
//! `claims.json` of a reproduction.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};

use super::{Claim, ItemReport, Kind, Verdict};
use crate::output::folder::write_json;

/// Standard base64 (RFC 4648, with padding) of `bytes`.
fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ABC[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Escape `|` for a markdown table cell.
fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

/// Escape text for HTML.
fn html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The inline markdown this module writes (`**strong**`, `*em*`, `` `code` ``) as
/// HTML, the text escaped.
fn inline(s: &str) -> String {
    let text = html(s);
    let mut out = String::with_capacity(text.len());
    let mut open = [false; 3];
    let mut rest = text.as_str();
    let mut prev: Option<char> = None;
    while let Some(c) = rest.chars().next() {
        let next = rest[c.len_utf8()..].chars().next();
        // `*` opens emphasis only at a word's start (F*, u* stay as they are).
        let em_opens = prev.is_none_or(|p| p.is_whitespace() || p == '(')
            && next.is_some_and(char::is_alphanumeric);
        let (tag, len, k) = if rest.starts_with("**") {
            ("strong", 2, 0)
        } else if c == '`' {
            ("code", 1, 1)
        } else if c == '*' && !open[1] && (open[2] || em_opens) {
            ("em", 1, 2)
        } else {
            out.push(c);
            prev = Some(c);
            rest = &rest[c.len_utf8()..];
            continue;
        };
        prev = Some(c);
        // Inside code only the closing backtick counts.
        if open[1] && k != 1 {
            out.push_str(&rest[..len]);
        } else {
            out += &format!("<{}{tag}>", if open[k] { "/" } else { "" });
            open[k] = !open[k];
        }
        rest = &rest[len..];
    }
    out
}

/// The claims table of `claims` in markdown.
fn claims_md(claims: &[&Claim]) -> String {
    let mut t = String::from(
        "| | kind | claim | paper | the measure on the paper's curve | sscc | definition | tolerance from |\n|---|---|---|---|---|---|---|---|\n",
    );
    for c in claims {
        let _ = writeln!(
            t,
            "| {} | {} | **{}** {} | {} | {} | {} | {} | {} |",
            c.verdict.mark(),
            c.kind.name(),
            c.id,
            cell(&c.statement),
            cell(&c.paper),
            cell(c.paper_curve.as_deref().unwrap_or("–")),
            cell(&c.sscc),
            cell(&c.definition),
            cell(&c.tolerance)
        );
    }
    t
}

/// A markdown table as HTML (the simple tables this module writes), cells rendered.
fn table_html(md: &str) -> String {
    let mut out = String::from("<table>\n");
    for (k, line) in md.lines().enumerate() {
        if k == 1 {
            continue;
        }
        let tag = if k == 0 { "th" } else { "td" };
        out += "<tr>";
        let row = line.trim().trim_start_matches('|').trim_end_matches('|');
        let mut cells = Vec::new();
        let mut current = String::new();
        let mut chars = row.chars().peekable();
        while let Some(c) = chars.next() {
            match c {
                '\\' if chars.peek() == Some(&'|') => {
                    current.push('|');
                    chars.next();
                }
                '|' => cells.push(std::mem::take(&mut current)),
                _ => current.push(c),
            }
        }
        cells.push(current);
        for c in cells {
            let _ = write!(out, "<{tag}>{}</{tag}>", inline(c.trim()));
        }
        out += "</tr>\n";
    }
    out + "</table>\n"
}

/// The headline: validation claims held of those judged, and the rest counted apart.
fn headline(claims: &[&Claim]) -> String {
    let of = |k: Kind| claims.iter().filter(|c| c.kind == k).count();
    let validation: Vec<&&Claim> = claims
        .iter()
        .filter(|c| c.kind == Kind::Validation)
        .collect();
    let count = |v: Verdict| validation.iter().filter(|c| c.verdict == v).count();
    let judged = count(Verdict::Holds) + count(Verdict::Fails) + count(Verdict::Unresolved);
    format!(
        "**Validation: {} of {judged} claims hold** ({} fail, {} unresolved within two standard errors over seeds; {} more are measures that do not give the paper's number on the paper's own curve, shown and not counted). Apart: {} calibrations (inputs chosen to match the paper, shown), {} paper-internal contradictions (both readings shown), {} beyond the paper.",
        count(Verdict::Holds),
        count(Verdict::Fails),
        count(Verdict::Unresolved),
        count(Verdict::Shown),
        of(Kind::Calibration),
        of(Kind::PaperInternal),
        of(Kind::Beyond)
    )
}

/// Write `report.md`, `report.html` and `claims.json` for `items` into `out`; `header`
/// (markdown: command, commit, times) opens the report after its headline.
pub fn write_report(out: &Path, items: &[ItemReport], header: &str) -> Result<()> {
    let claims: Vec<&Claim> = items.iter().flat_map(|i| &i.claims).collect();
    write_json(&out.join("claims.json"), &claims)?;
    let mut md = format!(
        "# Reproduction of the paper\n\n{}\n\n{header}\n\n",
        headline(&claims)
    );
    for item in items.iter().filter(|i| !i.summary.is_empty()) {
        md += "## The paper's numbers against sscc, per sample\n\n";
        md += "Air entry is the onset of the rise of σs (the paper: \"when air enters, the suction stress increases\"); a and b are fitted to every drying state, unweighted (Table 1 below gives the other protocols); ± is the spread over seeds.\n\n";
        md += &item.summary;
        md += "\n";
    }
    let failing: Vec<&Claim> = claims
        .iter()
        .copied()
        .filter(|c| c.kind == Kind::Validation && c.verdict == Verdict::Fails)
        .collect();
    if !failing.is_empty() {
        md += "## Validation claims that fail\n\n";
        md += &claims_md(&failing);
        md += "\n";
    }
    for (kind, title) in [
        (
            Kind::Calibration,
            "Calibrations: inputs chosen to match the paper",
        ),
        (Kind::PaperInternal, "Where the paper contradicts itself"),
    ] {
        let these: Vec<&Claim> = claims.iter().copied().filter(|c| c.kind == kind).collect();
        if !these.is_empty() {
            let _ = write!(md, "## {title}\n\n{}\n", claims_md(&these));
        }
    }
    md += "## Time\n\n| item | its own work (s) | its sample paths, summed (s) |\n|---|---|---|\n";
    for item in items {
        let _ = writeln!(
            md,
            "| {} | {:.1} | {:.1} |",
            item.item.id(),
            item.seconds,
            item.run_seconds
        );
    }
    md += "\nThe sample paths of all the items run side by side before the first item that needs them; a path used by several items counts in each.\n\n";
    for item in items {
        let _ = write!(md, "## {}\n\n*Paper:* {}\n\n", item.title, item.caption);
        for s in &item.statements {
            let _ = writeln!(md, "> {s}\n");
        }
        for f in &item.figures {
            let _ = writeln!(md, "![{f}]({f}.png)\n");
        }
        if !item.table.is_empty() {
            let _ = writeln!(md, "{}", item.table);
        }
        let these: Vec<&Claim> = item.claims.iter().collect();
        if !these.is_empty() {
            let _ = writeln!(md, "{}", claims_md(&these));
        }
        for n in &item.notes {
            let _ = writeln!(md, "{n}\n");
        }
        let _ = writeln!(
            md,
            "Data: {}. Time: {:.1} s (its sample paths: {:.1} s, summed).\n",
            item.data.join(", "),
            item.seconds,
            item.run_seconds
        );
    }
    std::fs::write(out.join("report.md"), &md).context("writing report.md")?;
    std::fs::write(out.join("report.html"), html_page(out, &md)?).context("writing report.html")
}

/// The report's markdown `md` as a self-contained HTML page: headings, paragraphs,
/// quotes, tables and the figures inline (base64 PNG from `out`).
fn html_page(out: &Path, md: &str) -> Result<String> {
    let mut body = String::new();
    let mut table = String::new();
    for block in md.split("\n\n") {
        let block = block.trim_matches('\n');
        if block.is_empty() {
            continue;
        }
        if block.starts_with('|') {
            table.clear();
            table += block;
            body += &table_html(&table);
        } else if let Some(h) = block.strip_prefix("# ") {
            let _ = writeln!(body, "<h1>{}</h1>", inline(h));
        } else if let Some(h) = block.strip_prefix("## ") {
            let _ = writeln!(body, "<h2>{}</h2>", inline(h));
        } else if let Some(q) = block.strip_prefix("> ") {
            let _ = writeln!(body, "<blockquote>{}</blockquote>", inline(q));
        } else if let Some(f) = block
            .strip_prefix("![")
            .and_then(|r| r.split_once("]("))
            .map(|(stem, _)| stem)
        {
            let png = std::fs::read(out.join(format!("{f}.png")))
                .with_context(|| format!("reading {f}.png"))?;
            let _ = writeln!(
                body,
                "<figure><img alt=\"{f}\" src=\"data:image/png;base64,{}\"><figcaption>{f} (also {f}.svg)</figcaption></figure>",
                base64(&png)
            );
        } else {
            let _ = writeln!(body, "<p>{}</p>", inline(block));
        }
    }
    Ok(format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>sscc: reproduction of the paper</title>\n<style>body{{font-family:sans-serif;max-width:80em;margin:auto;padding:0 1em;overflow-wrap:break-word}}table{{border-collapse:collapse;margin:1em 0}}td,th{{border:1px solid #ccc;padding:3px 6px;vertical-align:top;font-size:0.9em}}img{{max-width:100%}}blockquote{{color:#444}}code{{white-space:normal}}</style></head>\n<body>\n{body}</body></html>\n"
    ))
}

#[cfg(test)]
mod tests {
    use super::{base64, inline, table_html};

    #[test]
    fn inline_markdown_renders() {
        assert_eq!(
            inline("**fig2-jump** a `sscc run` *x* < y"),
            "<strong>fig2-jump</strong> a <code>sscc run</code> <em>x</em> &lt; y"
        );
        // No emphasis inside code; an escaped bar stays in its cell.
        assert_eq!(inline("`a*b`"), "<code>a*b</code>");
        assert_eq!(inline("F* = 1, u* → ∞"), "F* = 1, u* → ∞");
        assert_eq!(
            table_html("| a | b |\n|---|---|\n| x \\| y | **z** |\n"),
            "<table>\n<tr><th>a</th><th>b</th></tr>\n<tr><td>x | y</td><td><strong>z</strong></td></tr>\n</table>\n"
        );
    }

    #[test]
    fn base64_matches_rfc_4648() {
        // RFC 4648 §10 test vectors.
        for (text, code) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(text.as_bytes()), code, "{text}");
        }
    }
}
