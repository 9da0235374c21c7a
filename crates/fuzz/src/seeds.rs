//! The seeds of the fuzz campaign: the real input files of every parser, from `fixtures/` and,
//! when present, `../shared/data` (subject01's recordings and model), and the fixed context
//! some targets need (a force table for ExternalLoads mappings, the sweep spec directory).

use std::path::{Path, PathBuf};

use biped_gait::{ReadOptions, csv_string, parse_storage};

use crate::error::FuzzError;
use crate::targets::{Context, Seed, Target};

fn read(path: &Path) -> Result<Vec<u8>, FuzzError> {
    std::fs::read(path).map_err(|source| FuzzError::Seed {
        path: path.to_path_buf(),
        source,
    })
}

/// The first `rows` data rows of a Storage text (a small seed from a long recording).
fn head_rows(text: &str, rows: usize) -> String {
    let mut out = String::new();
    let mut after = None;
    for (i, l) in text.lines().enumerate() {
        if after.is_none() && l.trim().eq_ignore_ascii_case("endheader") {
            after = Some(i);
        }
        if let Some(a) = after
            && i > a + 1 + rows
        {
            break;
        }
        let l = if l.starts_with("nRows=") { "nRows=" } else { l };
        out.push_str(l);
        out.push('\n');
    }
    out.replacen("nRows=\n", &format!("nRows={rows}\n"), 1)
}

/// Seeds from the repository (`root`: the workspace root) and, when present, from
/// `../shared/data`; the context for the ExternalLoads target. Notes say what was skipped.
pub fn seeds(root: &Path) -> Result<(Vec<Seed>, Context, Vec<String>), FuzzError> {
    let f = |rel: &str| root.join("fixtures").join(rel);
    let mut s = Vec::new();
    let mut notes = Vec::new();
    let mut push = |target, path: PathBuf, bytes: Vec<u8>| {
        s.push(Seed {
            target,
            name: path.display().to_string(),
            bytes,
        })
    };
    push(Target::Robot, f("robot.json"), read(&f("robot.json"))?);
    for c in ["report_chain.json", "report_chain_printed.json"] {
        push(Target::Chain, f(c), read(&f(c))?);
    }
    for g in ["gait/mean_stride.sto", "gait/stance_grf.sto"] {
        push(Target::Storage, f(g), read(&f(g))?);
    }
    let mean = String::from_utf8_lossy(&read(&f("gait/mean_stride.sto"))?).into_owned();
    if let Ok(t) = parse_storage(&mean, "mean_stride.sto", &ReadOptions::default()) {
        push(
            Target::Csv,
            f("gait/mean_stride.sto (as CSV)"),
            csv_string(&t).into_bytes(),
        );
    }
    push(
        Target::ExternalLoads,
        f("fuzz/external_loads.xml"),
        read(&f("fuzz/external_loads.xml"))?,
    );
    push(
        Target::SweepSpec,
        f("sweeps/legs.json"),
        read(&f("sweeps/legs.json"))?,
    );
    let mut ctx = Context {
        spec_dir: f("sweeps"),
        ..Context::default()
    };
    let shared = root
        .join("..")
        .join("shared")
        .join("data")
        .join("subject01");
    let planar = shared.join("planar");
    if planar.is_dir() {
        let ik = planar.join("subject01_walk_IK.mot");
        let ik_bytes = read(&ik)?;
        let ik_text = String::from_utf8_lossy(&ik_bytes).into_owned();
        if let Ok(t) = parse_storage(&ik_text, "ik", &ReadOptions::default()) {
            push(
                Target::Csv,
                ik.with_extension("csv"),
                csv_string(&t).into_bytes(),
            );
        }
        push(Target::Storage, ik, ik_bytes);
        let grf = planar.join("subject01_walk_grf.mot");
        let text = String::from_utf8_lossy(&read(&grf)?).into_owned();
        // 600 rows (0.6 s at 1 kHz): a heel strike and a toe-off, and a small seed.
        let small = head_rows(&text, 600);
        ctx.grf = parse_storage(&text, "grf", &ReadOptions::default()).ok();
        push(
            Target::Storage,
            grf.with_extension("mot (600 rows)"),
            small.into_bytes(),
        );
        let xml = planar.join("subject01_walk_grf.xml");
        push(Target::ExternalLoads, xml.clone(), read(&xml)?);
        let osim = planar.join("subject01.osim");
        push(Target::Osim, osim.clone(), read(&osim)?);
    } else {
        notes.push(format!(
            "{} absent: the .osim target and the real IK/GRF seeds are skipped",
            planar.display()
        ));
    }
    Ok((s, ctx, notes))
}
