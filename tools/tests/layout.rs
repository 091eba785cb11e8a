//! The workspace's layout (see the root Cargo.toml): every test, bench and example file in the
//! repository is a target of exactly one package, hall keeps only light dev-dependencies, and
//! no test file (over 1,500 lines) or test function (over 150) is too long to read whole, and
//! no function in src/ is over 100 lines.
//!
//! hall lists its tests and examples instead of letting cargo find them, since some files in
//! tests/, benches/ and examples/ belong to the `tools` package; without this check a new file
//! there would never build or run, and nothing would say so.

#[path = "../../tests/common/mod.rs"]
mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// How many targets of the workspace's packages have each source file (`src_path` in `cargo
/// metadata`), by canonical path.
fn target_sources() -> BTreeMap<PathBuf, usize> {
    let out = Command::new(env!("CARGO"))
        .current_dir(common::root())
        .args([
            "metadata",
            "--no-deps",
            "--format-version",
            "1",
            "--offline",
        ])
        .output()
        .expect("run cargo metadata");
    assert!(
        out.status.success(),
        "cargo metadata failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json = String::from_utf8(out.stdout).expect("cargo metadata prints UTF-8");
    let mut sources = BTreeMap::new();
    for rest in json.split("\"src_path\":\"").skip(1) {
        let path = Path::new(&rest[..rest.find('"').expect("a closing quote")]);
        // `tools` names its targets in the repository as `tools/../tests/...`.
        let path = path
            .canonicalize()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        *sources.entry(path).or_insert(0) += 1;
    }
    sources
}

/// The files cargo would take as targets in `dir`: `*.rs` and `*/main.rs`.
fn target_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        } else if path.join("main.rs").is_file() {
            files.push(path.join("main.rs"));
        }
    }
    files.sort();
    files
}

#[test]
fn every_test_bench_and_example_file_is_a_target_of_one_package() {
    let root = common::root();
    let sources = target_sources();
    let mut problems = Vec::new();
    for dir in ["tests", "benches", "examples", "tools/tests"] {
        for file in target_files(&root.join(dir)) {
            let n = sources
                .get(&file.canonicalize().unwrap())
                .copied()
                .unwrap_or(0);
            if n != 1 {
                problems.push(format!(
                    "{} is the source of {n} targets",
                    file.strip_prefix(root).unwrap().display()
                ));
            }
        }
    }
    assert!(
        problems.is_empty(),
        "{}\nList it once: in Cargo.toml if it needs only hall's dev-dependencies, otherwise in \
         tools/Cargo.toml with `path = \"../...\"` (tools/tests is found by cargo).",
        problems.join("\n")
    );
}

/// Cargo builds every dev-dependency of a package for each of its examples, so each one added to
/// hall is built by the main job (`cargo run --release --example render`). The render
/// writes PNGs with image, the texture example and tests/trace.rs use rayon; approx (a few hundred
/// milliseconds) serves the unit tests.
#[test]
fn hall_has_only_light_dev_dependencies() {
    const LIGHT: [&str; 4] = ["approx", "hall", "image", "rayon"];
    let manifest = include_str!("../../Cargo.toml");
    let mut in_section = false;
    let mut found = Vec::new();
    for line in manifest.lines().map(str::trim) {
        if let Some(name) = line.strip_prefix("[dev-dependencies.") {
            found.push(name.trim_end_matches(']').to_string());
            in_section = false;
        } else if line.starts_with('[') {
            in_section = line == "[dev-dependencies]";
        } else if in_section && !line.is_empty() && !line.starts_with('#') {
            found.push(line.split(['=', '.', ' ']).next().unwrap().to_string());
        }
    }
    found.sort();
    assert_eq!(
        found, LIGHT,
        "hall's dev-dependencies changed: a new one builds for every example, the main job \
         included. Put the targets that need it in tools/Cargo.toml instead, or, if it is as \
         light as these, add it here"
    );
}

/// The longest test file and test function the suite allows: a reader finds a check by its
/// file and reads a test whole. A long table is data plus one loop, not a long function.
const MAX_TEST_FILE_LINES: usize = 1500;
const MAX_TEST_FN_LINES: usize = 150;

/// Files over those limits whose split is under way (each must still be over one, so that the
/// entry goes once the file is split).
const PENDING_SPLITS: [&str; 0] = [];

/// `source` with its comments, strings and character literals blanked (newlines kept), so that
/// the braces and `fn`s left are the code's.
fn code_only(source: &str) -> String {
    let s: Vec<char> = source.chars().collect();
    let mut out = String::with_capacity(source.len());
    let blank = |out: &mut String, c: char| out.push(if c == '\n' { '\n' } else { ' ' });
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    let mut i = 0;
    while i < s.len() {
        let c = s[i];
        let next = s.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < s.len() && s[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < s.len() {
                if s[i] == '/' && s.get(i + 1) == Some(&'*') {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if s[i] == '*' && s.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    blank(&mut out, s[i]);
                    i += 1;
                }
            }
        } else if c == 'r' && (i == 0 || !ident(s[i - 1])) && matches!(next, Some('"' | '#')) {
            // A raw string r"…" or r#"…"# (and br"…": the b is an identifier character before
            // it, so it is kept as code and the string still starts here).
            let mut j = i + 1;
            while s.get(j) == Some(&'#') {
                j += 1;
            }
            if s.get(j) != Some(&'"') {
                out.push(c);
                i += 1;
                continue;
            }
            let hashes = j - i - 1;
            let close: Vec<char> = std::iter::once('"')
                .chain(std::iter::repeat_n('#', hashes))
                .collect();
            let mut k = j + 1;
            while k < s.len() && !s[k..].starts_with(&close) {
                k += 1;
            }
            let end = (k + close.len()).min(s.len());
            for &ch in &s[i..end] {
                blank(&mut out, ch);
            }
            i = end;
        } else if c == '"' {
            blank(&mut out, c);
            i += 1;
            while i < s.len() && s[i] != '"' {
                if s[i] == '\\' {
                    blank(&mut out, s[i]);
                    i += 1;
                }
                if i < s.len() {
                    blank(&mut out, s[i]);
                    i += 1;
                }
            }
            if i < s.len() {
                out.push(' ');
                i += 1;
            }
        } else if c == '\'' && (next == Some('\\') || s.get(i + 2) == Some(&'\'')) {
            // A character literal ('x', '\n', '\u{…}'); otherwise a lifetime, kept as code.
            blank(&mut out, c);
            i += 1;
            if s.get(i) == Some(&'\\') {
                out.push_str("  ");
                i += 2;
            }
            while i < s.len() && s[i] != '\'' {
                blank(&mut out, s[i]);
                i += 1;
            }
            if i < s.len() {
                out.push(' ');
                i += 1;
            }
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

/// Every function with a body in `source`: its name and its length in lines, from the line of
/// `fn` to the line of its closing brace.
fn function_lengths(source: &str) -> Vec<(String, usize)> {
    let code: Vec<char> = code_only(source).chars().collect();
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    let line_at = |k: usize| code[..k].iter().filter(|&&c| c == '\n').count();
    let mut found = Vec::new();
    for i in 0..code.len().saturating_sub(3) {
        if code[i..i + 3] != ['f', 'n', ' '] || (i > 0 && ident(code[i - 1])) {
            continue;
        }
        let mut j = i + 3;
        while code.get(j) == Some(&' ') {
            j += 1;
        }
        let name: String = code[j..].iter().take_while(|&&c| ident(c)).collect();
        if name.is_empty() {
            continue; // a fn pointer type, `fn (…)`
        }
        // The body's opening brace, unless a `;` at paren depth 0 says there is none.
        let (mut parens, mut open) = (0i32, None);
        for (k, &c) in code.iter().enumerate().skip(j) {
            match c {
                '(' => parens += 1,
                ')' => parens -= 1,
                ';' if parens == 0 => break,
                '{' if parens == 0 => {
                    open = Some(k);
                    break;
                }
                _ => {}
            }
        }
        let Some(open) = open else { continue };
        let mut depth = 0;
        for (k, &c) in code.iter().enumerate().skip(open) {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                _ => {}
            }
            if depth == 0 {
                found.push((name, line_at(k) - line_at(i) + 1));
                break;
            }
        }
    }
    found
}

/// Every `.rs` file under `dir`, recursively.
fn rust_files(dir: &Path, files: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, files);
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
}

#[test]
fn the_length_measure_counts_code_and_skips_comments_strings_and_characters() {
    let source = r##"
fn one_line() {}
/// A doc comment with a brace { and fn fake() {
fn three(x: impl Fn(u8) -> u8) -> u8 {
    let s = "} fn inside() { \" }";
    let r = r#"}"#; let c = '}'; let q = '\''; let l: &'static str = "";
    /* } /* nested { */ } */ x(0) }
fn signature_only(x: u8);
fn where_clause<T>(t: T) -> T
where
    T: Copy,
{
    t
}
"##;
    assert_eq!(
        function_lengths(source),
        [
            ("one_line".to_string(), 1),
            ("three".to_string(), 4),
            ("where_clause".to_string(), 6)
        ]
    );
}

#[test]
fn no_test_file_or_test_function_is_too_long_to_read_whole() {
    let root = common::root();
    let mut files = Vec::new();
    rust_files(&root.join("tests"), &mut files);
    rust_files(&root.join("tools/tests"), &mut files);
    files.sort();
    let (mut problems, mut still_pending) = (Vec::new(), Vec::new());
    for file in &files {
        let name = file.strip_prefix(root).unwrap().display().to_string();
        let source = std::fs::read_to_string(file).unwrap();
        let mut long = Vec::new();
        let lines = source.lines().count();
        if lines > MAX_TEST_FILE_LINES {
            long.push(format!(
                "{name}: {lines} lines (at most {MAX_TEST_FILE_LINES})"
            ));
        }
        for (f, n) in function_lengths(&source) {
            if n > MAX_TEST_FN_LINES {
                long.push(format!(
                    "{name}: fn {f}, {n} lines (at most {MAX_TEST_FN_LINES})"
                ));
            }
        }
        if !PENDING_SPLITS.contains(&name.as_str()) {
            problems.extend(long);
        } else if !long.is_empty() {
            still_pending.push(name);
        }
    }
    assert!(
        problems.is_empty(),
        "split these by what they check (one topic per file, a table as data plus one loop):\n{}",
        problems.join("\n")
    );
    assert_eq!(
        still_pending, PENDING_SPLITS,
        "a file in PENDING_SPLITS is within the limits now (or gone): drop it from the list"
    );
}

/// The longest function src/ allows, in lines from its `fn` line to its closing brace: a
/// reader takes in a library function whole, as pbrt's are.
const MAX_SRC_FN_LINES: usize = 100;

#[test]
fn no_function_in_src_is_over_100_lines() {
    let root = common::root();
    let mut files = Vec::new();
    rust_files(&root.join("src"), &mut files);
    files.sort();
    let mut problems = Vec::new();
    for file in &files {
        let path = file.strip_prefix(root).unwrap().display().to_string();
        let source = std::fs::read_to_string(file).unwrap();
        for (name, lines) in function_lengths(&source) {
            if lines > MAX_SRC_FN_LINES {
                problems.push(format!(
                    "{path}: fn {name}, {lines} lines (at most {MAX_SRC_FN_LINES}): split it \
                     into helpers named for what each part computes"
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
