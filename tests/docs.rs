//! The README's and docs/'s links and images resolve: every relative target is a file of the repository, and
//! every `#anchor` is a heading of the page it points into (GitHub's rule for a heading's anchor).

mod common;

use common::repo;
use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// The Markdown pages: the README and every page under docs/.
fn pages() -> Vec<PathBuf> {
    let root = repo();
    let mut pages = vec![root.join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .expect("docs/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    pages.extend(docs);
    pages
}

/// The targets of the page's links and images, `[text](target)`, outside code blocks and spans.
fn targets(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        // Code spans are not links.
        let plain: String = line
            .split('`')
            .enumerate()
            .filter(|(i, _)| i % 2 == 0)
            .map(|(_, s)| s)
            .collect::<Vec<_>>()
            .join(" ");
        let mut rest = plain.as_str();
        while let Some(k) = rest.find("](") {
            rest = &rest[k + 2..];
            if let Some(end) = rest.find(')') {
                found.push(rest[..end].trim().to_string());
                rest = &rest[end..];
            }
        }
    }
    found
}

/// GitHub's anchor of a heading: lower case, every character but letters, digits, spaces, hyphens and
/// underscores dropped, spaces made hyphens.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || matches!(c, ' ' | '-' | '_'))
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// The anchors of a page's headings (outside code blocks).
fn anchors(page: &Path) -> HashSet<String> {
    let text = std::fs::read_to_string(page).expect("page");
    let mut fenced = false;
    let mut set = HashSet::new();
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
        } else if !fenced && line.starts_with('#') {
            set.insert(anchor(line.trim_start_matches('#')));
        }
    }
    set
}

#[test]
fn links_and_images_resolve() {
    let mut broken = Vec::new();
    let mut checked = 0;
    for page in pages() {
        let text = std::fs::read_to_string(&page).expect("page");
        let dir = page.parent().expect("a folder");
        for target in targets(&text) {
            if target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            checked += 1;
            let (path, fragment) = match target.split_once('#') {
                Some((p, f)) => (p, Some(f)),
                None => (target.as_str(), None),
            };
            let file = if path.is_empty() {
                page.clone()
            } else {
                dir.join(path)
            };
            let name = page
                .strip_prefix(repo())
                .unwrap_or(&page)
                .display()
                .to_string();
            if !file.exists() {
                broken.push(format!("{name}: `{target}`: no such file"));
            } else if let Some(f) = fragment
                && file.extension().is_some_and(|e| e == "md")
                && !anchors(&file).contains(f)
            {
                broken.push(format!("{name}: `{target}`: no such heading"));
            }
        }
    }
    assert!(checked > 30, "the pages' links were found ({checked})");
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

#[test]
fn a_heading_has_githubs_anchor() {
    assert_eq!(
        anchor(" Trim and modes (`trim --modes`, `tests/modes.rs`)"),
        "trim-and-modes-trim---modes-testsmodesrs"
    );
    assert_eq!(
        anchor(" The optimizer (src/optim/)"),
        "the-optimizer-srcoptim"
    );
}
