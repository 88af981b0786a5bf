//! Every relative link in README.md and docs/*.md leads to a file that exists, and every
//! repository path the docs name in code spans (`crates/…`, `docs/…`, `benches/…`, `.ci/…`)
//! exists: docs that point at moved or deleted files fail here. Paths under a rooted entry of
//! `.gitignore` (made by a tool, like the benchmark's virtual environment) are not looked for:
//! a fresh clone has none of them.

use std::path::{Path, PathBuf};

fn repository() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

/// The markdown files checked: README.md and every docs/*.md.
fn documents(root: &Path) -> Vec<PathBuf> {
    let mut files = vec![root.join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    files
}

/// The targets of inline links `](target)` that are neither web addresses nor anchors.
fn relative_links(text: &str) -> Vec<String> {
    let mut links = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find("](") {
        rest = &rest[at + 2..];
        let Some(end) = rest.find(')') else { break };
        let target = rest[..end].split_whitespace().next().unwrap_or("");
        let external = ["http://", "https://", "mailto:", "#"].iter().any(|p| target.starts_with(p));
        if !target.is_empty() && !external {
            links.push(target.split('#').next().unwrap().to_string());
        }
    }
    links
}

/// Code spans that name a repository path: they start with one of the repository's top-level
/// folders and hold no placeholder or space.
fn named_paths(text: &str) -> Vec<String> {
    const ROOTS: [&str; 4] = ["crates/", "docs/", "benches/", ".ci/"];
    text.split('`')
        .skip(1)
        .step_by(2)
        .filter(|span| ROOTS.iter().any(|root| span.starts_with(root)))
        .filter(|span| !span.contains(|c: char| c.is_whitespace() || "<>*{}…$|".contains(c)))
        .map(|span| span.trim_end_matches([':', ',', '.']).to_string())
        .collect()
}

/// The rooted entries of `.gitignore` (`/benches/.venv` → `benches/.venv`).
fn ignored_roots(root: &Path) -> Vec<String> {
    let ignore = std::fs::read_to_string(root.join(".gitignore")).unwrap_or_default();
    ignore.lines().filter_map(|line| line.trim().strip_prefix('/')).map(str::to_string).collect()
}

#[test]
fn every_relative_link_and_named_path_in_the_docs_exists() {
    let root = repository();
    let ignored = ignored_roots(&root);
    let mut missing = Vec::new();
    let mut checked = 0;
    for document in documents(&root) {
        let text = std::fs::read_to_string(&document).unwrap();
        let folder = document.parent().unwrap();
        let name = document.strip_prefix(&root).unwrap().display().to_string();
        for link in relative_links(&text) {
            checked += 1;
            if !folder.join(&link).exists() {
                missing.push(format!("{name}: link {link}"));
            }
        }
        for path in named_paths(&text) {
            if ignored.iter().any(|entry| path.starts_with(entry.as_str())) {
                continue;
            }
            checked += 1;
            if !root.join(&path).exists() {
                missing.push(format!("{name}: path {path}"));
            }
        }
    }
    assert!(checked > 20, "only {checked} links and paths found: is the parser broken?");
    assert!(missing.is_empty(), "{} missing:\n{}", missing.len(), missing.join("\n"));
}

#[test]
fn the_parsers_find_links_and_paths() {
    let text = "see [bake](bake.md#method), [web](https://x.org), `crates/tests/src/lib.rs`, `cargo run`, `crates/<name>`";
    assert_eq!(relative_links(text), ["bake.md"]);
    assert_eq!(named_paths(text), ["crates/tests/src/lib.rs"]);
}
