//! Error against run time for every approximate part of the engine, in one report: each study
//! renders fixed scenes at ≥ 4 quality levels, times them on the GPU (timestamp queries, the
//! median of several runs) and measures them against their brute-force truth; a stability suite
//! renders every extreme case the tests check. Writes `report.md` (tables), `report.json` (the
//! same figures, to compare runs) and one SVG plot per study (error against GPU ms, log-log, the
//! Pareto front drawn, the default marked).
//!
//!     cargo run --release --example report -- --out target/report
//!     cargo run --release --example report -- --quick --out target/report-quick
//!
//! `--quick` measures small sizes with few runs and small truths (the test suite runs it).

mod merge;
mod plot;
mod stability;
mod studies;

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Parser;
use glint::prelude::*;

#[derive(Parser)]
#[command(about = "Measure every approximate effect against its ground truth")]
struct Args {
    /// Where report.md, report.json and the plots go.
    #[arg(long, default_value = "target/report")]
    out: PathBuf,
    /// Small sizes, few runs, small ground truths: for tests.
    #[arg(long)]
    quick: bool,
    /// Only the studies whose name contains this (or one of these, comma-separated).
    #[arg(long)]
    only: Option<String>,
    /// Compute only shard I of N of the work (the studies and the stability suite, dealt out
    /// in turn) into DIR/partial-IIII-of-NNNN.json; `--merge` writes the report from them. I
    /// may be `auto` (JOB_COMPLETION_INDEX, SLURM_ARRAY_TASK_ID or AWS_BATCH_JOB_ARRAY_INDEX).
    #[arg(long, value_name = "I/N", value_parser = glint::app::shard::parse_shard)]
    shard: Option<glint::app::shard::ShardSpec>,
    /// Write report.md, report.json and the plots into DIR from the partial results that
    /// `--shard` runs left there, as one run writes them.
    #[arg(long, value_name = "DIR", conflicts_with = "shard")]
    merge: Option<PathBuf>,
}

/// Whether study `name` is chosen by `--only`.
fn chosen_by(only: Option<&str>, name: &str) -> bool {
    only.is_none_or(|o| o.split(',').any(|part| name.contains(part.trim())))
}

/// One setting of a study, measured.
#[derive(Clone, Debug)]
pub struct Row {
    pub setting: String,
    /// GPU milliseconds of the effect's passes, the median of the runs.
    pub gpu_ms: f64,
    /// Over the whole frame, linear RGB.
    pub rmse: f64,
    pub max: f64,
    /// On the pixels that matter (the study says which).
    pub region_rmse: f64,
    /// The effect's default setting.
    pub default: bool,
    /// For a run of frames: how much more or less its output changes from frame to frame than
    /// the truth does ([`glint::ground_truth::flicker`]), where the study measures it.
    pub flicker: Option<f64>,
}

impl Row {
    /// As report.json and the shards' partial results hold it.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "setting": self.setting,
            "gpu_ms": self.gpu_ms,
            "rmse": self.rmse,
            "max": self.max,
            "region_rmse": self.region_rmse,
            "psnr": self.psnr(),
            "default": self.default,
            "flicker": self.flicker,
        })
    }

    pub fn psnr(&self) -> f64 {
        glint::reference::ImageError {
            rmse: self.rmse,
            max: 0.0,
        }
        .psnr()
    }
}

/// What a study needs: the renderer, the size of things and the number of timed runs.
pub struct Bench {
    pub renderer: Renderer,
    pub quick: bool,
    pub runs: usize,
    pub progress: indicatif::ProgressBar,
}

impl Bench {
    /// `full` in a full report, `quick` with `--quick`.
    pub fn pick<T>(&self, full: T, quick: T) -> T {
        if self.quick { quick } else { full }
    }
}

/// A measured study: its rows in order of rising quality.
pub struct Measured {
    pub study: &'static studies::Study,
    pub rows: Vec<Row>,
}

impl Measured {
    /// The rows no other row beats on both time and error (ties kept), in time order.
    pub fn pareto(&self) -> Vec<usize> {
        let r = &self.rows;
        let mut front: Vec<usize> = (0..r.len())
            .filter(|&i| {
                !(0..r.len()).any(|j| {
                    j != i
                        && r[j].gpu_ms <= r[i].gpu_ms
                        && r[j].rmse <= r[i].rmse
                        && (r[j].gpu_ms < r[i].gpu_ms || r[j].rmse < r[i].rmse)
                })
            })
            .collect();
        front.sort_by(|&a, &b| r[a].gpu_ms.total_cmp(&r[b].gpu_ms));
        front
    }

    /// Whether the default lies on the front or within 5 % of it (ε-dominance): no setting is
    /// both over 5 % faster and over 5 % more accurate. (A setting only a little faster, as
    /// timing noise can make one, does not count against it.) `None` where the study's settings
    /// are not a quality trade-off.
    pub fn default_near_front(&self) -> Option<bool> {
        if !self.study.kind.is_tradeoff() {
            return None;
        }
        let d = self.rows.iter().find(|r| r.default)?;
        let beaten = self
            .rows
            .iter()
            .any(|o| o.gpu_ms * 1.05 <= d.gpu_ms && o.rmse * 1.05 <= d.rmse);
        Some(!beaten)
    }

    /// Whether the error does not grow as the quality rises (5 % slack for rounding): `None`
    /// where the settings are not ordered by quality.
    pub fn error_falls(&self) -> Option<bool> {
        if !self.study.kind.is_tradeoff() {
            return None;
        }
        Some(
            self.rows
                .windows(2)
                .all(|w| w[1].rmse <= w[0].rmse * 1.05 + 1e-6),
        )
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args = Args::parse();
    if let Some(dir) = &args.merge {
        return merge::run(dir);
    }
    let shard = match &args.shard {
        Some(spec) => Some(spec.resolve(|name| std::env::var(name).ok())?),
        None => None,
    };
    std::fs::create_dir_all(&args.out)?;
    let mut renderer = Renderer::headless()?;
    if !renderer.set_gpu_timing(true) {
        eprintln!(
            "glint: {} offers no timestamp queries: GPU times are 0",
            renderer.adapter_name()
        );
    }
    // Unfused, every effect's HDR result lands in a target the study reads.
    renderer.set_post_fusion(false);
    let all_chosen: Vec<&'static studies::Study> = studies::STUDIES
        .iter()
        .filter(|s| chosen_by(args.only.as_deref(), s.name))
        .collect();
    // A shard takes every N-th unit of work, the stability suite being the last unit.
    let mine = |unit: usize| {
        shard
            .as_ref()
            .is_none_or(|s| unit as u64 % s.count == s.index)
    };
    let chosen: Vec<&'static studies::Study> = all_chosen
        .iter()
        .enumerate()
        .filter(|(i, _)| mine(*i))
        .map(|(_, s)| *s)
        .collect();
    let runs_stability = mine(all_chosen.len());
    let progress = indicatif::ProgressBar::new(chosen.len() as u64 + 1);
    progress.set_style(indicatif::ProgressStyle::with_template(
        "{bar:30} {pos}/{len} {msg} ({elapsed})",
    )?);
    let mut bench = Bench {
        renderer,
        quick: args.quick,
        // Lavapipe's timestamps wander by ±20 % from run to run: medians of many runs.
        runs: if args.quick { 7 } else { 11 },
        progress,
    };
    let mut measured = Vec::new();
    for study in chosen {
        bench.progress.set_message(study.name);
        let rows = (study.run)(&mut bench);
        if rows.is_empty() {
            // A study of a model by others, where the folder beside the checkout lacks it.
            eprintln!("report: {} left out: its input is absent", study.name);
        } else {
            measured.push(Measured { study, rows });
        }
        bench.progress.inc(1);
    }
    let stability = if runs_stability {
        bench.progress.set_message("stability suite");
        Some(stability::run(&mut bench))
    } else {
        None
    };
    bench.progress.inc(1);
    bench.progress.finish_and_clear();

    let adapter = bench.renderer.adapter_name();
    let revision = git_revision();
    let date = today();
    if let Some(shard) = &shard {
        let partial = merge::Partial {
            shard: (shard.index, shard.count),
            quick: args.quick,
            only: args.only.clone(),
            adapter,
            revision,
            date,
            measured,
            stability,
        };
        let path = args.out.join(partial.file_name());
        std::fs::write(&path, serde_json::to_string_pretty(&partial.to_json())?)?;
        println!(
            "shard {}/{} (index from {}): wrote {}",
            shard.index,
            shard.count,
            shard.source,
            path.display()
        );
        return Ok(());
    }
    let stability = stability.unwrap_or_default();
    write_report(
        &args.out, &measured, &stability, &adapter, &revision, &date, args.quick,
    )
}

/// Writes report.md, report.json and one SVG per study into `out`, and says what it found.
pub fn write_report(
    out: &std::path::Path,
    measured: &[Measured],
    stability: &[stability::Case],
    adapter: &str,
    revision: &str,
    date: &str,
    quick: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    let args_out = out;
    for m in measured {
        plot::write(&args_out.join(format!("{}.svg", m.study.slug)), m)?;
    }
    std::fs::write(
        args_out.join("report.md"),
        markdown(measured, stability, adapter, revision, date, quick),
    )?;
    std::fs::write(
        args_out.join("report.json"),
        serde_json::to_string_pretty(&json(measured, stability, adapter, revision, date, quick))?,
    )?;
    for m in measured {
        let verdict = match m.default_near_front() {
            Some(true) => "default on the front",
            Some(false) => "DEFAULT OFF THE FRONT",
            None => "not one quality axis",
        };
        println!("{:<32} {} settings, {verdict}", m.study.name, m.rows.len());
    }
    let passed = stability.iter().filter(|c| c.passed).count();
    println!(
        "stability: {passed} of {} cases finite and as checked",
        stability.len()
    );
    println!(
        "wrote {} on {adapter}",
        args_out.join("report.md").display()
    );
    Ok(())
}

/// The checkout's revision, where git is there to say (`unknown` otherwise).
fn git_revision() -> String {
    std::process::Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".into())
}

/// Today's date (UTC) from the system clock: the report's, never a frame's.
fn today() -> String {
    let days = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() / 86_400) as i64;
    // Civil from days (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

fn markdown(
    measured: &[Measured],
    stability: &[stability::Case],
    adapter: &str,
    revision: &str,
    date: &str,
    quick: bool,
) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# Glint: error against run time\n");
    let _ = writeln!(
        md,
        "Measured on **{adapter}**, {date}, revision `{revision}`{}. GPU times are timestamp \
         queries, the median of several runs; compare rows with each other, never with another \
         machine's. Errors are in linear RGB against each effect's brute-force truth; PSNR has a \
         peak of 1. Regenerate with `cargo run --release --example report -- --out docs/report`.\n",
        if quick {
            " (quick mode: small sizes)"
        } else {
            ""
        }
    );
    for m in measured {
        let s = m.study;
        let _ = writeln!(md, "## {}\n\n{}\n", s.name, s.about);
        let _ = writeln!(
            md,
            "Truth: {}. Pixels that matter: {}.\n",
            s.truth, s.region
        );
        let front = m.pareto();
        let flickers = m.rows.iter().any(|r| r.flicker.is_some());
        let _ = writeln!(
            md,
            "| setting | GPU ms | RMSE | max | RMSE where it matters | PSNR dB |{} |\n|---|---:|---:|---:|---:|---:|{}---|",
            if flickers { " flicker |" } else { "" },
            if flickers { "---:|" } else { "" }
        );
        for (i, r) in m.rows.iter().enumerate() {
            let mut notes = Vec::new();
            if r.default {
                notes.push("**default**");
            }
            if s.kind.is_tradeoff() && front.contains(&i) {
                notes.push("front");
            }
            let flicker = match (flickers, r.flicker) {
                (false, _) => String::new(),
                (true, Some(f)) => format!(" {f:.2e} |"),
                (true, None) => " |".into(),
            };
            let _ = writeln!(
                md,
                "| {} | {:.3} | {:.2e} | {:.2e} | {:.2e} | {:.1} |{flicker} {} |",
                r.setting,
                r.gpu_ms,
                r.rmse,
                r.max,
                r.region_rmse,
                r.psnr(),
                notes.join(", ")
            );
        }
        let verdict = match m.default_near_front() {
            Some(true) => {
                "The default lies on the Pareto front, or within 5 % of it: no setting is both over 5 % faster and over 5 % more accurate."
            }
            Some(false) => {
                "**The default is off the Pareto front**: another setting is both over 5 % faster and over 5 % more accurate (ε-dominance)."
            }
            None => s.kind.verdict(),
        };
        let _ = writeln!(md, "\n{verdict}\n\n![{}]({}.svg)\n", s.name, s.slug);
    }
    let passed = stability.iter().filter(|c| c.passed).count();
    let _ = writeln!(
        md,
        "## Stability\n\n{passed} of {} extreme cases pass: every pixel finite and within the \
         f16 range, and what each case checks besides.\n\n| case | checked | result |\n|---|---|---|",
        stability.len()
    );
    for c in stability {
        let _ = writeln!(
            md,
            "| {} | {} | {} |",
            c.name,
            c.checked,
            if c.passed {
                format!("pass ({})", c.detail)
            } else {
                format!("**FAIL** ({})", c.detail)
            }
        );
    }
    md
}

fn json(
    measured: &[Measured],
    stability: &[stability::Case],
    adapter: &str,
    revision: &str,
    date: &str,
    quick: bool,
) -> serde_json::Value {
    use serde_json::json;
    json!({
        "adapter": adapter,
        "revision": revision,
        "date": date,
        "quick": quick,
        "studies": measured.iter().map(|m| json!({
            "name": m.study.name,
            "slug": m.study.slug,
            "truth": m.study.truth,
            "region": m.study.region,
            "tradeoff": m.study.kind.is_tradeoff(),
            "settings": format!("{:?}", m.study.kind),
            "default_near_front": m.default_near_front(),
            "error_falls": m.error_falls(),
            "pareto": m.pareto(),
            "rows": m.rows.iter().map(Row::to_json).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "stability": stability.iter().map(stability::Case::to_json).collect::<Vec<_>>(),
    })
}
