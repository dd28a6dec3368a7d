//! The module graph of each crate is acyclic: a module may use another only if that one
//! does not use it back, directly or through others. Read from the sources: every
//! `crate::name` path (in `use` lines and in code) of a top-level module's files is an
//! edge from that module to `name`. Catches an import cycle such as the controller's
//! `input` ↔ `mode` (a telecommand naming a maneuver, a mode naming a telecommand) or the
//! simulator's runner and report using each other's types.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Top-level module of each source file under `src` (`foo.rs` and `foo/…` are `foo`).
fn modules(src: &Path) -> BTreeMap<String, Vec<PathBuf>> {
    let mut out: BTreeMap<String, Vec<PathBuf>> = BTreeMap::new();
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
            let rel = path.strip_prefix(src).expect("under src");
            let first = rel.components().next().expect("a component");
            let name = first
                .as_os_str()
                .to_string_lossy()
                .trim_end_matches(".rs")
                .to_owned();
            if name != "lib" && name != "main" {
                out.entry(name).or_default().push(path);
            }
        }
    }
    out
}

/// The modules each module names through `crate::` paths (itself excluded), keeping
/// only names that are modules of the crate. Test code (`tests.rs`, `tests/` folders)
/// may use anything and is left out.
fn edges(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mods = modules(src);
    let mut graph = BTreeMap::new();
    for (name, files) in &mods {
        let mut used = BTreeSet::new();
        for file in files {
            let is_test = file
                .strip_prefix(src)
                .expect("under src")
                .components()
                .any(|c| c.as_os_str() == "tests" || c.as_os_str() == "tests.rs");
            if is_test {
                continue;
            }
            let text = std::fs::read_to_string(file).expect("source");
            // Code after `#[cfg(test)]` at the start of a line is the test module; comments
            // (doc links included) are not dependencies.
            let code: String = text
                .split("\n#[cfg(test)]")
                .next()
                .unwrap_or_default()
                .lines()
                .filter(|l| !l.trim_start().starts_with("//"))
                .collect::<Vec<_>>()
                .join("\n");
            for (i, _) in code.match_indices("crate::") {
                let rest = &code[i + "crate::".len()..];
                let target: String = rest
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if target != *name && mods.contains_key(&target) {
                    used.insert(target);
                }
            }
            // Grouped imports: `use crate::{a, b::c}`.
            for (i, _) in code.match_indices("crate::{") {
                let rest = &code[i + "crate::{".len()..];
                let group = rest.split('}').next().unwrap_or_default();
                for item in group.split(',') {
                    let target: String = item
                        .trim()
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    if target != *name && mods.contains_key(&target) {
                        used.insert(target);
                    }
                }
            }
        }
        graph.insert(name.clone(), used);
    }
    graph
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

/// No crate of the workspace has an import cycle between its modules.
#[test]
fn module_graphs_are_acyclic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut all = Vec::new();
    for krate in ["controller", "sim-host", "hil-shim"] {
        let graph = edges(&root.join(krate).join("src"));
        assert!(graph.len() >= 2, "{krate}: modules found");
        all.extend(cycles(&graph).into_iter().map(|c| format!("{krate}: {c}")));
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
