//! docs/architecture.md against the crates' Cargo.toml: the graph block and the "depends on"
//! column of the table must name exactly the crates of ours that each crate's `[dependencies]`
//! section declares (dev-dependencies do not count), and every crate must have its row and its
//! graph line.

use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

type Graph = BTreeMap<String, BTreeSet<String>>;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn read(rel: &str) -> String {
    let p = root().join(rel);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()))
}

/// Every crate of the workspace with its manifest: `crates/*/Cargo.toml` by folder name, and
/// `xtask`.
fn manifests() -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let dir = root().join("crates");
    let rd = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for e in rd.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if e.path().join("Cargo.toml").is_file() {
            out.insert(name.clone(), read(&format!("crates/{name}/Cargo.toml")));
        }
    }
    out.insert("xtask".to_owned(), read("xtask/Cargo.toml"));
    out
}

/// Our crates named in a manifest's `[dependencies]` section (keys `biped-<name>`, as
/// `biped-x.workspace = true`, `biped-x = { … }` or a `[dependencies.biped-x]` table). Line
/// parsing: the workspace has no TOML crate, and these manifests are simple.
fn declared(manifest: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut in_deps = false;
    for line in manifest.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            let header = line.trim_start_matches('[').trim_end_matches(']').trim();
            in_deps = header == "dependencies";
            if let Some(dep) = header.strip_prefix("dependencies.")
                && let Some(short) = dep.trim().strip_prefix("biped-")
            {
                out.insert(short.to_owned());
            }
            continue;
        }
        if !in_deps || line.starts_with('#') {
            continue;
        }
        let key: String = line
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '-' || *c == '_')
            .collect();
        if let Some(short) = key.strip_prefix("biped-") {
            out.insert(short.to_owned());
        }
    }
    out
}

/// The words of `text` that are short names of our crates (`ours`: the folder names under
/// `crates/`, `model` for `crates/model` → `biped-model`). Words are runs of letters, digits and
/// `_`, so `serde_json`, `rand_chacha` or `pyo3` never match, and "none of ours" names none.
/// Every cell lists its crates by name: no "all"/"everything" shorthand, which this could not
/// check.
fn ours_in(text: &str, ours: &BTreeSet<String>) -> BTreeSet<String> {
    text.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .filter(|w| ours.contains(*w))
        .map(str::to_owned)
        .collect()
}

/// The table's rows `| `crates/X` → `biped-X` | … | depends on |` and `| `xtask` (binary) | … |`:
/// crate → our crates in the last cell.
fn table(doc: &str, ours: &BTreeSet<String>) -> Graph {
    let mut out = Graph::new();
    for line in doc.lines() {
        let Some(rest) = line.strip_prefix("| ") else {
            continue;
        };
        let name = if let Some(r) = rest.strip_prefix("`crates/") {
            let Some((folder, tail)) = r.split_once('`') else {
                continue;
            };
            let expect = format!(" → `biped-{folder}`");
            assert!(
                tail.starts_with(&expect),
                "docs/architecture.md: the row of crates/{folder} must read \
                 \"| `crates/{folder}` → `biped-{folder}` |\": {line}"
            );
            folder.to_owned()
        } else if rest.starts_with("`xtask` (binary)") {
            "xtask".to_owned()
        } else {
            continue;
        };
        let cells: Vec<&str> = line.trim().trim_end_matches('|').split(" | ").collect();
        assert!(
            cells.len() >= 3,
            "docs/architecture.md: row of {name} has no \"depends on\" cell: {line}"
        );
        let depends_on = cells[cells.len() - 1];
        let previous = out.insert(name.clone(), ours_in(depends_on, ours));
        assert!(
            previous.is_none(),
            "docs/architecture.md: two table rows for {name}"
        );
    }
    out
}

/// The first fenced block (the graph): lines `crate ◄── a, b, …` whose left side is one of the
/// workspace's crates (`crates`); crate → our crates right of the arrow. Also returns the
/// lines that name a crate not above them (the block promises a layered order).
fn graph(doc: &str, crates: &BTreeSet<String>, ours: &BTreeSet<String>) -> (Graph, Vec<String>) {
    let mut out = Graph::new();
    let mut order = Vec::new();
    let block = doc
        .split("```")
        .nth(1)
        .expect("docs/architecture.md has a fenced graph block");
    for line in block.lines() {
        let Some((left, right)) = line.split_once('◄') else {
            continue;
        };
        let name = left.trim();
        if !crates.contains(name) {
            continue;
        }
        let deps = ours_in(right, ours);
        let below: Vec<_> = deps.iter().filter(|d| !out.contains_key(*d)).collect();
        if !below.is_empty() {
            order.push(format!(
                "graph: `{name}` depends on {below:?}, which are not above it"
            ));
        }
        let previous = out.insert(name.to_owned(), deps);
        assert!(
            previous.is_none(),
            "docs/architecture.md graph: two lines for {name}"
        );
    }
    (out, order)
}

/// A readable diff of two dependency maps, empty when they are equal.
fn diff(what: &str, documented: &Graph, real: &Graph) -> Vec<String> {
    let mut out = Vec::new();
    let names: BTreeSet<&String> = documented.keys().chain(real.keys()).collect();
    for name in names {
        match (documented.get(name), real.get(name)) {
            (None, Some(r)) => out.push(format!(
                "{what}: no entry for `{name}` (it depends on {r:?})"
            )),
            (Some(_), None) => {
                out.push(format!("{what}: `{name}` is not a crate of the workspace"))
            }
            (Some(d), Some(r)) => {
                let missing: Vec<_> = r.difference(d).collect();
                let extra: Vec<_> = d.difference(r).collect();
                if !missing.is_empty() {
                    out.push(format!(
                        "{what}: `{name}` depends on {missing:?} (Cargo.toml), not listed"
                    ));
                }
                if !extra.is_empty() {
                    out.push(format!(
                        "{what}: `{name}` lists {extra:?}, not in its Cargo.toml [dependencies]"
                    ));
                }
            }
            (None, None) => {}
        }
    }
    out
}

fn real() -> Graph {
    manifests()
        .into_iter()
        .map(|(name, m)| (name, declared(&m)))
        .collect()
}

#[test]
fn the_manifest_reader_takes_dependencies_only() {
    let m = "[package]\nname = \"biped-x\"\n\n[dependencies]\nbiped-model.workspace = true\n\
             biped-dyn = { path = \"../dyn\" }\n# biped-kin.workspace = true\nserde_json.workspace = true\n\n\
             [dev-dependencies]\nbiped-gait.workspace = true\n\n[dependencies.biped-pso]\npath = \"../pso\"\n";
    let got: Vec<String> = declared(m).into_iter().collect();
    assert_eq!(got, ["dyn", "model", "pso"]);
    let ours: BTreeSet<String> = ["model", "dyn", "py"].map(str::to_owned).into();
    let cell = "model, dyn; serde_json, rand_chacha, pyo3 (none of the dynamics crates)";
    let got: Vec<String> = ours_in(cell, &ours).into_iter().collect();
    assert_eq!(got, ["dyn", "model"]);
    let doc = "```\nmodel ◄── (none of ours)\ndyn   ◄── model\npy ◄── dyn, model\n```\n\n\
               | `crates/dyn` → `biped-dyn` | dynamics | model; faer |\n\
               | `xtask` (binary) | the CLI | model, dyn, py; clap |\n";
    let t = table(doc, &ours);
    assert_eq!(t.len(), 2);
    assert_eq!(t["dyn"], ["model".to_owned()].into());
    assert_eq!(t["xtask"].len(), 3);
    let (g, order) = graph(doc, &ours, &ours);
    assert_eq!(g.len(), 3);
    assert!(order.is_empty(), "{order:?}");
    let (_, order) = graph(
        "```\ndyn ◄── model\nmodel ◄── (none of ours)\n```",
        &ours,
        &ours,
    );
    assert_eq!(order.len(), 1, "dyn's dependency is below it: {order:?}");
}

#[test]
fn the_architecture_table_and_graph_equal_the_cargo_dependencies() {
    let doc = read("docs/architecture.md");
    let real = real();
    assert!(
        real.len() >= 11,
        "found only {} crates: {:?}",
        real.len(),
        real.keys()
    );
    assert_eq!(
        real["model"],
        BTreeSet::new(),
        "biped-model must depend on no crate of ours"
    );
    let crates: BTreeSet<String> = real.keys().cloned().collect();
    let ours: BTreeSet<String> = crates.iter().filter(|c| *c != "xtask").cloned().collect();
    let mut problems = diff("table", &table(&doc, &ours), &real);
    let (g, order) = graph(&doc, &crates, &ours);
    problems.extend(diff("graph", &g, &real));
    problems.extend(order);
    assert!(
        problems.is_empty(),
        "docs/architecture.md does not match the crates' Cargo.toml [dependencies]:\n  {}",
        problems.join("\n  ")
    );
}
