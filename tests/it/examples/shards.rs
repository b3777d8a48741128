//! Sequence shards (`--sequence DIR --shard I/N`): N processes write the bytes one process
//! writes for the whole range, with and without a history effect in the stack; a shard killed
//! midway leaves no manifest, `glint-merge` says so, and rerun it writes the same bytes; the
//! deployment files run commands the binary accepts, with the variables their scheduler sets.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::example;

const SIZE: &str = "64x36";

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target/shard-tests")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs the showcase with `args` (and `env`), which must succeed.
fn showcase(args: &[&str], env: &[(&str, &str)]) -> String {
    let mut cmd = Command::new(example("showcase"));
    cmd.args(args).current_dir(env!("CARGO_MANIFEST_DIR"));
    for name in glint::app::shard::INDEX_VARIABLES {
        cmd.env_remove(name);
    }
    for (k, v) in env {
        cmd.env(k, v);
    }
    let out = cmd.output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "showcase {args:?} failed: {stderr}");
    String::from_utf8_lossy(&out.stdout).to_string() + &stderr
}

fn sequence_args<'a>(frames: &'a str, seq: &'a Path, extra: &[&'a str]) -> Vec<String> {
    let mut args: Vec<String> = [
        "--headless",
        "--frames",
        frames,
        "--size",
        SIZE,
        "--sequence",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    args.push(seq.display().to_string());
    args.push("--out".into());
    args.push(seq.join("last.png").display().to_string());
    args.extend(extra.iter().map(|s| s.to_string()));
    args
}

/// Every frame file of `dir`, by name.
fn frames(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| {
            let name = e.file_name().to_string_lossy().to_string();
            name.starts_with("frame_") && name.ends_with(".png")
        })
        .map(|e| {
            (
                e.file_name().to_string_lossy().to_string(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    files.sort();
    files
}

fn merge(dir: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_glint-merge"))
        .arg(dir)
        .output()
        .unwrap()
}

fn assert_merges(dir: &Path, frames: u64) {
    let out = merge(dir);
    let said =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "glint-merge {}: {said}",
        dir.display()
    );
    assert!(said.contains(&format!("{frames} frames")), "{said}");
}

#[test]
fn shards_write_the_bytes_of_one_whole_run() {
    // 24 frames; with an afterimage of persistence 0.2 (a history effect, whose state depends
    // on every frame before: each shard renders from the first frame) and without (each shard
    // renders its own frames only).
    for (name, extra) in [
        ("plain", vec![]),
        ("afterimage", vec!["--afterimage", "0.2"]),
    ] {
        let whole = dir(&format!("{name}-whole"));
        let args = sequence_args("24", &whole, &extra);
        showcase(&args.iter().map(String::as_str).collect::<Vec<_>>(), &[]);
        let reference = frames(&whole);
        assert_eq!(reference.len(), 24, "{name}");
        assert_merges(&whole, 24);
        for n in [1u64, 3, 4] {
            let split = dir(&format!("{name}-{n}"));
            for i in 0..n {
                let spec = format!("{i}/{n}");
                let mut args = sequence_args("24", &split, &extra);
                args.extend(["--shard".to_string(), spec]);
                let said = showcase(&args.iter().map(String::as_str).collect::<Vec<_>>(), &[]);
                assert!(said.contains(&format!("shard {i}/{n}")), "{said}");
                if n == 4 && i == 3 {
                    assert!(said.contains("frames 19..=24 of 24"), "{said}");
                    let before = said.contains("rendering the 18 frames before them too");
                    assert_eq!(before, name == "afterimage", "{said}");
                }
            }
            assert_merges(&split, 24);
            let got = frames(&split);
            assert_eq!(got.len(), reference.len(), "{name}, {n} shards");
            for ((file, bytes), (_, want)) in got.iter().zip(&reference) {
                assert!(
                    bytes == want,
                    "{name}, {n} shards: {file} differs from the whole run's"
                );
            }
        }
    }
}

#[test]
fn a_killed_shard_leaves_no_manifest_and_its_rerun_writes_the_same_bytes() {
    let whole = dir("killed-whole");
    let args = sequence_args("100", &whole, &[]);
    showcase(&args.iter().map(String::as_str).collect::<Vec<_>>(), &[]);
    let split = dir("killed");
    let shard_args = |i: u64| {
        let mut a = sequence_args("100", &split, &[]);
        a.extend(["--shard".to_string(), format!("{i}/2")]);
        a
    };
    showcase(
        &shard_args(0).iter().map(String::as_str).collect::<Vec<_>>(),
        &[],
    );
    // Shard 1, killed once it has written its first frame.
    let mut child = Command::new(example("showcase"))
        .args(shard_args(1))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let first = split.join("frame_00051.png");
    let started = std::time::Instant::now();
    while !first.exists() && started.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(first.exists(), "shard 1 wrote nothing in 120 s");
    assert!(
        !split.join("shard-0001-of-0002.json").exists(),
        "a killed shard wrote its manifest"
    );
    let out = merge(&split);
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "glint-merge accepted a killed shard");
    assert!(said.contains("shard 1 of 2 has no manifest"), "{said}");
    // Rerun: the same bytes as the whole run, and a whole sequence.
    showcase(
        &shard_args(1).iter().map(String::as_str).collect::<Vec<_>>(),
        &[],
    );
    assert_merges(&split, 100);
    assert!(
        frames(&split) == frames(&whole),
        "the rerun shard wrote other bytes"
    );
    // A frame written over afterwards no longer matches its manifest.
    std::fs::write(split.join("frame_00003.png"), b"not a png").unwrap();
    let out = merge(&split);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("frame_00003.png"));
}

#[test]
fn auto_reads_the_job_array_index_and_refuses_without_one() {
    let seq = dir("auto");
    let mut args = sequence_args("6", &seq, &[]);
    args.extend(["--shard".to_string(), "auto/2".to_string()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let said = showcase(&args, &[("AWS_BATCH_JOB_ARRAY_INDEX", "1")]);
    assert!(
        said.contains("index from AWS_BATCH_JOB_ARRAY_INDEX"),
        "{said}"
    );
    assert!(seq.join("shard-0001-of-0002.json").exists());
    let out = Command::new(example("showcase"))
        .args(&args)
        .env_remove("JOB_COMPLETION_INDEX")
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("AWS_BATCH_JOB_ARRAY_INDEX")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("none of JOB_COMPLETION_INDEX") && !stderr.contains("panicked"),
        "{stderr}"
    );
    let out = Command::new(example("showcase"))
        .args(&args)
        .env("SLURM_ARRAY_TASK_ID", "2")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("not below the shard count 2"),
        "{stderr}"
    );
}

fn yaml(path: &str) -> yaml_rust2::Yaml {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap();
    yaml_rust2::YamlLoader::load_from_str(&text)
        .unwrap()
        .remove(0)
}

/// The value after `flag` in `args`.
fn flag<'a>(args: &'a [String], flag: &str) -> &'a str {
    let i = args
        .iter()
        .position(|a| a == flag)
        .unwrap_or_else(|| panic!("no {flag} in {args:?}"));
    &args[i + 1]
}

#[test]
fn the_kubernetes_indexed_job_runs_shards_the_binary_accepts() {
    let job = yaml("deploy/kubernetes/sequence-job.yaml");
    assert_eq!(job["kind"].as_str(), Some("Job"));
    let spec = &job["spec"];
    assert_eq!(spec["completionMode"].as_str(), Some("Indexed"));
    let completions = spec["completions"].as_i64().unwrap() as u64;
    assert!(spec["parallelism"].as_i64().unwrap() as u64 <= completions);
    let pod = &spec["template"]["spec"];
    assert_eq!(pod["restartPolicy"].as_str(), Some("Never"));
    let container = &pod["containers"][0];
    let command: Vec<String> = container["command"]
        .as_vec()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
    assert_eq!(command[0], "showcase", "the image's binary");
    assert_eq!(flag(&command, "--shard"), format!("auto/{completions}"));
    // The frames go to the mounted volume.
    let mount = container["volumeMounts"][0]["mountPath"].as_str().unwrap();
    let sequence = flag(&command, "--sequence");
    assert!(
        sequence.starts_with(mount),
        "{sequence} is not under {mount}"
    );
    let volume = container["volumeMounts"][0]["name"].as_str().unwrap();
    assert!(
        pod["volumes"]
            .as_vec()
            .unwrap()
            .iter()
            .any(|v| v["name"].as_str() == Some(volume)),
        "no volume {volume}"
    );
    // Each index as the Job runs it, at a small size and length, into a local folder.
    let local = dir("kubernetes");
    let mut args: Vec<String> = command[1..].to_vec();
    let set = |args: &mut Vec<String>, name: &str, value: String| {
        let i = args.iter().position(|a| a == name).unwrap();
        args[i + 1] = value;
    };
    set(&mut args, "--frames", "12".into());
    set(&mut args, "--size", SIZE.into());
    set(&mut args, "--sequence", local.display().to_string());
    set(
        &mut args,
        "--out",
        local.join("last.png").display().to_string(),
    );
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    for i in 0..completions {
        showcase(&args, &[("JOB_COMPLETION_INDEX", &i.to_string())]);
    }
    assert_merges(&local, 12);
}

#[test]
fn the_slurm_job_array_runs_shards_the_binary_accepts() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("deploy/slurm/sequence.sbatch");
    let script = std::fs::read_to_string(&path).unwrap();
    let array = script
        .lines()
        .find_map(|l| l.strip_prefix("#SBATCH --array="))
        .expect("an #SBATCH --array line");
    let (lo, hi) = array.split_once('-').unwrap();
    let (lo, hi): (u64, u64) = (lo.parse().unwrap(), hi.parse().unwrap());
    assert_eq!(lo, 0, "shard indices start at 0");
    let shards = script
        .lines()
        .find_map(|l| l.strip_prefix("shards="))
        .expect("a shards= line");
    assert_eq!(
        shards.parse::<u64>().unwrap(),
        hi + 1,
        "the array and the shard count agree"
    );
    let local = dir("slurm");
    for task in lo..=hi {
        let out = Command::new("bash")
            .arg(&path)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("SRUN", "env")
            .env("GLINT", example("showcase"))
            .env("FRAMES", "12")
            .env("SIZE", SIZE)
            .env("OUT", &local)
            .env("TMPDIR", &local)
            .env("SLURM_ARRAY_TASK_ID", task.to_string())
            .env_remove("JOB_COMPLETION_INDEX")
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "task {task}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    assert_merges(&local, 12);
}
