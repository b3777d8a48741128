//! `glint-merge DIR`: checks the sequence shards in DIR (their manifests, see
//! `glint::app::shard`): every shard present once, every frame written once with the SHA-256
//! its manifest records, one adapter and driver, one revision, one set of settings. Exits 0 and
//! says what it found, or 1 with the first problem.

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [dir] = args.as_slice() else {
        eprintln!("usage: glint-merge DIR (a --sequence folder written by --shard I/N runs)");
        std::process::exit(2);
    };
    match glint::app::shard::check_manifests(std::path::Path::new(dir)) {
        Ok(m) => println!(
            "{dir}: {} frames from {} shards, all present once, on {} at revision {}",
            m.frames, m.shards, m.adapter, m.revision
        ),
        Err(e) => {
            eprintln!("glint-merge: {e}");
            std::process::exit(1);
        }
    }
}
