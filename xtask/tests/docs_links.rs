//! Every relative link of the repository's Markdown resolves: the target
//! file exists and, where the link names a heading (`file.md#anchor`),
//! that heading exists under GitHub's anchor rule. Every `docs/….md` path
//! that a source file or data file mentions exists too, so that moving a
//! page cannot leave a dangling reference in a comment or an error message.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").canonicalize().unwrap()
}

/// Files under `dir` (recursively) whose name ends with one of `exts`,
/// skipping build output and hidden folders.
fn files(dir: &Path, exts: &[&str], out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if p.is_dir() {
            if !name.starts_with('.') && name != "target" {
                files(&p, exts, out);
            }
        } else if exts.iter().any(|x| name.ends_with(x)) {
            out.push(p);
        }
    }
}

/// GitHub's anchor of a heading: lower case, letters, digits, `-` and `_`
/// kept, spaces to `-`, everything else dropped.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

fn anchors(text: &str) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    let mut in_code = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            in_code = !in_code;
        }
        if in_code {
            continue;
        }
        if let Some(h) = line.strip_prefix('#') {
            let a = anchor(h.trim_start_matches('#'));
            // Repeated headings get -1, -2, ... as on GitHub.
            let mut k = 0;
            let mut name = a.clone();
            while seen.contains(&name) {
                k += 1;
                name = format!("{a}-{k}");
            }
            seen.insert(name);
        }
    }
    seen
}

/// The targets of `](target)` links outside code blocks and spans.
fn links(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_code = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            in_code = !in_code;
            continue;
        }
        if in_code {
            continue;
        }
        let mut rest = line;
        while let Some(i) = rest.find("](") {
            let after = &rest[i + 2..];
            let Some(j) = after.find(')') else { break };
            let before_ticks = rest[..i].matches('`').count();
            if before_ticks % 2 == 0 {
                out.push(after[..j].to_string());
            }
            rest = &after[j..];
        }
    }
    out
}

#[test]
fn every_relative_markdown_link_resolves() {
    let root = repo();
    let mut mds = Vec::new();
    files(&root, &[".md"], &mut mds);
    assert!(mds.len() > 20, "{} Markdown files found", mds.len());
    let mut broken = Vec::new();
    for md in &mds {
        let text = std::fs::read_to_string(md).unwrap();
        for t in links(&text) {
            if t.contains("://") || t.starts_with("mailto:") {
                continue;
            }
            let (path, frag) = t.split_once('#').unwrap_or((t.as_str(), ""));
            let target = if path.is_empty() { md.clone() } else { md.parent().unwrap().join(path) };
            let rel = md.strip_prefix(&root).unwrap().display().to_string();
            if !target.exists() {
                broken.push(format!("{rel}: {t} (no such file)"));
                continue;
            }
            if !frag.is_empty() && target.extension().is_some_and(|e| e == "md") {
                let have = anchors(&std::fs::read_to_string(&target).unwrap());
                if !have.contains(frag) {
                    broken.push(format!("{rel}: {t} (no such heading)"));
                }
            }
        }
    }
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

#[test]
fn every_docs_path_named_in_sources_exists() {
    let root = repo();
    let mut srcs = Vec::new();
    for dir in ["crates", "xtask", "tests", "examples", "data", "bench", "schemas"] {
        files(&root.join(dir), &[".rs", ".json", ".toml", ".sh", ".md"], &mut srcs);
    }
    let mut missing = BTreeSet::new();
    for f in &srcs {
        let text = std::fs::read_to_string(f).unwrap();
        let mut rest = text.as_str();
        while let Some(i) = rest.find("docs/") {
            let tail = &rest[i..];
            let end = tail.find(|c: char| !(c.is_alphanumeric() || "/._-".contains(c))).unwrap_or(tail.len());
            let p = tail[..end].trim_end_matches('.');
            let prefixed = i > 0 && rest[..i].ends_with(|c: char| c.is_alphanumeric() || c == '/');
            if p.ends_with(".md") && !prefixed && !root.join(p).exists() {
                missing.insert(format!("{}: {p}", f.strip_prefix(&root).unwrap().display()));
            }
            rest = &tail[end.max(5)..];
        }
    }
    assert!(
        missing.is_empty(),
        "docs paths that do not exist:\n{}",
        missing.into_iter().collect::<Vec<_>>().join("\n")
    );
}

#[test]
fn the_anchor_rule_matches_github() {
    assert_eq!(anchor(" Cache, resume, batch"), "cache-resume-batch");
    assert_eq!(
        anchor("Saturated responses (the block stands: 90°)"),
        "saturated-responses-the-block-stands-90"
    );
    assert_eq!(anchor("On the engine: one run per candidate"), "on-the-engine-one-run-per-candidate");
    assert_eq!(anchor("`cargo xtask calibrate`: the pipeline"), "cargo-xtask-calibrate-the-pipeline");
}
