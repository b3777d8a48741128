//! The report over many machines: `--shard I/N` measures every N-th unit of work (a study, or
//! the stability suite) into a partial result, and `--merge DIR` puts the partials back in the
//! studies' order and writes the report as one run writes it.

use std::path::Path;

use serde_json::{Value, json};

use crate::stability::Case;
use crate::studies::STUDIES;
use crate::{Measured, Row, chosen_by, write_report};

/// One shard's measurements.
pub struct Partial {
    /// (index, count).
    pub shard: (u64, u64),
    pub quick: bool,
    pub only: Option<String>,
    pub adapter: String,
    pub revision: String,
    pub date: String,
    pub measured: Vec<Measured>,
    /// The stability suite, in the shard that ran it.
    pub stability: Option<Vec<Case>>,
}

impl Partial {
    pub fn file_name(&self) -> String {
        format!("partial-{:04}-of-{:04}.json", self.shard.0, self.shard.1)
    }

    pub fn to_json(&self) -> Value {
        json!({
            "glint_report_partial": 1,
            "shard": { "index": self.shard.0, "count": self.shard.1 },
            "quick": self.quick,
            "only": self.only,
            "adapter": self.adapter,
            "revision": self.revision,
            "date": self.date,
            "studies": self.measured.iter().map(|m| json!({
                "slug": m.study.slug,
                "rows": m.rows.iter().map(Row::to_json).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
            "stability": self.stability.as_ref()
                .map(|cases| cases.iter().map(Case::to_json).collect::<Vec<_>>()),
        })
    }

    fn from_json(name: &str, v: &Value) -> Result<Self, String> {
        let bad = |what: &str| format!("{name}: no {what} in the partial result");
        let text = |key: &str| v[key].as_str().map(str::to_string).ok_or_else(|| bad(key));
        let number = |x: &Value, what: &str| x.as_f64().ok_or_else(|| bad(what));
        let mut measured = Vec::new();
        for s in v["studies"].as_array().ok_or_else(|| bad("studies"))? {
            let slug = s["slug"].as_str().ok_or_else(|| bad("slug"))?;
            let study = STUDIES
                .iter()
                .find(|st| st.slug == slug)
                .ok_or_else(|| format!("{name}: no study {slug} in this build"))?;
            let mut rows = Vec::new();
            for r in s["rows"].as_array().ok_or_else(|| bad("rows"))? {
                rows.push(Row {
                    setting: r["setting"].as_str().ok_or_else(|| bad("setting"))?.into(),
                    gpu_ms: number(&r["gpu_ms"], "gpu_ms")?,
                    rmse: number(&r["rmse"], "rmse")?,
                    max: number(&r["max"], "max")?,
                    region_rmse: number(&r["region_rmse"], "region_rmse")?,
                    default: r["default"].as_bool().ok_or_else(|| bad("default"))?,
                    flicker: r["flicker"].as_f64(),
                });
            }
            measured.push(Measured { study, rows });
        }
        let stability = match &v["stability"] {
            Value::Null => None,
            cases => Some(
                cases
                    .as_array()
                    .ok_or_else(|| bad("stability"))?
                    .iter()
                    .map(|c| {
                        Ok(Case {
                            name: c["case"].as_str().ok_or_else(|| bad("case"))?.into(),
                            checked: c["checked"].as_str().ok_or_else(|| bad("checked"))?.into(),
                            passed: c["passed"].as_bool().ok_or_else(|| bad("passed"))?,
                            detail: c["detail"].as_str().ok_or_else(|| bad("detail"))?.into(),
                        })
                    })
                    .collect::<Result<Vec<_>, String>>()?,
            ),
        };
        Ok(Self {
            shard: (
                v["shard"]["index"]
                    .as_u64()
                    .ok_or_else(|| bad("shard index"))?,
                v["shard"]["count"]
                    .as_u64()
                    .ok_or_else(|| bad("shard count"))?,
            ),
            quick: v["quick"].as_bool().ok_or_else(|| bad("quick"))?,
            only: v["only"].as_str().map(str::to_string),
            adapter: text("adapter")?,
            revision: text("revision")?,
            date: text("date")?,
            measured,
            stability,
        })
    }
}

/// Reads every partial result in `dir`, checks that they are one run's (one shard count, every
/// shard once, one adapter, revision, mode and study choice, every chosen study once) and
/// writes the report there.
pub fn run(dir: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let mut partials = Vec::new();
    for entry in std::fs::read_dir(dir)?.flatten() {
        let name = entry.file_name().to_string_lossy().to_string();
        if name.starts_with("partial-") && name.ends_with(".json") {
            let value: Value = serde_json::from_str(&std::fs::read_to_string(entry.path())?)
                .map_err(|e| format!("{name}: {e}"))?;
            partials.push(Partial::from_json(&name, &value)?);
        }
    }
    partials.sort_by_key(|p| p.shard.0);
    let Some(first) = partials.first() else {
        return Err(format!("{}: no partial results (partial-*.json)", dir.display()).into());
    };
    let count = first.shard.1;
    for p in &partials {
        let same = p.shard.1 == count
            && p.quick == first.quick
            && p.only == first.only
            && p.adapter == first.adapter
            && p.revision == first.revision;
        if !same {
            return Err(format!(
                "{} and {} are not of one run: shard counts, --quick, --only, adapters and revisions must agree",
                p.file_name(),
                first.file_name()
            )
            .into());
        }
    }
    for i in 0..count {
        match partials.iter().filter(|p| p.shard.0 == i).count() {
            1 => {}
            0 => {
                return Err(format!("shard {i} of {count} has no partial result: rerun it").into());
            }
            _ => return Err(format!("shard {i} of {count} has two partial results").into()),
        }
    }
    let (quick, only) = (first.quick, first.only.clone());
    let (adapter, revision, date) = (
        first.adapter.clone(),
        first.revision.clone(),
        first.date.clone(),
    );
    let mut stability = None;
    let mut pool = Vec::new();
    for p in partials {
        if let Some(cases) = p.stability
            && stability.replace(cases).is_some()
        {
            return Err("two shards ran the stability suite".into());
        }
        pool.extend(p.measured);
    }
    // The studies in the order one run measures them.
    let mut measured = Vec::new();
    for study in STUDIES
        .iter()
        .filter(|s| chosen_by(only.as_deref(), s.name))
    {
        let i = pool
            .iter()
            .position(|m| m.study.slug == study.slug)
            .ok_or_else(|| format!("no shard measured {}", study.name))?;
        measured.push(pool.swap_remove(i));
    }
    let stability = stability.ok_or("no shard ran the stability suite")?;
    write_report(
        dir, &measured, &stability, &adapter, &revision, &date, quick,
    )
}
