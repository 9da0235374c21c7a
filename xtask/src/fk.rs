//! `cargo xtask fk`: forward kinematics of a DH chain file (report eq. 2.1–2.5), and the
//! report's worked example (eq. 2.4) for `reproduce`, with the printed and the corrected
//! Table 2.1 (`docs/errata.md`, errata 2, 11, 12).

use std::path::PathBuf;

use anyhow::Result;
use biped_kin::Chain;
use biped_model::ChainDesc;
use serde_json::json;

use crate::cli::{self, bad};
use crate::report::Report;

/// Flags of `cargo xtask fk`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// DH chain file (JSON, see fixtures/report_chain.json).
    #[arg(long)]
    pub chain: PathBuf,
    /// Joint values, comma-separated (radians unless --deg).
    #[arg(long, allow_hyphen_values = true)]
    pub q: String,
    /// Joint values are in degrees.
    #[arg(long)]
    pub deg: bool,
    /// Reject joint values outside the chain's limits (exit 2).
    #[arg(long)]
    pub check_limits: bool,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Loads a chain file, mapping every problem to bad input.
pub fn load_chain(path: &std::path::Path) -> Result<Chain> {
    let desc = ChainDesc::from_file(path).map_err(bad)?;
    Ok(Chain::new(&desc))
}

/// Runs `cargo xtask fk`.
pub fn run(args: &Args) -> Result<()> {
    let chain = load_chain(&args.chain)?;
    let mut q = cli::parse_list(&args.q, "--q")?;
    if args.deg {
        q.iter_mut().for_each(|v| *v = v.to_radians());
    }
    chain.check_q(&q).map_err(|e| bad(format!("--q: {e}")))?;
    let out = chain.limit_violations(&q);
    if args.check_limits {
        chain
            .check_limits(&q)
            .map_err(|e| bad(format!("--q (--check-limits): {e}")))?;
    }
    for v in &out {
        eprintln!(
            "note: joint {} ({}) = {:.4} rad is outside its range [{:.4}, {:.4}] rad \
             (forward kinematics accepts it; --check-limits rejects it)",
            v.index, v.joint, v.value, v.min, v.max
        );
    }
    let pose = chain.fk(&q).map_err(bad)?;
    let rows = pose.to_rows();
    let p = pose.translation;
    if args.json {
        cli::print_json(&json!({
            "pose": rows,
            "position": [p.x, p.y, p.z],
            "unit": chain.unit.as_str(),
            "convention": format!("{:?}", chain.convention).to_lowercase(),
            "out_of_limits": out.iter().map(|v| json!({
                "joint": v.joint, "index": v.index, "value_rad": v.value,
                "min_rad": v.min, "max_rad": v.max})).collect::<Vec<_>>(),
        }))?;
    } else {
        println!(
            "end pose of {} ({} DH, {}):",
            chain.name,
            format!("{:?}", chain.convention).to_lowercase(),
            chain.unit.as_str()
        );
        for r in rows {
            println!(
                "  [{:>10.4} {:>10.4} {:>10.4} {:>10.4}]",
                r[0], r[1], r[2], r[3]
            );
        }
    }
    Ok(())
}

fn matrix_cell(rows: &[[f64; 4]]) -> String {
    rows.iter()
        .take(3)
        .map(|r| {
            let v: Vec<String> = r.iter().map(|x| fmt_num(*x)).collect();
            format!("[{}]", v.join(", "))
        })
        .collect::<Vec<_>>()
        .join(" ")
}

fn fmt_num(x: f64) -> String {
    let r = (x * 1e4).round() / 1e4;
    if r == 0.0 { "0".into() } else { format!("{r}") }
}

/// Adds the worked example of eq. 2.4 to the report.
pub fn reproduce(rep: &mut Report) -> Result<()> {
    let q: Vec<f64> = serde_json::from_value(rep.number("fk.q_rad")?.value.clone())?;
    let expected: Vec<[f64; 4]> = serde_json::from_value(rep.number("fk.pose")?.value.clone())?;
    let corrected = load_chain(&cli::fixture("report_chain.json"))?;
    let printed = load_chain(&cli::fixture("report_chain_printed.json"))?;
    let tc = corrected.fk(&q)?.to_rows();
    let tp = printed.fk(&q)?.to_rows();
    // Largest difference to the printed T (which is rounded to 8.66).
    let err = |t: &[[f64; 4]; 4]| {
        let mut e: f64 = 0.0;
        for i in 0..3 {
            for j in 0..4 {
                e = e.max((t[i][j] - expected[i][j]).abs());
            }
        }
        e
    };
    let viol = corrected.limit_violations(&q);
    let s = rep.section("Kinematics: the worked example (report §2.1, eq. 2.4/2.5)");
    s.text(
        "q = [0, π/3, 0, 0, π/3, 0, 0], a5 = −10, d = [0, −5, 0, 10, 0, 0, 0], modified DH. \
         No literal reading of Table 2.1 gives the report's T; the smallest correction that \
         does (joint 0 offset 0 → π, joint 2 twist +π/2 → −π/2, as eq. 2.2 shows) is in \
         `fixtures/report_chain.json`; the table as printed is `fixtures/report_chain_printed.json` \
         (see `docs/errata.md`).",
    );
    s.row(
        "T, corrected Table 2.1",
        matrix_cell(&expected),
        matrix_cell(&tc),
        format!("max |ΔT| = {:.2e} (report rounds 5√3 to 8.66)", err(&tc)),
    );
    s.row(
        "T, Table 2.1 as printed",
        matrix_cell(&expected),
        matrix_cell(&tp),
        format!(
            "max |ΔT| = {:.3}: the printed table does not give eq. 2.4 (erratum 11)",
            err(&tp)
        ),
    );
    s.row(
        "example inside joint limits?",
        "not discussed",
        if viol.is_empty() {
            "yes".to_string()
        } else {
            format!(
                "no: {}",
                viol.iter()
                    .map(|v| format!(
                        "{} = {:.4} rad outside [{:.4}, {:.4}]",
                        v.joint, v.value, v.min, v.max
                    ))
                    .collect::<Vec<_>>()
                    .join("; ")
            )
        },
        "FK accepts any q; limits are enforced in sampling and with --check-limits (erratum 12)",
    );
    rep.summary(
        "fk_example",
        json!({
            "q_rad": q,
            "pose_corrected": tc,
            "pose_printed": tp,
            "max_abs_diff_corrected": err(&tc),
            "max_abs_diff_printed": err(&tp),
        }),
    );
    Ok(())
}
