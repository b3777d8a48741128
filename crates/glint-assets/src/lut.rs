//! Reading 3D LUTs into a [`Lut3d`]: Adobe / Resolve `.cube` files and "strip" PNG images.
//! Every malformed input is a [`LutError`] that says what and where.

use std::fmt;
use std::path::{Path, PathBuf};

use glint_scene::Lut3d;
use glint_scene::lut::MAX_SIZE;

/// Why a LUT could not be built. Line numbers count from 1.
#[derive(Debug)]
pub enum LutError {
    /// The file could not be read (missing, unreadable, not UTF-8).
    Io {
        /// The file given to [`load_cube`].
        path: PathBuf,
        /// The read error (`InvalidData` when the file is not UTF-8).
        error: std::io::Error,
    },
    /// The file was read but its contents are invalid.
    InFile {
        /// The file given to [`load_cube`].
        path: PathBuf,
        /// What [`parse_cube`] found wrong with its contents.
        error: Box<LutError>,
    },
    /// No `LUT_3D_SIZE` line.
    MissingSize,
    /// `LUT_3D_SIZE` outside `2..=MAX_SIZE`.
    SizeOutOfRange {
        /// Line of the `LUT_3D_SIZE` keyword.
        line: usize,
        /// The size given there (entries per axis).
        size: u64,
    },
    /// A `LUT_1D_*` keyword: 1D (and combined 1D + 3D) tables are not supported.
    Unsupported1d {
        /// Line of the first `LUT_1D_*` keyword.
        line: usize,
    },
    /// A keyword that may appear once appeared again (or a domain was given twice).
    DuplicateKeyword {
        /// Line of the second occurrence.
        line: usize,
        /// `LUT_3D_SIZE`, `DOMAIN_MIN` or `DOMAIN_MAX` (`LUT_3D_INPUT_RANGE` sets both domains).
        keyword: &'static str,
    },
    /// A line had the wrong number of values (a table entry needs 3).
    ValueCount {
        /// Line with the wrong count.
        line: usize,
        /// How many values that line needs.
        expected: usize,
        /// How many it has.
        found: usize,
    },
    /// A value that does not parse as a number.
    NotANumber {
        /// Line of the token.
        line: usize,
        /// The token as written.
        token: String,
    },
    /// A value that parses but is NaN or infinite.
    NonFinite {
        /// Line of the token.
        line: usize,
        /// The token as written (e.g. `nan`, `inf`).
        token: String,
    },
    /// A domain whose minimum is not below its maximum on every channel.
    InvalidDomain {
        /// Domain minimum per RGB channel (`DOMAIN_MIN`, default 0).
        min: [f32; 3],
        /// Domain maximum per RGB channel (`DOMAIN_MAX`, default 1).
        max: [f32; 3],
    },
    /// The table does not have `size³` entries.
    EntryCount {
        /// `LUT_3D_SIZE`: entries per axis.
        size: u32,
        /// Entries needed: `size³`.
        expected: usize,
        /// Entries the table has.
        found: usize,
    },
    /// An image that is neither an `(N*N) × N` nor an `N × (N*N)` strip with `2 ≤ N ≤ MAX_SIZE`.
    StripSize {
        /// Image width, in pixels.
        width: u32,
        /// Image height, in pixels.
        height: u32,
    },
    /// The pixel buffer is not `width × height × 4` bytes.
    PixelDataLength {
        /// `width × height × 4`, in bytes.
        expected: usize,
        /// Length of the buffer given, in bytes.
        found: usize,
    },
}

impl fmt::Display for LutError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io { path, error } => write!(f, "cannot read {}: {error}", path.display()),
            Self::InFile { path, error } => write!(f, "{}: {error}", path.display()),
            Self::MissingSize => write!(f, "no LUT_3D_SIZE line"),
            Self::SizeOutOfRange { line, size } => write!(
                f,
                "line {line}: LUT_3D_SIZE {size} is outside the supported range 2..={MAX_SIZE}"
            ),
            Self::Unsupported1d { line } => write!(
                f,
                "line {line}: 1D LUTs are not supported (LUT_1D_*); only 3D .cube tables are"
            ),
            Self::DuplicateKeyword { line, keyword } => {
                write!(f, "line {line}: {keyword} given more than once")
            }
            Self::ValueCount {
                line,
                expected,
                found,
            } => write!(f, "line {line}: expected {expected} values, found {found}"),
            Self::NotANumber { line, token } => write!(f, "line {line}: {token:?} is not a number"),
            Self::NonFinite { line, token } => {
                write!(f, "line {line}: {token:?} is not a finite number")
            }
            Self::InvalidDomain { min, max } => write!(
                f,
                "domain minimum {min:?} is not below domain maximum {max:?} on every channel"
            ),
            Self::EntryCount {
                size,
                expected,
                found,
            } => write!(
                f,
                "LUT_3D_SIZE {size} needs {expected} table entries, found {found}"
            ),
            Self::StripSize { width, height } => write!(
                f,
                "a strip LUT image must be (N*N)×N or N×(N*N) pixels with 2 ≤ N ≤ {MAX_SIZE}, \
                 got {width}×{height}"
            ),
            Self::PixelDataLength { expected, found } => {
                write!(
                    f,
                    "expected {expected} bytes of RGBA8 pixels, found {found}"
                )
            }
        }
    }
}

// The messages of wrapped errors are part of `Display`, so no `source()` (it would repeat them).
impl std::error::Error for LutError {}

/// Parses an Adobe / Resolve `.cube` 3D LUT.
///
/// Understood: `TITLE`, `LUT_3D_SIZE`, `DOMAIN_MIN`, `DOMAIN_MAX`, Resolve's
/// `LUT_3D_INPUT_RANGE min max` (the same domain on all channels), `#` comments and blank
/// lines. Keywords may come in any order but each only once. Other upper-case keywords are
/// skipped with a warning; `LUT_1D_*` is an error since 1D tables are not supported.
pub fn parse_cube(text: &str) -> Result<Lut3d, LutError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut size = None;
    let mut domain_min = None;
    let mut domain_max = None;
    let mut data = Vec::new();

    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let trimmed = raw.trim();
        // TITLE is free text that may contain '#', so it is skipped before cutting comments.
        if trimmed.starts_with('#') || trimmed.split_whitespace().next() == Some("TITLE") {
            continue;
        }
        let content = trimmed.split('#').next().unwrap_or_default();
        let mut tokens = content.split_whitespace();
        let Some(keyword) = tokens.next() else {
            continue;
        };
        match keyword {
            "LUT_3D_SIZE" => {
                let [token] = tokens_exact(line, tokens)?;
                let parsed: u64 = token.parse().map_err(|_| LutError::NotANumber {
                    line,
                    token: token.to_owned(),
                })?;
                let valid = u32::try_from(parsed)
                    .ok()
                    .filter(|n| (2..=MAX_SIZE).contains(n));
                let Some(n) = valid else {
                    return Err(LutError::SizeOutOfRange { line, size: parsed });
                };
                set_once(&mut size, n, line, "LUT_3D_SIZE")?;
            }
            "LUT_1D_SIZE" | "LUT_1D_INPUT_RANGE" => {
                return Err(LutError::Unsupported1d { line });
            }
            "DOMAIN_MIN" => {
                set_once(&mut domain_min, floats(line, tokens)?, line, "DOMAIN_MIN")?;
            }
            "DOMAIN_MAX" => {
                set_once(&mut domain_max, floats(line, tokens)?, line, "DOMAIN_MAX")?;
            }
            "LUT_3D_INPUT_RANGE" => {
                let [lo, hi] = floats(line, tokens)?;
                set_once(&mut domain_min, [lo; 3], line, "DOMAIN_MIN")?;
                set_once(&mut domain_max, [hi; 3], line, "DOMAIN_MAX")?;
            }
            // `parse` accepts "nan" and "inf", so this also routes those to `NonFinite`.
            _ if keyword.parse::<f32>().is_ok() => {
                data.push(floats(line, std::iter::once(keyword).chain(tokens))?)
            }
            _ if looks_like_keyword(keyword) => {
                log::warn!("line {line}: ignoring unknown .cube keyword {keyword}");
            }
            _ => {
                return Err(LutError::NotANumber {
                    line,
                    token: keyword.to_owned(),
                });
            }
        }
    }

    let size = size.ok_or(LutError::MissingSize)?;
    let expected = (size as usize).pow(3);
    if data.len() != expected {
        return Err(LutError::EntryCount {
            size,
            expected,
            found: data.len(),
        });
    }
    let min = domain_min.unwrap_or([0.0; 3]);
    let max = domain_max.unwrap_or([1.0; 3]);
    if (0..3).any(|c| min[c] >= max[c]) {
        return Err(LutError::InvalidDomain { min, max });
    }
    table(size, data, min, max)
}

/// Reads and parses a `.cube` file; errors name the file.
pub fn load_cube(path: impl AsRef<Path>) -> Result<Lut3d, LutError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|error| LutError::Io {
        path: path.to_path_buf(),
        error,
    })?;
    parse_cube(&text).map_err(|error| LutError::InFile {
        path: path.to_path_buf(),
        error: Box::new(error),
    })
}

/// Builds a LUT from an RGBA8 image in the common "strip" layout: `(N*N) × N` pixels, N tiles
/// side by side, tile `b` holding blue slice `b`, with x within a tile = red and y = green
/// (row 0 = green 0). The vertical variant, `N × (N*N)` with the tiles stacked top to bottom,
/// is accepted too; the two cannot be confused since `N ≥ 2`.
///
/// Values decode as `value / 255` with no sRGB conversion, and alpha is ignored: the entries
/// are exactly the stored numbers, so a strip saved from an sRGB-encoded identity holds
/// sRGB-encoded outputs. The caller decodes the PNG; `rgba8` is row-major, top row first.
pub fn lut_from_png_strip(width: u32, height: u32, rgba8: &[u8]) -> Result<Lut3d, LutError> {
    let (w, h) = (u64::from(width), u64::from(height));
    let (size, vertical) = if w == h * h {
        (height, false)
    } else if h == w * w {
        (width, true)
    } else {
        return Err(LutError::StripSize { width, height });
    };
    if !(2..=MAX_SIZE).contains(&size) {
        return Err(LutError::StripSize { width, height });
    }
    // Cannot overflow: the size check bounds the image to 65536 × 256 pixels.
    let expected = width as usize * height as usize * 4;
    if rgba8.len() != expected {
        return Err(LutError::PixelDataLength {
            expected,
            found: rgba8.len(),
        });
    }

    let n = size as usize;
    let stride = width as usize;
    let data = (0..n * n * n)
        .map(|i| {
            let (r, g, b) = (i % n, i / n % n, i / (n * n));
            let (x, y) = if vertical {
                (r, b * n + g)
            } else {
                (b * n + r, g)
            };
            let p = (y * stride + x) * 4;
            [rgba8[p], rgba8[p + 1], rgba8[p + 2]].map(|v| f32::from(v) / 255.0)
        })
        .collect();
    table(size, data, [0.0; 3], [1.0; 3])
}

/// The parsed table as a [`Lut3d`]. The parsers check sizes, counts, values and the domain
/// themselves (with line numbers); this names what [`Lut3d::from_table`] refused if it ever does.
fn table(size: u32, data: Vec<[f32; 3]>, min: [f32; 3], max: [f32; 3]) -> Result<Lut3d, LutError> {
    let (expected, found) = ((size as usize).pow(3), data.len());
    Lut3d::from_table(size, data, min, max).ok_or(if expected != found {
        LutError::EntryCount {
            size,
            expected,
            found,
        }
    } else {
        LutError::InvalidDomain { min, max }
    })
}

fn set_once<T>(
    slot: &mut Option<T>,
    value: T,
    line: usize,
    keyword: &'static str,
) -> Result<(), LutError> {
    if slot.is_some() {
        return Err(LutError::DuplicateKeyword { line, keyword });
    }
    *slot = Some(value);
    Ok(())
}

/// Exactly `N` remaining tokens.
fn tokens_exact<'a, const N: usize>(
    line: usize,
    tokens: impl Iterator<Item = &'a str>,
) -> Result<[&'a str; N], LutError> {
    let args: Vec<&str> = tokens.collect();
    let found = args.len();
    args.try_into().map_err(|_| LutError::ValueCount {
        line,
        expected: N,
        found,
    })
}

/// Exactly `N` finite floats. Every token is parsed before the count is checked, so a stray
/// word is reported as such rather than as a wrong count.
fn floats<'a, const N: usize>(
    line: usize,
    tokens: impl Iterator<Item = &'a str>,
) -> Result<[f32; N], LutError> {
    let mut values = [0.0; N];
    let mut found = 0;
    for token in tokens {
        let value: f32 = token.parse().map_err(|_| LutError::NotANumber {
            line,
            token: token.to_owned(),
        })?;
        if !value.is_finite() {
            return Err(LutError::NonFinite {
                line,
                token: token.to_owned(),
            });
        }
        if let Some(slot) = values.get_mut(found) {
            *slot = value;
        }
        found += 1;
    }
    if found != N {
        return Err(LutError::ValueCount {
            line,
            expected: N,
            found,
        });
    }
    Ok(values)
}

/// `.cube` keywords are upper-case words like `LUT_IN_VIDEO_RANGE`; anything else on a line
/// that is not a number is a broken entry, not a keyword to skip.
fn looks_like_keyword(token: &str) -> bool {
    token.starts_with(|c: char| c.is_ascii_uppercase())
        && token
            .chars()
            .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL_CUBE: &str = "\
# A hand-written 2×2×2 table with a non-default domain.
TITLE \"Small # test\"

LUT_3D_SIZE 2
DOMAIN_MIN 0 -1 0
DOMAIN_MAX 1 1 2
# r g b, red fastest
0.0 0.0 0.0
1.0 0.0 0.0
0.0 1.0 0.0
1.0 1.0 0.0   # trailing comment
0.0 0.0 1.0
1.0 0.0 1.0
0.0 1.0 1.0
0.5 0.25 0.125
";

    #[test]
    fn parses_a_small_cube() {
        let lut = parse_cube(SMALL_CUBE).unwrap();
        assert_eq!(lut.size(), 2);
        assert_eq!(lut.domain(), ([0.0, -1.0, 0.0], [1.0, 1.0, 2.0]));
        assert_eq!(lut.data()[1], [1.0, 0.0, 0.0]);
        assert_eq!(lut.data()[3], [1.0, 1.0, 0.0]);
        assert_eq!(lut.data()[7], [0.5, 0.25, 0.125]);

        // Entry order and domain are checked here; the lookup over the domain is
        // glint-reference's (`lut::sample`).
        assert_eq!(lut.data()[0], [0.0; 3]);
    }

    #[test]
    fn input_range_sets_the_domain_and_unknown_keywords_are_skipped() {
        let text = "LUT_3D_SIZE 2\nLUT_3D_INPUT_RANGE -0.5 1.5\nLUT_IN_VIDEO_RANGE\n\
                    0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n";
        let lut = parse_cube(text).unwrap();
        assert_eq!(lut.domain(), ([-0.5; 3], [1.5; 3]));
        assert_eq!(lut.data()[7], [1.0; 3]);
    }

    /// A `.cube` text: the header lines, then the entry lines.
    fn cube_with(header: &str, entries: &[&str]) -> String {
        format!("{header}\n{}\n", entries.join("\n"))
    }

    const EIGHT: [&str; 8] = [
        "0 0 0", "1 0 0", "0 1 0", "1 1 0", "0 0 1", "1 0 1", "0 1 1", "1 1 1",
    ];

    #[test]
    fn rejects_malformed_cubes() {
        let err = |text: &str| parse_cube(text).unwrap_err();

        assert!(matches!(
            err(&cube_with("TITLE \"x\"", &EIGHT)),
            LutError::MissingSize
        ));
        assert!(matches!(
            err(&cube_with("LUT_3D_SIZE 1", &EIGHT[..1])),
            LutError::SizeOutOfRange { line: 1, size: 1 }
        ));
        assert!(matches!(
            err("# big\nLUT_3D_SIZE 257\n"),
            LutError::SizeOutOfRange { line: 2, size: 257 }
        ));
        assert!(matches!(
            err("LUT_3D_SIZE two\n"),
            LutError::NotANumber { line: 1, .. }
        ));
        let one_d = err("TITLE \"1D\"\nLUT_1D_SIZE 4\n0 0 0\n");
        assert!(matches!(one_d, LutError::Unsupported1d { line: 2 }));
        assert!(one_d.to_string().contains("1D LUTs are not supported"));
        assert!(matches!(
            err(&cube_with("LUT_3D_SIZE 2", &EIGHT[..7])),
            LutError::EntryCount {
                size: 2,
                expected: 8,
                found: 7
            }
        ));
        let nine = [&EIGHT[..], &["0.5 0.5 0.5"]].concat();
        assert!(matches!(
            err(&cube_with("LUT_3D_SIZE 2", &nine)),
            LutError::EntryCount { found: 9, .. }
        ));

        // Line 1 is the size, so entry k is on line k + 2.
        let mut entries = EIGHT;
        entries[2] = "0 x 0";
        let e = err(&cube_with("LUT_3D_SIZE 2", &entries));
        assert!(matches!(&e, LutError::NotANumber { line: 4, token } if token == "x"));
        assert!(e.to_string().starts_with("line 4:"), "{e}");
        for bad in ["nan 0 0", "0 inf 0", "0 0 1e39"] {
            let mut entries = EIGHT;
            entries[5] = bad;
            let e = err(&cube_with("LUT_3D_SIZE 2", &entries));
            assert!(
                matches!(e, LutError::NonFinite { line: 7, .. }),
                "{bad}: {e}"
            );
        }
        let mut entries = EIGHT;
        entries[0] = "0 0";
        assert!(matches!(
            err(&cube_with("LUT_3D_SIZE 2", &entries)),
            LutError::ValueCount {
                line: 2,
                expected: 3,
                found: 2
            }
        ));
        let mut entries = EIGHT;
        entries[1] = "oops 0 0";
        assert!(matches!(
            err(&cube_with("LUT_3D_SIZE 2", &entries)),
            LutError::NotANumber { line: 3, .. }
        ));

        assert!(matches!(
            err(&cube_with("LUT_3D_SIZE 2\nLUT_3D_SIZE 2", &EIGHT)),
            LutError::DuplicateKeyword {
                line: 2,
                keyword: "LUT_3D_SIZE"
            }
        ));
        assert!(matches!(
            err(&cube_with("LUT_3D_SIZE 2\nDOMAIN_MIN 0 0", &EIGHT)),
            LutError::ValueCount { line: 2, .. }
        ));
        assert!(matches!(
            err(&cube_with(
                "LUT_3D_SIZE 2\nDOMAIN_MIN 0 1 0\nDOMAIN_MAX 1 1 1",
                &EIGHT
            )),
            LutError::InvalidDomain { .. }
        ));
    }

    #[test]
    fn load_cube_reads_files_and_names_them_in_errors() {
        let dir = std::env::temp_dir();
        let path = dir.join(format!("glint-lut-test-{}.cube", std::process::id()));
        std::fs::write(&path, SMALL_CUBE).unwrap();
        let loaded = load_cube(&path);
        std::fs::remove_file(&path).unwrap();
        assert_eq!(loaded.unwrap(), parse_cube(SMALL_CUBE).unwrap());

        let missing = dir.join("glint-lut-test-does-not-exist.cube");
        let e = load_cube(&missing).unwrap_err();
        assert!(matches!(e, LutError::Io { .. }));
        assert!(
            e.to_string().contains("glint-lut-test-does-not-exist.cube"),
            "{e}"
        );

        let bad = dir.join(format!("glint-lut-test-bad-{}.cube", std::process::id()));
        std::fs::write(&bad, "LUT_3D_SIZE 2\n0 0 0\n").unwrap();
        let e = load_cube(&bad).unwrap_err();
        std::fs::remove_file(&bad).unwrap();
        assert!(
            matches!(&e, LutError::InFile { error, .. } if matches!(**error, LutError::EntryCount { .. }))
        );
        assert!(e.to_string().contains("glint-lut-test-bad-"), "{e}");
    }

    /// Encodes `lut` (domain [0, 1]) as an RGBA8 strip, horizontal or vertical.
    fn strip_of(lut: &Lut3d, vertical: bool) -> (u32, u32, Vec<u8>) {
        let n = lut.size() as usize;
        let (w, h) = if vertical { (n, n * n) } else { (n * n, n) };
        let mut pixels = vec![0u8; w * h * 4];
        for (i, rgb) in lut.data().iter().enumerate() {
            let (r, g, b) = (i % n, i / n % n, i / (n * n));
            let (x, y) = if vertical {
                (r, b * n + g)
            } else {
                (b * n + r, g)
            };
            let p = (y * w + x) * 4;
            for c in 0..3 {
                pixels[p + c] = (rgb[c] * 255.0).round() as u8;
            }
            pixels[p + 3] = 255;
        }
        (w as u32, h as u32, pixels)
    }

    #[test]
    fn png_strips_round_trip() {
        let identity = Lut3d::identity(8);
        for vertical in [false, true] {
            let (w, h, pixels) = strip_of(&identity, vertical);
            let lut = lut_from_png_strip(w, h, &pixels).unwrap();
            assert_eq!(lut.size(), 8);
            assert_eq!(lut.domain(), ([0.0; 3], [1.0; 3]));
            for (got, want) in lut.data().iter().zip(identity.data()) {
                for c in 0..3 {
                    assert!(
                        (got[c] - want[c]).abs() <= 1.0 / 255.0,
                        "vertical {vertical}: {got:?} vs {want:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn png_strip_layout_is_pinned() {
        // A 2-strip (4×2): pixel (x, y) → r = x % 2, g = y, b = x / 2. Give each pixel a unique
        // red value and check where it lands.
        let mut pixels = vec![0u8; 4 * 2 * 4];
        for y in 0..2 {
            for x in 0..4 {
                pixels[(y * 4 + x) * 4] = (10 * (y * 4 + x)) as u8;
            }
        }
        let lut = lut_from_png_strip(4, 2, &pixels).unwrap();
        let red_at =
            |r: usize, g: usize, b: usize| (lut.data()[r + g * 2 + b * 4][0] * 255.0).round();
        assert_eq!(red_at(1, 0, 0), 10.0); // x 1, y 0
        assert_eq!(red_at(0, 1, 0), 40.0); // x 0, y 1
        assert_eq!(red_at(0, 0, 1), 20.0); // x 2, y 0
        assert_eq!(red_at(1, 1, 1), 70.0); // x 3, y 1
    }

    #[test]
    fn png_strip_rejects_bad_dimensions() {
        let pixels = vec![0u8; 64 * 64 * 4];
        for (w, h) in [
            (64, 64),
            (16, 4 * 4 + 1),
            (1, 1),
            (0, 0),
            (257 * 257, 257),
            (65536 * 2, 512 * 2),
        ] {
            let len = w as usize * h as usize * 4;
            let buffer = if len <= pixels.len() {
                &pixels[..len]
            } else {
                &pixels[..]
            };
            let e = lut_from_png_strip(w, h, buffer).unwrap_err();
            assert!(matches!(e, LutError::StripSize { .. }), "{w}×{h}: {e}");
        }
        assert!(matches!(
            lut_from_png_strip(16, 4, &pixels[..10]).unwrap_err(),
            LutError::PixelDataLength {
                expected: 256,
                found: 10
            }
        ));
    }
}
