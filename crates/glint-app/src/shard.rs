//! Sequence shards: `--sequence DIR --shard I/N` renders the I-th of N contiguous frame ranges.
//! A headless frame depends only on the scene, its index and the fixed step (and the warm-up a
//! history effect needs, which each shard renders before its range), so shards need no
//! coordination: a job array (Kubernetes Indexed Jobs, Slurm, AWS Batch) runs them and
//! [`check_manifests`] (`glint-merge`) checks what they wrote.
//!
//! Each shard writes its frames (`frame_NNNNN.png`, NNNNN the frame's number from 1, as a
//! whole run names them), each first to a `.partial` file renamed when complete, and when it
//! has written them all, its manifest `shard-IIII-of-NNNN.json`: the frames, each file's
//! SHA-256, the adapter and driver, the build's revision and the run's settings. A shard killed
//! midway leaves no manifest; rerun with the same index it writes the same bytes.

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

use serde_json::{Value, json};
use sha2::{Digest, Sha256};

/// The environment variables a job array gives each task its index in, in the order they are
/// looked for: Kubernetes Indexed Jobs, Slurm job arrays, AWS Batch array jobs.
pub const INDEX_VARIABLES: [&str; 3] = [
    "JOB_COMPLETION_INDEX",
    "SLURM_ARRAY_TASK_ID",
    "AWS_BATCH_JOB_ARRAY_INDEX",
];

/// `--shard I/N` as given: the index (`None` for `auto`) and the count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShardSpec {
    /// The shard's index from 0, or `None`: read it from [`INDEX_VARIABLES`].
    pub index: Option<u64>,
    /// How many shards split the frames.
    pub count: u64,
}

/// Parses `I/N` or `auto/N` (N ≥ 1; I < N is checked when the index is known).
pub fn parse_shard(s: &str) -> Result<ShardSpec, String> {
    let (i, n) = s
        .split_once('/')
        .ok_or_else(|| format!("shard {s:?} is not I/N (or auto/N)"))?;
    let count: u64 = n
        .trim()
        .parse()
        .map_err(|e| format!("shard {s:?}: the count {n:?} is not a whole number ({e})"))?;
    if count == 0 {
        return Err(format!("shard {s:?}: the count must be at least 1"));
    }
    let index = match i.trim() {
        "auto" => None,
        i => Some(i.parse().map_err(|e| {
            format!("shard {s:?}: the index {i:?} is not a whole number or auto ({e})")
        })?),
    };
    let spec = ShardSpec { index, count };
    if let Some(index) = index {
        spec.check(index, "--shard")?;
    }
    Ok(spec)
}

/// One shard, its index known.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Shard {
    /// From 0.
    pub index: u64,
    /// How many shards there are.
    pub count: u64,
    /// Where the index came from: `--shard` or the variable that held it.
    pub source: String,
}

impl ShardSpec {
    fn check(&self, index: u64, source: &str) -> Result<(), String> {
        if index >= self.count {
            return Err(format!(
                "shard index {index} (from {source}) is not below the shard count {}: indices run 0 to {}",
                self.count,
                self.count - 1
            ));
        }
        Ok(())
    }

    /// The shard, its index read from `env` (the process's environment in a run) where it is
    /// `auto`. A clear error where no variable holds one, or it is not a number below the count.
    pub fn resolve(&self, env: impl Fn(&str) -> Option<String>) -> Result<Shard, String> {
        let (index, source) = match self.index {
            Some(i) => (i, "--shard".to_string()),
            None => {
                let (name, value) = INDEX_VARIABLES
                    .iter()
                    .find_map(|name| env(name).map(|v| (*name, v)))
                    .ok_or_else(|| {
                        format!(
                            "--shard auto/{}: none of {} is set (is this a job array's task?)",
                            self.count,
                            INDEX_VARIABLES.join(", ")
                        )
                    })?;
                let index = value.trim().parse().map_err(|e| {
                    format!("--shard auto: {name}={value:?} is not a whole number ({e})")
                })?;
                (index, name.to_string())
            }
        };
        self.check(index, &source)?;
        Ok(Shard {
            index,
            count: self.count,
            source,
        })
    }
}

impl Shard {
    /// The steps (from 0) whose frames this shard writes, of a run of `frames`: contiguous, the
    /// first `frames % count` shards one frame longer.
    pub fn range(&self, frames: u64) -> Range<u64> {
        let start = |i: u64| i * (frames / self.count) + i.min(frames % self.count);
        start(self.index)..start(self.index + 1)
    }

    /// The manifest's file name.
    pub fn manifest_name(&self) -> String {
        format!("shard-{:04}-of-{:04}.json", self.index, self.count)
    }
}

/// The file a sequence writes frame `number` (from 1) to.
pub fn frame_file(number: u64) -> String {
    format!("frame_{number:05}.png")
}

/// Writes `image` to `dir/file` whole or not at all (a `.partial` file, renamed), and returns
/// its SHA-256 in hex.
pub fn write_frame(image: &image::RgbaImage, dir: &Path, file: &str) -> Result<String, String> {
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .map_err(|e| format!("{file}: {e}"))?;
    let path = dir.join(file);
    let partial = dir.join(format!("{file}.partial"));
    std::fs::write(&partial, &bytes).map_err(|e| format!("{}: {e}", partial.display()))?;
    std::fs::rename(&partial, &path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(sha256_hex(&bytes))
}

/// SHA-256 of `bytes`, in lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The build's revision: `GLINT_REVISION` at build time (a container image sets it), else git
/// in the source tree, else `unknown`.
pub fn revision() -> String {
    if let Some(r) = option_env!("GLINT_REVISION") {
        return r.to_string();
    }
    std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".into())
}

/// What a shard's manifest records besides its frames.
pub struct ManifestContext<'a> {
    /// The frames of the whole run.
    pub frames: u64,
    /// "name (backend)".
    pub adapter: String,
    /// The driver and its version, as the adapter reports them.
    pub driver: String,
    /// The run's settings: the program, its size, its history warm-up, its arguments.
    pub settings: Value,
    /// The frames written: number (from 1) → (file, SHA-256).
    pub written: &'a BTreeMap<u64, (String, String)>,
}

/// Writes `shard`'s manifest into `dir` (after its last frame: a manifest means a whole shard).
pub fn write_manifest(dir: &Path, shard: &Shard, cx: &ManifestContext) -> Result<PathBuf, String> {
    let files: Vec<Value> = cx
        .written
        .iter()
        .map(|(n, (file, sha))| json!({ "frame": n, "file": file, "sha256": sha }))
        .collect();
    let manifest = json!({
        "glint_sequence_manifest": 1,
        "shard": { "index": shard.index, "count": shard.count, "index_from": shard.source },
        "frames_total": cx.frames,
        "files": files,
        "adapter": cx.adapter,
        "driver": cx.driver,
        "revision": revision(),
        "settings": cx.settings,
    });
    let path = dir.join(shard.manifest_name());
    let text = serde_json::to_string_pretty(&manifest).map_err(|e| e.to_string())?;
    let partial = dir.join(format!("{}.partial", shard.manifest_name()));
    std::fs::write(&partial, text).map_err(|e| format!("{}: {e}", partial.display()))?;
    std::fs::rename(&partial, &path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}

/// What [`check_manifests`] found: a whole sequence.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MergedSequence {
    /// Shards, all present.
    pub shards: u64,
    /// Frames, each written once, 1 to this.
    pub frames: u64,
    /// The one adapter they were rendered on.
    pub adapter: String,
    /// The one revision they were built from.
    pub revision: String,
}

/// Checks the shard manifests in `dir`: one shard count, every shard present once, every
/// frame of the run written by exactly one shard and its file's SHA-256 as recorded, one
/// adapter and driver, one revision, one set of settings. A clear error for the first problem.
pub fn check_manifests(dir: &Path) -> Result<MergedSequence, String> {
    let mut manifests: Vec<(String, Value)> = Vec::new();
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().to_string();
        if name.starts_with("shard-") && name.ends_with(".json") {
            let text = std::fs::read_to_string(entry.path()).map_err(|e| format!("{name}: {e}"))?;
            let value: Value =
                serde_json::from_str(&text).map_err(|e| format!("{name}: not a manifest ({e})"))?;
            manifests.push((name, value));
        }
    }
    manifests.sort_by(|a, b| a.0.cmp(&b.0));
    let Some((first_name, first)) = manifests.first() else {
        return Err(format!(
            "{}: no shard manifests (shard-*.json)",
            dir.display()
        ));
    };
    let field = |name: &str, m: &Value, key: &str| -> Result<Value, String> {
        m.pointer(key)
            .cloned()
            .ok_or_else(|| format!("{name}: no {key} in the manifest"))
    };
    let count = field(first_name, first, "/shard/count")?
        .as_u64()
        .unwrap_or(0);
    let frames = field(first_name, first, "/frames_total")?
        .as_u64()
        .unwrap_or(0);
    let mut seen_shards = BTreeMap::new();
    let mut seen_frames: BTreeMap<u64, String> = BTreeMap::new();
    for (name, m) in &manifests {
        for key in [
            "/shard/count",
            "/frames_total",
            "/adapter",
            "/driver",
            "/revision",
            "/settings",
        ] {
            let (a, b) = (field(name, m, key)?, field(first_name, first, key)?);
            if a != b {
                return Err(format!(
                    "{name} and {first_name} differ in {}: {a} against {b}; shards of one sequence must share it",
                    key.trim_start_matches('/')
                ));
            }
        }
        let index = field(name, m, "/shard/index")?.as_u64().unwrap_or(u64::MAX);
        if let Some(other) = seen_shards.insert(index, name.clone()) {
            return Err(format!(
                "shard {index} has two manifests: {other} and {name}"
            ));
        }
        let files = field(name, m, "/files")?;
        for f in files.as_array().into_iter().flatten() {
            let number = f["frame"].as_u64().unwrap_or(0);
            let file = f["file"].as_str().unwrap_or_default();
            if let Some(other) = seen_frames.insert(number, name.clone()) {
                return Err(format!(
                    "frame {number} is written by two shards: {other} and {name}"
                ));
            }
            let bytes = std::fs::read(dir.join(file))
                .map_err(|e| format!("{name}: frame {number}, {file}: {e}"))?;
            if sha256_hex(&bytes) != f["sha256"].as_str().unwrap_or_default() {
                return Err(format!(
                    "{name}: {file} does not have the SHA-256 its manifest records (written over, or cut short?)"
                ));
            }
        }
    }
    if let Some(missing) = (0..count).find(|i| !seen_shards.contains_key(i)) {
        return Err(format!(
            "shard {missing} of {count} has no manifest: it has not finished (rerun it with --shard {missing}/{count})"
        ));
    }
    if let Some(extra) = seen_shards.keys().find(|&&i| i >= count) {
        return Err(format!("shard {extra} is past the count {count}"));
    }
    if let Some(missing) = (1..=frames).find(|n| !seen_frames.contains_key(n)) {
        return Err(format!(
            "frame {missing} of {frames} is in no shard's manifest"
        ));
    }
    let text = |key: &str| {
        first
            .pointer(key)
            .and_then(Value::as_str)
            .unwrap_or("")
            .to_string()
    };
    Ok(MergedSequence {
        shards: count,
        frames,
        adapter: text("/adapter"),
        revision: text("/revision"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_resolve_with_clear_errors() {
        assert_eq!(
            parse_shard("2/4"),
            Ok(ShardSpec {
                index: Some(2),
                count: 4
            })
        );
        assert!(parse_shard("4/4").unwrap_err().contains("not below"));
        assert!(parse_shard("1/0").unwrap_err().contains("at least 1"));
        assert!(parse_shard("x/3").unwrap_err().contains("auto"));
        assert!(parse_shard("3").unwrap_err().contains("I/N"));
        let auto = parse_shard("auto/3").unwrap();
        let none = auto.resolve(|_| None).unwrap_err();
        assert!(none.contains("JOB_COMPLETION_INDEX") && none.contains("SLURM_ARRAY_TASK_ID"));
        let slurm = auto
            .resolve(|k| (k == "SLURM_ARRAY_TASK_ID").then(|| "2".to_string()))
            .unwrap();
        assert_eq!(
            (slurm.index, slurm.source.as_str()),
            (2, "SLURM_ARRAY_TASK_ID")
        );
        let past = auto.resolve(|k| (k == "JOB_COMPLETION_INDEX").then(|| "3".to_string()));
        assert!(past.unwrap_err().contains("JOB_COMPLETION_INDEX"));
        let bad = auto.resolve(|k| (k == "AWS_BATCH_JOB_ARRAY_INDEX").then(|| "one".to_string()));
        assert!(bad.unwrap_err().contains("not a whole number"));
    }

    #[test]
    fn ranges_cover_every_frame_once_in_order() {
        for frames in [0, 1, 7, 10, 240] {
            for count in 1..=6 {
                let mut next = 0;
                for index in 0..count {
                    let r = Shard {
                        index,
                        count,
                        source: String::new(),
                    }
                    .range(frames);
                    assert_eq!(r.start, next, "{frames} frames, shard {index}/{count}");
                    assert!(r.end - r.start <= frames / count + 1);
                    next = r.end;
                }
                assert_eq!(next, frames);
            }
        }
    }
}
