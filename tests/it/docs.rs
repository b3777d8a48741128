//! The README and the guide: every relative link and picture resolves to a file in the project,
//! every guide page is compiled as doctests (listed in `glint::guide_doctests`), the front page
//! stays a front page, and the pictures stay small.

use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
/// The front page's length (the issue asked for about 150 lines at most).
const README_MAX_LINES: usize = 150;
/// All of `docs/images/` together, in bytes: "a few hundred kB" (800 KiB until ambient
/// occlusion's pair of pictures, 2 × 256×144, took the folder past it).
const IMAGES_MAX_BYTES: u64 = 880 * 1024;

fn pages() -> Vec<PathBuf> {
    let mut pages = vec![Path::new(ROOT).join("README.md")];
    let mut guide: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join("docs"))
        .expect("docs/ exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    guide.sort();
    pages.extend(guide);
    pages
}

/// The targets of `[text](target)` and `![alt](target)` in markdown, outside code.
fn link_targets(markdown: &str) -> Vec<String> {
    let mut targets = Vec::new();
    let mut in_code = false;
    for line in markdown.lines() {
        if line.trim_start().starts_with("```") {
            in_code = !in_code;
            continue;
        }
        if in_code {
            continue;
        }
        for (i, _) in line.match_indices("src=\"") {
            let after = &line[i + 5..];
            if let Some(end) = after.find('"') {
                targets.push(after[..end].to_string());
            }
        }
        let mut rest = line;
        while let Some(i) = rest.find("](") {
            let after = &rest[i + 2..];
            let Some(end) = after.find(')') else { break };
            targets.push(after[..end].to_string());
            rest = &after[end..];
        }
    }
    targets
}

#[test]
fn every_relative_link_resolves() {
    let mut broken = Vec::new();
    let mut checked = 0;
    for page in pages() {
        let text = std::fs::read_to_string(&page).unwrap();
        for target in link_targets(&text) {
            if target.contains("://") || target.starts_with('#') {
                continue;
            }
            let file = target.split('#').next().unwrap();
            checked += 1;
            if !page.parent().unwrap().join(file).exists() {
                broken.push(format!("{}: {target}", page.display()));
            }
        }
    }
    assert!(
        broken.is_empty(),
        "links to nothing:\n{}",
        broken.join("\n")
    );
    assert!(
        checked > 20,
        "only {checked} links found: the parser is broken"
    );
}

#[test]
fn the_link_parser_sees_links_and_skips_code() {
    let md = "see [a](x.md) and ![b](img/y.png#z)\n```\n[c](in_code.md)\n```\n[d](https://e)\n\
              <img src=\"f.png\" width=\"9\">";
    assert_eq!(
        link_targets(md),
        ["x.md", "img/y.png#z", "https://e", "f.png"]
    );
}

#[test]
fn every_guide_page_is_a_doctest() {
    let lib = std::fs::read_to_string(Path::new(ROOT).join("crates/glint/src/lib.rs")).unwrap();
    for page in pages() {
        let relative = page
            .strip_prefix(ROOT)
            .unwrap()
            .to_str()
            .unwrap()
            .replace('\\', "/");
        assert!(
            lib.contains(&format!("\"{relative}\"")),
            "{relative} is not included in glint::guide_doctests, so its code is not compiled"
        );
    }
}

#[test]
fn the_readme_is_a_front_page_and_the_pictures_are_small() {
    let readme = std::fs::read_to_string(Path::new(ROOT).join("README.md")).unwrap();
    let lines = readme.lines().count();
    assert!(lines <= README_MAX_LINES, "README.md has {lines} lines");
    let images = Path::new(ROOT).join("docs/images");
    let total: u64 = std::fs::read_dir(&images)
        .expect("docs/images exists (bash docs/screenshots.sh)")
        .map(|e| e.unwrap().metadata().unwrap().len())
        .sum();
    assert!(total <= IMAGES_MAX_BYTES, "docs/images holds {total} bytes");
}
