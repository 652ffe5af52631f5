//! No crate's modules import each other in a cycle (`docs/ARCHITECTURE.md`,
//! invariants): in every crate of the workspace, the graph whose nodes are
//! the source files and whose edges are the `crate::`, `super::` and
//! `self::` paths a file names outside comments and its own test module
//! has no cycle. A submodule naming its parent is not an edge (a parent
//! and its children are one concept, `walls/` with `walls/pass.rs`).

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            if p.file_name().is_some_and(|n| n != "bin") {
                rust_files(&p, out);
            }
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// `walls/pass.rs` → `walls::pass`, `walls/mod.rs` → `walls`; `None` for
/// the crate root.
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> =
        rel.components().map(|c| c.as_os_str().to_string_lossy().into_owned()).collect();
    if parts.last().is_some_and(|l| l == "mod") {
        parts.pop();
    }
    (parts != ["lib"] && parts != ["main"] && !parts.is_empty()).then(|| parts.join("::"))
}

/// The longest known module a path starting at `from` names.
fn resolve(path: &[&str], from: &str, is_mod_rs: bool, known: &BTreeSet<String>) -> Option<String> {
    let here: Vec<&str> = from.split("::").collect();
    let mut parts: Vec<&str> = match path[0] {
        "crate" => Vec::new(),
        // A `mod.rs` is its directory's module: its `super` is the parent.
        "super" if is_mod_rs || here.len() > 1 => here[..here.len() - 1].to_vec(),
        "super" => Vec::new(),
        "self" => here.clone(),
        _ => return None,
    };
    parts.extend(&path[1..]);
    (1..=parts.len()).rev().map(|k| parts[..k].join("::")).find(|m| known.contains(m))
}

/// The module paths a line names: `crate::a::b`, and each member of
/// `crate::{a, b::c}`.
fn paths_in(line: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for start in ["crate::", "super::", "self::"] {
        let mut rest = line;
        while let Some(k) = rest.find(start) {
            let before = rest[..k].chars().last();
            let tail = &rest[k..];
            rest = &rest[k + start.len()..];
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                continue;
            }
            let head = start.trim_end_matches("::").to_string();
            let after = &tail[start.len()..];
            if let Some(group) = after.strip_prefix('{') {
                let inner = group.split('}').next().unwrap_or("");
                for member in inner.split(',') {
                    let segs: Vec<String> = std::iter::once(head.clone())
                        .chain(member.trim().split("::").map(str::to_string))
                        .filter(|s| !s.is_empty())
                        .collect();
                    out.push(segs);
                }
            } else {
                let segs: Vec<String> = std::iter::once(head)
                    .chain(
                        after
                            .split("::")
                            .map(|s| {
                                s.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect::<String>()
                            })
                            .take_while(|s| !s.is_empty()),
                    )
                    .collect();
                out.push(segs);
            }
        }
    }
    out
}

fn strongly_connected(edges: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    // Kosaraju: order by finish time, then collect on the reversed graph.
    fn visit(
        v: &str,
        e: &BTreeMap<String, BTreeSet<String>>,
        seen: &mut BTreeSet<String>,
        out: &mut Vec<String>,
    ) {
        if !seen.insert(v.to_string()) {
            return;
        }
        for w in e.get(v).into_iter().flatten() {
            visit(w, e, seen, out);
        }
        out.push(v.to_string());
    }
    let mut order = Vec::new();
    let mut seen = BTreeSet::new();
    for v in edges.keys() {
        visit(v, edges, &mut seen, &mut order);
    }
    let mut rev: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (a, bs) in edges {
        for b in bs {
            rev.entry(b.clone()).or_default().insert(a.clone());
        }
    }
    let mut seen = BTreeSet::new();
    let mut comps = Vec::new();
    for v in order.iter().rev() {
        let mut comp = Vec::new();
        visit(v, &rev, &mut seen, &mut comp);
        if comp.len() > 1 {
            comp.sort();
            comps.push(comp);
        }
    }
    comps
}

fn cycles_of(src: &Path) -> Vec<Vec<String>> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let mods: BTreeMap<String, PathBuf> =
        files.iter().filter_map(|f| Some((module_of(src, f)?, f.clone()))).collect();
    let known: BTreeSet<String> = mods.keys().cloned().collect();
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (m, f) in &mods {
        let text = fs::read_to_string(f).unwrap();
        let body = text.split("#[cfg(test)]\nmod tests").next().unwrap();
        let is_mod_rs = f.file_name().is_some_and(|n| n == "mod.rs");
        let out = edges.entry(m.clone()).or_default();
        for line in body.lines().filter(|l| !l.trim_start().starts_with("//")) {
            for p in paths_in(line) {
                let segs: Vec<&str> = p.iter().map(String::as_str).collect();
                if let Some(t) = resolve(&segs, m, is_mod_rs, &known) {
                    if t != *m && !m.starts_with(&format!("{t}::")) {
                        out.insert(t);
                    }
                }
            }
        }
    }
    strongly_connected(&edges)
}

#[test]
fn no_crate_has_a_cycle_between_its_modules() {
    let root = root();
    let mut srcs: Vec<PathBuf> =
        fs::read_dir(root.join("crates")).unwrap().map(|e| e.unwrap().path().join("src")).collect();
    srcs.push(root.join("xtask/src"));
    srcs.sort();
    let mut found = Vec::new();
    for src in srcs.iter().filter(|s| s.is_dir()) {
        for c in cycles_of(src) {
            found.push(format!("{}: {}", src.strip_prefix(&root).unwrap().display(), c.join(" → ")));
        }
    }
    assert!(found.is_empty(), "modules importing each other in a cycle:\n{}", found.join("\n"));
}

/// The check finds a cycle where there is one (two files naming each
/// other, one of them through a `use crate::{…}` group).
#[test]
fn the_check_sees_a_cycle() {
    let dir = std::env::temp_dir().join(format!("module-cycles-{}", std::process::id()));
    let src = dir.join("src");
    fs::create_dir_all(src.join("walls")).unwrap();
    fs::write(src.join("lib.rs"), "mod a;\nmod b;\nmod walls;\n").unwrap();
    fs::write(src.join("a.rs"), "use crate::{b::Thing, walls};\n").unwrap();
    fs::write(src.join("b.rs"), "// crate::a in a comment is no edge\npub fn f() { crate::a::g() }\n")
        .unwrap();
    fs::write(src.join("walls/mod.rs"), "mod pass;\nuse pass::Pass;\n").unwrap();
    fs::write(src.join("walls/pass.rs"), "use super::Wall;\n").unwrap();
    let c = cycles_of(&src);
    fs::remove_dir_all(&dir).unwrap();
    assert_eq!(c, vec![vec!["a".to_string(), "b".to_string()]]);
}
