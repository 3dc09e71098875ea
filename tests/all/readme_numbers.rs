//! The README's numbers come from the results pages: every decimal number in a section of
//! README.md (outside code) appears in one of the `docs/results/` pages that section links,
//! so a number retyped by hand and left behind when a study is rerun fails here, naming the
//! number and the section. The README stays short (at most 200 lines); the long form is the
//! manual.

use std::collections::BTreeSet;
use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// A README section: its heading, its prose (code removed) and the results pages it links.
struct Section {
    heading: String,
    prose: String,
    pages: BTreeSet<String>,
}

/// Drops fenced blocks and inline code spans.
fn without_code(text: &str) -> String {
    let mut out = String::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        let mut in_code = false;
        for c in line.chars() {
            if c == '`' {
                in_code = !in_code;
            } else if !in_code {
                out.push(c);
            }
        }
        out.push('\n');
    }
    out
}

/// The results pages a text links (`docs/results/NAME.md`, anchors dropped).
fn linked_pages(text: &str) -> BTreeSet<String> {
    let mut pages = BTreeSet::new();
    let mut rest = text;
    while let Some(i) = rest.find("docs/results/") {
        let tail = &rest[i..];
        let end = tail
            .find(|c: char| c == ')' || c == '#' || c.is_whitespace())
            .unwrap_or(tail.len());
        let link = &tail[..end];
        if link.ends_with(".md") {
            pages.insert(link.to_string());
        }
        rest = &tail[end..];
    }
    pages
}

fn sections(readme: &str) -> Vec<Section> {
    let mut out = Vec::new();
    let mut heading = String::from("(top)");
    let mut body = String::new();
    let flush = |heading: &str, body: &str, out: &mut Vec<Section>| {
        out.push(Section {
            heading: heading.to_string(),
            prose: without_code(body),
            pages: linked_pages(body),
        });
    };
    for line in readme.lines() {
        if let Some(h) = line.strip_prefix("## ") {
            flush(&heading, &body, &mut out);
            heading = h.to_string();
            body.clear();
        } else {
            body.push_str(line);
            body.push('\n');
        }
    }
    flush(&heading, &body, &mut out);
    out
}

/// Decimal numbers (`0.375`, `1.65`), not version strings (`3.17.0`) or parts of names.
fn decimals(text: &str) -> Vec<String> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let starts = chars[i].is_ascii_digit()
            && (i == 0
                || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '.' || chars[i - 1] == '_'));
        if !starts {
            i += 1;
            continue;
        }
        let mut j = i;
        let mut dots = 0;
        while j < chars.len()
            && (chars[j].is_ascii_digit()
                || (chars[j] == '.' && j + 1 < chars.len() && chars[j + 1].is_ascii_digit()))
        {
            dots += (chars[j] == '.') as usize;
            j += 1;
        }
        let word_follows = j < chars.len() && (chars[j].is_alphabetic() || chars[j] == '_');
        if dots == 1 && !word_follows {
            out.push(chars[i..j].iter().collect());
        }
        i = j.max(i + 1);
    }
    out
}

/// Whether `number` is one of `page`'s numbers, as a value (`0.020` is the page's `0.02`;
/// a page's numbers include those inside names, `legs1.5`).
fn occurs(page: &str, number: &str) -> bool {
    let value: f64 = number.parse().expect("a decimal");
    page.split(|c: char| !c.is_ascii_digit() && c != '.')
        .filter_map(|w| w.trim_matches('.').parse::<f64>().ok())
        .any(|n| n == value)
}

/// `mean ± half-width` pairs as values (`0.109 ± 0.0065`): a README interval must be one of
/// its pages' intervals, not two numbers found apart.
fn intervals(text: &str) -> Vec<(f64, f64)> {
    let number = |s: &str| -> Option<(f64, usize)> {
        let s2 = s.trim_start_matches(['+', '-', '−']);
        let skipped = s.len() - s2.len();
        let end = s2
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(s2.len());
        let digits = s2[..end].trim_end_matches('.');
        digits.parse().ok().map(|v| (v, skipped + digits.len()))
    };
    let mut out = Vec::new();
    for (at, _) in text.match_indices('±') {
        let before = text[..at].trim_end();
        let start = before
            .rfind(|c: char| !(c.is_ascii_digit() || c == '.'))
            .map_or(0, |i| {
                i + before[i..].chars().next().map_or(1, char::len_utf8)
            });
        let after = text[at + '±'.len_utf8()..].trim_start();
        if let (Some((a, _)), Some((b, _))) = (number(&before[start..]), number(after)) {
            out.push((a, b));
        }
    }
    out
}

#[test]
fn every_readme_number_is_on_a_results_page_its_section_links() {
    let readme = std::fs::read_to_string(Path::new(ROOT).join("README.md")).unwrap();
    let lines = readme.lines().count();
    assert!(
        lines <= 200,
        "README.md has {lines} lines; at most 200 (the long form is docs/manual.md)"
    );
    let mut missing = Vec::new();
    for section in sections(&readme) {
        let texts: Vec<(String, String)> = section
            .pages
            .iter()
            .map(|p| {
                let text = std::fs::read_to_string(Path::new(ROOT).join(p)).unwrap_or_else(|e| {
                    panic!("README.md, section `{}`: {p}: {e}", section.heading)
                });
                (p.clone(), text)
            })
            .collect();
        for (a, b) in intervals(&section.prose) {
            if !texts.iter().any(|(_, t)| intervals(t).contains(&(a, b))) {
                missing.push(format!(
                    "`{}`: {a} ± {b} (pages: {:?})",
                    section.heading, section.pages
                ));
            }
        }
        for number in decimals(&section.prose) {
            if !texts.iter().any(|(_, t)| occurs(t, &number)) {
                missing.push(format!(
                    "`{}`: {number} (pages: {:?})",
                    section.heading, section.pages
                ));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "README.md numbers found on none of their section's results pages:\n{}",
        missing.join("\n")
    );
}

#[test]
fn the_number_check_reads_numbers_as_written() {
    assert_eq!(
        decimals(&without_code(
            "MPC 0.375 ± 0.020 at N = 2, 1.65×, v3.17.0, x1.5y, `0.9` and 12 %"
        )),
        ["0.375", "0.020", "1.65"]
    );
    assert!(occurs("| 0.375 ± 0.02 |", "0.020"));
    assert!(!occurs("0.3751", "0.375"));
    assert!(!occurs("10.375", "0.375"));
    assert!(occurs("ends at 0.375.", "0.375"));
    assert!(!occurs("0.375", "0.38"));
    assert!(occurs("legs1.5_mpc", "1.5"));
    assert_eq!(
        intervals("cost 0.109 ± 0.0065, −0.0558 ± 0.006 and 1 ± 0.0014"),
        [(0.109, 0.0065), (0.0558, 0.006), (1.0, 0.0014)]
    );
    assert!(!intervals("| 0.119 ± 0.01 | 0.109 |").contains(&(0.119, 0.0065)));
    let s = sections("## a\nsee [p](docs/results/x.md#t) and `0.5`\n## b\n1.5\n");
    assert_eq!(s[1].pages.iter().collect::<Vec<_>>(), ["docs/results/x.md"]);
    assert_eq!(decimals(&s[1].prose), Vec::<String>::new());
    assert_eq!(decimals(&s[2].prose), ["1.5"]);
}
