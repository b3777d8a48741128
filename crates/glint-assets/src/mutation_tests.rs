//! A loader no file can crash: deterministic mutants of the project's own assets (truncations,
//! byte flips, lies in GLB chunk lengths, JSON values replaced by huge, negative, fractional,
//! wrong-type and out-of-range ones; broken PNGs and `.cube` LUTs), each of which must load or
//! end in an error, never a panic. A failure lists every mutant that panicked and how it was made.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use hecs::World;

use crate::{AssetError, LoadOptions, decode_texture, load_gltf_slice, parse_cube};

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}

/// xorshift64*: the same mutants on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Runs `load` on each mutant; returns the descriptions of those that panicked.
fn panics<T>(mutants: &[(String, Vec<u8>)], load: impl Fn(&[u8]) -> T) -> Vec<String> {
    mutants
        .iter()
        .filter(|(_, bytes)| catch_unwind(AssertUnwindSafe(|| drop(load(bytes)))).is_err())
        .map(|(what, _)| what.clone())
        .collect()
}

/// Truncations at `count` lengths spread over the file, and `count` copies with one to four
/// bytes flipped.
fn truncations_and_flips(
    name: &str,
    bytes: &[u8],
    count: usize,
    rng: &mut Rng,
) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for k in 0..count {
        let len = bytes.len() * k / count;
        out.push((
            format!("{name} truncated to {len} bytes"),
            bytes[..len].to_vec(),
        ));
    }
    for _ in 0..count {
        let mut m = bytes.to_vec();
        let mut what = format!("{name} with bytes flipped at");
        for _ in 0..1 + rng.below(4) {
            let at = rng.below(m.len());
            m[at] ^= 1 + rng.below(255) as u8;
            what.push_str(&format!(" {at}"));
        }
        out.push((what, m));
    }
    out
}

/// The byte ranges of the JSON's number literals.
fn numbers(json: &str) -> Vec<(usize, usize)> {
    let b = json.as_bytes();
    let mut out = Vec::new();
    let mut in_string = false;
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'"' if i == 0 || b[i - 1] != b'\\' => in_string = !in_string,
            c if !in_string && (c == b'-' || c.is_ascii_digit()) => {
                let start = i;
                while i < b.len() && matches!(b[i], b'-' | b'+' | b'.' | b'e' | b'E' | b'0'..=b'9')
                {
                    i += 1;
                }
                out.push((start, i));
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    out
}

/// Values a lying file puts where a number was.
const LIES: &[&str] = &[
    "4294967295",
    "18446744073709551616",
    "-1",
    "-2147483648",
    "0",
    "0.5",
    "1e308",
    "-1e308",
    "5126",
    "5121",
    "\"x\"",
    "null",
    "[]",
    "{}",
    "true",
];

/// Each number of `json` (a spread of `count` of them) replaced by each lie in turn, and the
/// component types and accessor types the loader must refuse by name.
fn json_lies(json: &str, count: usize, rng: &mut Rng) -> Vec<(String, Vec<u8>)> {
    let spans = numbers(json);
    let mut out = Vec::new();
    for k in 0..count {
        let (start, end) = spans[spans.len() * k / count];
        let lie = LIES[rng.below(LIES.len())];
        let mut m = String::with_capacity(json.len());
        m.push_str(&json[..start]);
        m.push_str(lie);
        m.push_str(&json[end..]);
        out.push((
            format!("number at {start} ({}) → {lie}", &json[start..end]),
            m.into_bytes(),
        ));
    }
    // Wrong component types and shapes for every use, one accessor at a time.
    for (from, to) in [
        ("\"componentType\":5123", "\"componentType\":5126"),
        ("\"componentType\":5126", "\"componentType\":5121"),
        ("\"componentType\":5126", "\"componentType\":5122"),
        ("\"componentType\":5126", "\"componentType\":5125"),
        ("\"type\":\"VEC3\"", "\"type\":\"SCALAR\""),
        ("\"type\":\"VEC3\"", "\"type\":\"MAT4\""),
        ("\"type\":\"VEC2\"", "\"type\":\"VEC4\""),
        ("\"type\":\"SCALAR\"", "\"type\":\"VEC3\""),
        ("\"byteStride\":12", "\"byteStride\":3"),
    ] {
        for (n, (at, _)) in json.match_indices(from).enumerate() {
            let mut m = json.to_string();
            m.replace_range(at..at + from.len(), to);
            out.push((format!("{from} → {to} (occurrence {n})"), m.into_bytes()));
        }
    }
    out
}

/// `json` and `bin` as one GLB, chunk lengths given (`None`: the true ones).
fn glb(json: &[u8], bin: &[u8], lengths: (Option<u32>, Option<u32>, Option<u32>)) -> Vec<u8> {
    let mut json = json.to_vec();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut bin = bin.to_vec();
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = (12 + 8 + json.len() + 8 + bin.len()) as u32;
    let mut out = Vec::new();
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend(lengths.0.unwrap_or(total).to_le_bytes());
    out.extend(lengths.1.unwrap_or(json.len() as u32).to_le_bytes());
    out.extend(0x4E4F_534Au32.to_le_bytes());
    out.extend(&json);
    out.extend(lengths.2.unwrap_or(bin.len() as u32).to_le_bytes());
    out.extend(0x004E_4942u32.to_le_bytes());
    out.extend(&bin);
    out
}

/// The project's `bumps.gltf`, compacted (so the replacements above find their patterns), and
/// its binary buffer.
fn bumps() -> (String, Vec<u8>) {
    scene("bumps")
}

/// The project's scene `name` (`assets/scenes/{name}.gltf`), compacted, and its buffer.
fn scene(name: &str) -> (String, Vec<u8>) {
    let dir = assets().join("scenes");
    let json = std::fs::read_to_string(dir.join(format!("{name}.gltf"))).expect("the scene");
    let bin = std::fs::read(dir.join(format!("{name}.bin"))).expect("its buffer");
    let compact: String = {
        let mut in_string = false;
        json.chars()
            .filter(|&c| {
                if c == '"' {
                    in_string = !in_string;
                }
                in_string || !c.is_whitespace()
            })
            .collect()
    };
    (compact, bin)
}

/// Loads a mutant: `Ok`, or the kind of error it ended in.
fn load_gltf_bytes(bytes: &[u8]) -> Result<(), &'static str> {
    let options = LoadOptions::default();
    let dir = assets().join("scenes");
    match load_gltf_slice(bytes, Some(&dir), &mut World::new(), &options) {
        Ok(_) => Ok(()),
        Err(e) => Err(match e {
            AssetError::Glb { .. } => "GLB",
            AssetError::Json { .. } => "JSON",
            AssetError::Invalid { .. } => "invalid",
            AssetError::Buffer { .. } => "buffer",
            AssetError::Accessor { .. } => "accessor",
            AssetError::Mesh { .. } => "mesh",
            _ => "other",
        }),
    }
}

#[test]
fn the_originals_load() {
    let (json, bin) = bumps();
    load_gltf_slice(
        json.as_bytes(),
        Some(&assets().join("scenes")),
        &mut World::new(),
        &LoadOptions::default(),
    )
    .expect("bumps.gltf loads");
    let as_glb = glb(
        json.replace("\"uri\":\"bumps.bin\",", "").as_bytes(),
        &bin,
        (None, None, None),
    );
    load_gltf_slice(
        &as_glb,
        Some(&assets().join("scenes")),
        &mut World::new(),
        &LoadOptions::default(),
    )
    .expect("bumps as a GLB loads");
}

#[test]
fn no_mutant_of_a_gltf_or_glb_panics_the_loader() {
    let (json, bin) = bumps();
    assert!(
        json.contains("\"uri\":\"bumps.bin\","),
        "the buffer is external"
    );
    let glb_json = json.replace("\"uri\":\"bumps.bin\",", "");
    let mut rng = Rng(0x5EED_0F61_1A7E);
    let mut mutants = json_lies(&json, 160, &mut rng);
    // The same lies inside a GLB, whose buffer is the BIN chunk.
    let in_glb: Vec<(String, Vec<u8>)> = json_lies(&glb_json, 60, &mut rng)
        .into_iter()
        .map(|(what, m)| (format!("GLB: {what}"), glb(&m, &bin, (None, None, None))))
        .collect();
    mutants.extend(in_glb);
    let whole = glb(glb_json.as_bytes(), &bin, (None, None, None));
    mutants.extend(truncations_and_flips("GLB", &whole, 80, &mut rng));
    mutants.extend(truncations_and_flips(
        ".gltf",
        json.as_bytes(),
        40,
        &mut rng,
    ));
    let json_len = glb_json.len().next_multiple_of(4) as u32;
    let bin_len = bin.len().next_multiple_of(4) as u32;
    for (what, lengths) in [
        ("total length 0", (Some(0), None, None)),
        ("total length huge", (Some(u32::MAX), None, None)),
        ("total length short", (Some(40), None, None)),
        ("JSON chunk length 0", (None, Some(0), None)),
        ("JSON chunk length huge", (None, Some(u32::MAX - 3), None)),
        ("JSON chunk length + 4", (None, Some(json_len + 4), None)),
        ("JSON chunk length odd", (None, Some(json_len - 1), None)),
        ("BIN chunk length 0", (None, None, Some(0))),
        ("BIN chunk length huge", (None, None, Some(u32::MAX - 3))),
        ("BIN chunk length − 4", (None, None, Some(bin_len - 4))),
        ("BIN chunk length + 4", (None, None, Some(bin_len + 4))),
    ] {
        mutants.push((
            format!("GLB {what}"),
            glb(glb_json.as_bytes(), &bin, lengths),
        ));
    }
    println!("{} mutants", mutants.len());
    assert!(
        mutants.len() >= 400,
        "a few hundred mutants: {}",
        mutants.len()
    );
    let panicked = panics(&mutants, load_gltf_bytes);
    // The mutants must reach past the parser: many load, many fail in the loader's own checks.
    let mut outcomes: std::collections::BTreeMap<&str, usize> = Default::default();
    for (_, bytes) in &mutants {
        if let Ok(outcome) = catch_unwind(AssertUnwindSafe(|| load_gltf_bytes(bytes))) {
            *outcomes
                .entry(outcome.err().unwrap_or("loaded"))
                .or_default() += 1;
        }
    }
    println!("outcomes: {outcomes:?}");
    for kind in ["loaded", "accessor", "JSON", "GLB"] {
        let n = outcomes.get(kind).copied().unwrap_or(0);
        assert!(n >= 10, "few mutants end {kind}: {outcomes:?}");
    }
    assert!(
        panicked.is_empty(),
        "{} of {} mutants panicked the loader:\n{}",
        panicked.len(),
        mutants.len(),
        panicked.join("\n")
    );
}

/// Loads a mutant and, where it loads, plays its animations at a few times and takes the
/// frame's snapshot: what loads must also animate and extract without a panic (morph weights
/// included: every drawn one usable).
fn load_and_play(bytes: &[u8]) -> Result<(), &'static str> {
    let dir = assets().join("scenes");
    let mut world = World::new();
    load_gltf_slice(bytes, Some(&dir), &mut world, &LoadOptions::default()).map_err(|_| "error")?;
    for frame in [0, 7, 1000] {
        let mut time = glint_scene::Time::with_step(1.0 / 60.0);
        time.frame = frame;
        glint_scene::animate(&mut world, &time);
        let scene = glint_scene::extract(&world, &time);
        for d in &scene.draws {
            d.mesh.data().validate().map_err(|_| "invalid mesh")?;
            // A panic here lists the mutant as one that broke the player.
            assert!(
                d.morph.as_ref().is_none_or(|m| m.is_usable()),
                "unusable morph weights drawn"
            );
        }
    }
    Ok(())
}

#[test]
fn no_mutant_of_an_animated_skinned_or_morphed_file_panics_the_loader_or_the_player() {
    let mut rng = Rng(0x0A41_7A7E_5C1A);
    let mut mutants = Vec::new();
    for name in ["animated", "skinned", "morph"] {
        let (json, bin) = scene(name);
        let uri = format!("\"uri\":\"{name}.bin\",");
        assert!(json.contains(&uri), "{name}: the buffer is external");
        mutants.extend(
            json_lies(&json, 120, &mut rng)
                .into_iter()
                .map(|(what, m)| (format!("{name}: {what}"), m)),
        );
        let whole = glb(json.replace(&uri, "").as_bytes(), &bin, (None, None, None));
        mutants.extend(truncations_and_flips(name, &whole, 40, &mut rng));
        // The skin's and the animation's own fields, broken one at a time.
        for (from, to) in [
            ("\"skin\":0", "\"skin\":7"),
            ("\"joints\":[2,3]", "\"joints\":[]"),
            ("\"joints\":[2,3]", "\"joints\":[3,99]"),
            ("\"joints\":[2,3]", "\"joints\":[1,1]"),
            ("\"type\":\"MAT4\"", "\"type\":\"VEC4\""),
            (
                "\"interpolation\":\"LINEAR\"",
                "\"interpolation\":\"CUBICSPLINE\"",
            ),
            ("\"path\":\"rotation\"", "\"path\":\"weights\""),
            ("\"path\":\"rotation\"", "\"path\":\"scale\""),
            // The morph targets' and their weights' own fields.
            ("\"path\":\"weights\"", "\"path\":\"rotation\""),
            ("\"targets\":[{", "\"targets\":[{},{},{"),
            ("\"targets\":[", "\"targets\":[{\"POSITION\":0},"),
            ("\"POSITION\":8}", "\"POSITION\":7}"),
            ("\"POSITION\":8}", "\"POSITION\":99}"),
            ("\"NORMAL\":10}", "\"NORMAL\":6}"),
            ("\"weights\":[0.25,0]", "\"weights\":[1e39,-1e39,7]"),
            ("\"weights\":[0,0.5]", "\"weights\":[]"),
            (
                "\"interpolation\":\"STEP\"",
                "\"interpolation\":\"CUBICSPLINE\"",
            ),
            ("\"output\":12", "\"output\":11"),
        ] {
            if json.contains(from) {
                mutants.push((
                    format!("{name}: {from} → {to}"),
                    json.replace(from, to).into_bytes(),
                ));
            }
        }
    }
    println!("{} mutants", mutants.len());
    assert!(mutants.len() >= 400, "{}", mutants.len());
    let panicked = panics(&mutants, load_and_play);
    let loaded = mutants
        .iter()
        .filter(|(_, b)| {
            catch_unwind(AssertUnwindSafe(|| load_and_play(b))).is_ok_and(|r| r.is_ok())
        })
        .count();
    println!("{loaded} of them load and play");
    assert!(loaded >= 50, "few mutants reach the player: {loaded}");
    assert!(
        panicked.is_empty(),
        "{} of {} mutants panicked the loader or the player:\n{}",
        panicked.len(),
        mutants.len(),
        panicked.join("\n")
    );
}

#[test]
fn no_mutant_of_a_png_or_a_cube_lut_panics_its_decoder() {
    let mut rng = Rng(0x00C0_FFEE);
    let png = std::fs::read(assets().join("textures/checker.png")).expect("checker.png");
    let mut mutants = truncations_and_flips("checker.png", &png, 60, &mut rng);
    // A header that claims a huge image.
    let mut huge = png.clone();
    huge[16..24].copy_from_slice(&[0x7f, 0xff, 0xff, 0xff, 0x7f, 0xff, 0xff, 0xff]);
    mutants.push(("checker.png claiming 2³¹ × 2³¹".into(), huge));
    let panicked = panics(&mutants, |b| decode_texture(b, true, "mutant"));
    assert!(
        panicked.is_empty(),
        "PNG mutants panicked:\n{}",
        panicked.join("\n")
    );

    let cube = "TITLE \"warm\"\nLUT_3D_SIZE 2\nDOMAIN_MIN 0 0 0\nDOMAIN_MAX 1 1 1\n0 0 0\n1 0.1 0\n0 0.9 0.1\n1 1 0\n0.1 0 0.8\n1 0.1 0.8\n0 0.9 0.9\n1 0.95 0.85\n";
    let mut mutants = truncations_and_flips(".cube", cube.as_bytes(), 40, &mut rng);
    for lie in [
        "LUT_3D_SIZE 0",
        "LUT_3D_SIZE 4294967295",
        "LUT_3D_SIZE 1",
        "LUT_3D_SIZE -2",
        "LUT_3D_SIZE 100000",
    ] {
        mutants.push((
            format!(".cube with {lie}"),
            cube.replace("LUT_3D_SIZE 2", lie).into_bytes(),
        ));
    }
    let panicked = panics(&mutants, |b| parse_cube(&String::from_utf8_lossy(b)));
    assert!(
        panicked.is_empty(),
        ".cube mutants panicked:\n{}",
        panicked.join("\n")
    );
}
