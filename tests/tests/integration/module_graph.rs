//! The module graph of each crate is acyclic at every level: among the modules of one
//! folder (the crate root's top-level modules, `sim-host/src/dynamics/*`,
//! `controller/src/law/*`, `hil-shim/src/link/*`, …), a module may use a sibling only if
//! that sibling does not use it back, directly or through others. Read from the sources:
//! every `crate::…`, `super::…` and `self::…` path (in `use` lines, grouped or not, and in
//! code) is an edge from the module whose file holds it to the deepest module the path
//! names; an edge between two modules counts at the level where their paths part. A
//! module and its own descendants are one unit (a parent re-exports its children, a child
//! uses its parent's items). Catches an import cycle such as the controller's `input` ↔
//! `mode` (a telecommand naming a maneuver, a mode naming a telecommand), the simulator's
//! runner and report using each other's types, or a cycle inside one folder.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module's path below the crate root (`["dynamics", "plant"]`).
type ModPath = Vec<String>;

/// The module of each source file under `src` (`foo.rs`, `foo/mod.rs` are `foo`;
/// `foo/bar.rs` is `foo::bar`); `lib.rs` and `main.rs` are the root.
fn modules(src: &Path) -> BTreeMap<ModPath, Vec<PathBuf>> {
    let mut out: BTreeMap<ModPath, Vec<PathBuf>> = BTreeMap::new();
    let mut stack = vec![src.to_owned()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("source folder") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            let rel = path
                .strip_prefix(src)
                .expect("under src")
                .with_extension("");
            let mut parts: ModPath = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if matches!(
                parts.last().map(String::as_str),
                Some("mod" | "lib" | "main")
            ) {
                parts.pop();
            }
            out.entry(parts).or_default().push(path);
        }
    }
    out
}

/// Whether a file is test code (`tests.rs`, a `tests/` folder): it may use anything.
fn is_test(src: &Path, file: &Path) -> bool {
    file.strip_prefix(src)
        .expect("under src")
        .components()
        .any(|c| c.as_os_str() == "tests" || c.as_os_str() == "tests.rs")
}

/// A file's code without its test module (after `#[cfg(test)]` at the start of a line)
/// and without comments (doc links are not dependencies).
fn code_of(text: &str) -> String {
    text.split("\n#[cfg(test)]")
        .next()
        .unwrap_or_default()
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The paths a use tree starting at `rest` names, each as segments after the prefix:
/// `a::b::{c, d::{e, f}}` gives `a::b::c`, `a::b::d::e`, `a::b::d::f`.
fn expand(rest: &str) -> Vec<Vec<String>> {
    let mut segments = Vec::new();
    let mut s = rest;
    loop {
        let name: String = s
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if name.is_empty() {
            break;
        }
        s = &s[name.len()..];
        segments.push(name);
        match s.strip_prefix("::") {
            Some(next) => s = next,
            None => return vec![segments],
        }
    }
    let Some(group) = s.strip_prefix('{') else {
        return vec![segments];
    };
    // Split the group at top-level commas, up to its closing brace.
    let (mut depth, mut start, mut items) = (0usize, 0usize, Vec::new());
    for (i, c) in group.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => {
                items.push(&group[start..i]);
                break;
            }
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&group[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    for item in items {
        for tail in expand(item.trim()) {
            out.push(segments.iter().cloned().chain(tail).collect());
        }
    }
    out
}

/// The modules `module` names through `crate::`, `super::` and `self::` paths, each
/// resolved to the deepest known module along the path.
fn targets(module: &ModPath, code: &str, mods: &BTreeMap<ModPath, Vec<PathBuf>>) -> Vec<ModPath> {
    let mut out = Vec::new();
    for prefix in ["crate::", "super::", "self::"] {
        for (i, _) in code.match_indices(prefix) {
            let before = code[..i].chars().next_back();
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
                continue;
            }
            let base: ModPath = match prefix {
                "crate::" => Vec::new(),
                "super::" => module[..module.len().saturating_sub(1)].to_vec(),
                _ => module.clone(),
            };
            for tail in expand(&code[i + prefix.len()..]) {
                let mut path = base.clone();
                let mut deepest = base.clone();
                for seg in tail {
                    path.push(seg);
                    if mods.contains_key(&path) {
                        deepest = path.clone();
                    }
                }
                out.push(deepest);
            }
        }
    }
    out
}

/// For each folder level (keyed by its module path), the graph among its child modules:
/// an edge a → b when something in a (or below it) names something in b (or below it).
fn graphs(src: &Path) -> BTreeMap<ModPath, BTreeMap<String, BTreeSet<String>>> {
    let mods = modules(src);
    let mut levels: BTreeMap<ModPath, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for (module, files) in &mods {
        if let Some((last, parent)) = module.split_last() {
            levels
                .entry(parent.to_vec())
                .or_default()
                .entry(last.clone())
                .or_default();
        }
        for file in files.iter().filter(|f| !is_test(src, f)) {
            let code = code_of(&std::fs::read_to_string(file).expect("source"));
            for target in targets(module, &code, &mods) {
                let common = module
                    .iter()
                    .zip(&target)
                    .take_while(|(a, b)| a == b)
                    .count();
                // One is the other's ancestor (or itself): the same unit.
                if common == module.len() || common == target.len() {
                    continue;
                }
                levels
                    .entry(module[..common].to_vec())
                    .or_default()
                    .entry(module[common].clone())
                    .or_default()
                    .insert(target[common].clone());
            }
        }
    }
    levels
}

/// Every cycle found by depth-first search, each as a path `a → b → … → a`.
fn cycles(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<String> {
    fn visit(
        node: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
        found: &mut Vec<String>,
    ) {
        if let Some(at) = path.iter().position(|n| n == node) {
            let mut cycle = path[at..].to_vec();
            cycle.push(node.to_owned());
            found.push(cycle.join(" → "));
            return;
        }
        if done.contains(node) {
            return;
        }
        path.push(node.to_owned());
        for next in graph.get(node).into_iter().flatten() {
            visit(next, graph, path, done, found);
        }
        path.pop();
        done.insert(node.to_owned());
    }
    let (mut done, mut found) = (BTreeSet::new(), Vec::new());
    for node in graph.keys() {
        visit(node, graph, &mut Vec::new(), &mut done, &mut found);
    }
    found
}

/// No crate of the workspace has an import cycle among the modules of any folder.
#[test]
fn module_graphs_are_acyclic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut all = Vec::new();
    for (krate, nested) in [
        ("controller", "law"),
        ("sim-host", "dynamics"),
        ("hil-shim", "link"),
    ] {
        let levels = graphs(&root.join(krate).join("src"));
        assert!(levels[&Vec::new()].len() >= 2, "{krate}: modules found");
        let folder = levels
            .get(&vec![nested.to_owned()])
            .unwrap_or_else(|| panic!("{krate}: the {nested}/ folder's modules found"));
        assert!(folder.len() >= 2, "{krate}: {nested}/ has {folder:?}");
        for (level, graph) in &levels {
            let at = if level.is_empty() {
                String::from("crate")
            } else {
                level.join("::")
            };
            all.extend(
                cycles(graph)
                    .into_iter()
                    .map(|c| format!("{krate} ({at}): {c}")),
            );
        }
    }
    assert!(all.is_empty(), "import cycles:\n{}", all.join("\n"));
}

/// The check finds a planted cycle (a ↔ b) and passes a chain (a → b → c).
#[test]
fn a_planted_cycle_is_found() {
    let graph = |pairs: &[(&str, &str)]| {
        let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for (a, b) in pairs {
            g.entry((*a).to_owned())
                .or_default()
                .insert((*b).to_owned());
            g.entry((*b).to_owned()).or_default();
        }
        g
    };
    assert_eq!(cycles(&graph(&[("a", "b"), ("b", "a")])), ["a → b → a"]);
    assert!(cycles(&graph(&[("a", "b"), ("b", "c")])).is_empty());
}

/// Grouped and nested imports are read as every path they name, so a cycle hidden in
/// `use crate::{a, b::{c, d}}` is seen.
#[test]
fn grouped_imports_name_every_path() {
    let names = |s: &str| {
        expand(s)
            .into_iter()
            .map(|p| p.join("::"))
            .collect::<Vec<_>>()
    };
    assert_eq!(names("a::b::C;"), ["a::b::C"]);
    assert_eq!(
        names("{a, b::{c, d::E}, f::g};"),
        ["a", "b::c", "b::d::E", "f::g"]
    );
}
