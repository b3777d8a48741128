//! The error-against-run-time report in quick mode, run as a user runs it (the example binary):
//! every study measured at its settings with finite figures, each trade-off's default on (or
//! within 5 % of) its Pareto front with its error falling as the quality rises, every case of
//! the stability suite passing, and the tables and plots written.

use crate::common;

use std::path::Path;
use std::process::Command;

use common::example;

/// Runs the report in quick mode into `out` (only the studies whose name contains `only`).
fn quick_report(out: &Path, only: Option<&str>) -> std::process::Output {
    let _ = std::fs::remove_dir_all(out);
    let bin = example("report");
    assert!(bin.exists(), "{} was not built", bin.display());
    let mut command = Command::new(&bin);
    command.args(["--quick", "--out"]).arg(out);
    if let Some(only) = only {
        command.args(["--only", only]);
    }
    command
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("RUST_LOG")
        .output()
        .unwrap()
}

fn report_json(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap()
}

#[test]
fn the_quick_report_measures_every_study_and_its_defaults_hold() {
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/report-quick-test");
    let started = std::time::Instant::now();
    let output = quick_report(&out, None);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        output.status.success(),
        "report failed:\n{}\n{stderr}",
        String::from_utf8_lossy(&output.stdout)
    );
    println!(
        "quick report in {:.1} s:\n{}",
        started.elapsed().as_secs_f64(),
        String::from_utf8_lossy(&output.stdout)
    );
    // A run that goes as planned logs nothing alarming.
    let alarming: Vec<&str> = stderr
        .lines()
        .filter(|l| l.contains("WARN") || l.contains("ERROR") || l.contains("panicked"))
        .collect();
    assert!(alarming.is_empty(), "{alarming:#?}");

    let json = report_json(&out);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(json["adapter"].as_str().is_some_and(|a| !a.is_empty()));
    let studies = json["studies"].as_array().unwrap();
    assert!(studies.len() >= 10, "{} studies", studies.len());
    for s in studies {
        let name = s["name"].as_str().unwrap();
        let rows = s["rows"].as_array().unwrap();
        let tradeoff = s["tradeoff"].as_bool().unwrap();
        assert!(
            rows.len() >= if tradeoff { 4 } else { 3 },
            "{name}: {} rows",
            rows.len()
        );
        for r in rows {
            for key in ["gpu_ms", "rmse", "max", "region_rmse", "psnr"] {
                let v = r[key].as_f64().unwrap_or(f64::NAN);
                assert!(
                    v.is_finite() && v >= 0.0,
                    "{name} {}: {key} = {v}",
                    r["setting"]
                );
            }
            // A study's baseline row without the effect (the sharp frame of the crossing
            // limbs) runs none of its passes, and a CPU truth's row (ambient occlusion's
            // horizon integral) none at all: 0 ms is their true cost.
            let baseline = r["setting"]
                .as_str()
                .is_some_and(|s| s.contains("(no blur)") || s.contains("(f64)"));
            assert!(
                r["gpu_ms"].as_f64().unwrap() > 0.0 || baseline,
                "{name}: no GPU time"
            );
        }
        if tradeoff {
            assert_eq!(
                rows.iter().filter(|r| r["default"] == true).count(),
                1,
                "{name}"
            );
            assert_eq!(
                s["default_near_front"], true,
                "{name}: the default is off the front"
            );
            assert_eq!(s["error_falls"], true, "{name}: error grows with quality");
        }
        assert!(
            md.contains(&format!("## {name}")),
            "{name} missing from report.md"
        );
        let svg = std::fs::read_to_string(out.join(format!("{}.svg", s["slug"].as_str().unwrap())))
            .unwrap_or_default();
        assert!(
            svg.contains("<svg") && svg.contains(name),
            "{name}: no plot"
        );
    }
    let stability = json["stability"].as_array().unwrap();
    assert!(stability.len() >= 12, "{} stability cases", stability.len());
    for c in stability {
        assert_eq!(c["passed"], true, "stability case failed: {c}");
    }
}

/// `text` with what timings decide blanked: each study table's GPU-ms and notes cells (the
/// front), and the verdict on the default (which reads the times).
fn timings_aside_md(text: &str) -> String {
    text.lines()
        .map(|line| {
            let cells: Vec<&str> = line.split('|').collect();
            if cells.len() == 9 && !line.contains("---") {
                let mut cells = cells.clone();
                cells[2] = " ms ";
                cells[7] = " notes ";
                cells.join("|")
            } else if line.starts_with("The default lies")
                || line.starts_with("**The default is off")
            {
                "verdict".to_string()
            } else {
                line.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn timings_aside_json(mut v: serde_json::Value) -> serde_json::Value {
    for study in v["studies"].as_array_mut().unwrap() {
        let study = study.as_object_mut().unwrap();
        study.remove("pareto");
        study.remove("default_near_front");
        for row in study["rows"].as_array_mut().unwrap() {
            row["gpu_ms"] = serde_json::json!(0);
        }
    }
    v
}

#[test]
fn a_sharded_report_merges_into_what_one_run_writes() {
    // Three studies and the stability suite, as one run and as three shards merged: the same
    // report, timings aside (each run times its own GPU work), the same plots.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/report-shard-test");
    let (whole, split) = (root.join("whole"), root.join("split"));
    let _ = std::fs::remove_dir_all(&root);
    let only = "Gaussian,Box blur,Kawase";
    let run = |args: &[&str]| {
        let out = Command::new(example("report"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env_remove("JOB_COMPLETION_INDEX")
            .output()
            .unwrap();
        let said = String::from_utf8_lossy(&out.stderr).to_string();
        (out.status.success(), said)
    };
    let w = whole.display().to_string();
    let s = split.display().to_string();
    assert!(run(&["--quick", "--only", only, "--out", &w]).0);
    for i in 0..3 {
        let shard = format!("{i}/3");
        let (ok, said) = run(&["--quick", "--only", only, "--shard", &shard, "--out", &s]);
        assert!(ok, "shard {shard}: {said}");
        if i == 1 {
            // Two of three shards: the merge says which one is missing.
            let (ok, said) = run(&["--merge", &s]);
            assert!(
                !ok && said.contains("shard 2 of 3 has no partial result"),
                "{said}"
            );
        }
    }
    let (ok, said) = run(&["--merge", &s]);
    assert!(ok, "{said}");
    let read = |dir: &Path, f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    assert_eq!(
        timings_aside_md(&read(&whole, "report.md")),
        timings_aside_md(&read(&split, "report.md"))
    );
    let json =
        |dir: &Path| timings_aside_json(serde_json::from_str(&read(dir, "report.json")).unwrap());
    assert_eq!(json(&whole), json(&split));
    let svgs = |dir: &Path| {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().to_string())
            .filter(|n| n.ends_with(".svg"))
            .collect();
        names.sort();
        names
    };
    assert_eq!(svgs(&whole), svgs(&split));
    assert_eq!(svgs(&whole).len(), 3);
}
