//! The lit shader's variant preprocessor: `//#if FEATURE`, `//#else`, `//#endif` on lines of
//! their own, nestable. A feature name the caller does not know, an `//#else` or `//#endif`
//! without its `//#if`, or an `//#if` left open is an error, so a typo cannot silently turn a
//! shader path off.

/// `src` with the blocks of the features that are off (and the `//#else` blocks of those that
/// are on) removed.
pub fn preprocess(src: &str, features: &[(&str, bool)]) -> Result<String, String> {
    let mut out = String::with_capacity(src.len());
    // Per open block: whether its current branch is kept, and whether it has had its `//#else`.
    let mut keep: Vec<(bool, bool)> = Vec::new();
    for (number, line) in src.lines().enumerate() {
        let at = || format!("line {}", number + 1);
        let trimmed = line.trim();
        if let Some(name) = trimmed.strip_prefix("//#if ") {
            let name = name.trim();
            let on = features
                .iter()
                .find(|(f, _)| *f == name)
                .map(|(_, on)| *on)
                .ok_or_else(|| format!("{}: unknown feature {name:?}", at()))?;
            keep.push((on, false));
        } else if trimmed == "//#else" {
            let (branch, had_else) = keep
                .last_mut()
                .ok_or_else(|| format!("{}: //#else without //#if", at()))?;
            if *had_else {
                return Err(format!("{}: a second //#else in one block", at()));
            }
            (*branch, *had_else) = (!*branch, true);
        } else if trimmed == "//#endif" {
            keep.pop()
                .ok_or_else(|| format!("{}: //#endif without //#if", at()))?;
        } else if keep.iter().all(|(k, _)| *k) {
            out.push_str(line);
            out.push('\n');
        }
    }
    if keep.is_empty() {
        Ok(out)
    } else {
        Err(format!("{} //#if block(s) left open", keep.len()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str =
        "a\n//#if X\nx\n//#if Y\nxy\n//#else\nx-not-y\n//#endif\n//#else\nnot-x\n//#endif\nb\n";

    fn lines(x: bool, y: bool) -> Vec<String> {
        let out = preprocess(SRC, &[("X", x), ("Y", y)]).unwrap();
        out.lines().map(str::to_owned).collect()
    }

    #[test]
    fn keeps_the_branches_of_the_features_on() {
        assert_eq!(lines(true, true), ["a", "x", "xy", "b"]);
        assert_eq!(lines(true, false), ["a", "x", "x-not-y", "b"]);
        assert_eq!(lines(false, true), ["a", "not-x", "b"]);
        assert_eq!(lines(false, false), ["a", "not-x", "b"]);
    }

    #[test]
    fn typos_and_unbalanced_blocks_are_errors() {
        assert!(preprocess("//#if VELOCTY\n//#endif\n", &[("VELOCITY", true)]).is_err());
        assert!(preprocess("//#endif\n", &[]).is_err());
        assert!(preprocess("//#else\n", &[]).is_err());
        assert!(preprocess("//#if X\n", &[("X", true)]).is_err());
        let twice = "//#if X\n//#else\n//#else\n//#endif\n";
        assert!(preprocess(twice, &[("X", true)]).is_err());
    }
}
