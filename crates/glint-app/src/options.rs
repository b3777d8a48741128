//! The standard example flags.

use std::path::PathBuf;

use clap::Parser;

/// `--headless --frames N --size WxH --out FILE.png` (plus `--sequence DIR`, `--shard I/N`,
/// `--no-vsync`, `--inspector`).
#[derive(Clone, Debug, Parser)]
pub struct Options {
    /// Render offscreen (no window) and write the last frame to --out.
    #[arg(long)]
    pub headless: bool,
    /// Frames to run. Headless: one fixed step per frame (default 60). In a window: run this
    /// many frames, save the last to --out and exit (default: run until closed).
    #[arg(long)]
    pub frames: Option<u64>,
    /// Window / output size in physical pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Where to write the final frame (headless, or a window run with --frames).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Headless: render every frame and write each to DIR/frame_NNNNN.png (NNNNN: the frame
    /// index). Without it, only the frames the written one depends on are rendered.
    #[arg(long, value_name = "DIR")]
    pub sequence: Option<PathBuf>,
    /// With --sequence: render only shard I of N, a contiguous range of the frames (with the
    /// warm-up a history effect needs before it), and write a manifest beside them. I may be
    /// `auto`: read from JOB_COMPLETION_INDEX, SLURM_ARRAY_TASK_ID or
    /// AWS_BATCH_JOB_ARRAY_INDEX (a job array's task index). `glint-merge DIR` checks the whole.
    #[arg(long, value_name = "I/N", value_parser = crate::shard::parse_shard, requires = "sequence")]
    pub shard: Option<crate::shard::ShardSpec>,
    /// Present without waiting for vertical sync (toggle at run time with F2).
    #[arg(long)]
    pub no_vsync: bool,
    /// Open the inspector from the first frame (F1 toggles it). Headless, it is drawn into the
    /// written frame as the window would show it.
    #[arg(long)]
    pub inspector: bool,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            headless: false,
            frames: None,
            size: (1280, 720),
            out: None,
            sequence: None,
            shard: None,
            no_vsync: false,
            inspector: false,
        }
    }
}

impl Options {
    /// The options from the command line (`--headless --frames N --size WxH --out FILE.png`
    /// and the rest; `--help` lists them). Prints the help, or what is wrong, and exits on
    /// `--help` or a bad flag.
    pub fn from_args() -> Self {
        <Self as Parser>::parse()
    }

    /// Headless options for `frames` frames at `width`×`height`.
    pub fn headless(frames: u64, width: u32, height: u32) -> Self {
        Self {
            headless: true,
            frames: Some(frames),
            size: (width, height),
            ..Self::default()
        }
    }
}

/// Parses "WIDTHxHEIGHT" (also × or X), both sides at least 1.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X', '×'])
        .ok_or_else(|| format!("size {s:?} is not WIDTHxHEIGHT"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|e| format!("size {s:?}: {v:?} is not a whole number ({e})"))
    };
    let (w, h) = (parse(w)?, parse(h)?);
    if w == 0 || h == 0 {
        return Err(format!(
            "size {s:?} is empty: both sides must be at least 1"
        ));
    }
    Ok((w, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_parse() {
        let o = Options::parse_from([
            "x",
            "--headless",
            "--frames",
            "5",
            "--size",
            "64x32",
            "--out",
            "a.png",
        ]);
        assert!(o.headless);
        assert_eq!(o.frames, Some(5));
        assert_eq!(o.size, (64, 32));
        assert_eq!(o.out.as_deref(), Some(std::path::Path::new("a.png")));
        assert!(Options::try_parse_from(["x", "--size", "0x3"]).is_err());
    }
}
