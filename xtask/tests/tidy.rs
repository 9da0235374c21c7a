//! Tidy checks over the source tree (after rust-analyzer's `tidy` test): every module starts
//! with a `//!` header, and no library source calls `todo!`/`unimplemented!`.

use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            if p.file_name().is_some_and(|n| n != "target") {
                rust_files(&p, out);
            }
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn every_module_has_a_header() {
    let mut files = Vec::new();
    let root = root();
    if let Ok(rd) = std::fs::read_dir(root.join("crates")) {
        for c in rd.flatten() {
            rust_files(&c.path().join("src"), &mut files);
        }
    }
    rust_files(&root.join("xtask").join("src"), &mut files);
    assert!(files.len() > 10, "found only {} source files", files.len());
    let missing: Vec<_> = files
        .iter()
        .filter(|f| {
            let text = std::fs::read_to_string(f).unwrap_or_default();
            !text.trim_start().starts_with("//!")
        })
        .collect();
    assert!(
        missing.is_empty(),
        "modules without a //! header: {missing:?}"
    );
}

#[test]
fn no_placeholders_in_library_code() {
    let mut files = Vec::new();
    let root = root();
    if let Ok(rd) = std::fs::read_dir(root.join("crates")) {
        for c in rd.flatten() {
            rust_files(&c.path().join("src"), &mut files);
        }
    }
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        for bad in ["todo!(", "unimplemented!("] {
            assert!(!text.contains(bad), "{} contains {bad}", f.display());
        }
    }
}
