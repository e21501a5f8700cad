//! The library's layers (issue 17): every `crate::<module>` path in `src/` must point to a
//! module of a lower layer. The layers are listed here, lowest first, so that a change of
//! layering is a visible edit of this list; a module missing from it fails the test too.
//!
//! What is read: code, not comments (doc links may name any module), with `crate::a::…`,
//! `crate::{a, b::…}` and nested braces. `super::` paths stay inside a module and are not
//! arrows between layers.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Lowest first; a module uses only modules of layers below its own.
const LAYERS: &[&[&str]] = &[
    // The unit factors, below everything.
    &["units"],
    // Free of railway terms, or a single kind of geometry.
    &["progress", "stats", "profile", "track"],
    &["contact", "network"],
    &["fleet", "wear"],
    &["operation", "vehicle"],
    &["simulate", "scenario"],
    &["planner"],
    &["validate", "calibrate"],
    &["report"],
    &["cli"],
];

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

/// The text of `source` without its comments (line comments, doc comments and block
/// comments), with string, raw-string and character literals blanked to `""` and `' '` (a
/// `//` or a path inside a literal is neither a comment nor an arrow).
fn code_of(source: &str) -> String {
    let c: Vec<char> = source.chars().collect();
    let mut out = String::with_capacity(source.len());
    let mut i = 0;
    let at = |i: usize| c.get(i).copied().unwrap_or('\0');
    while i < c.len() {
        let word_before = i > 0 && (c[i - 1].is_ascii_alphanumeric() || c[i - 1] == '_');
        match (c[i], at(i + 1)) {
            ('/', '/') => {
                while i < c.len() && c[i] != '\n' {
                    i += 1;
                }
            }
            ('/', '*') => {
                i += 2;
                while i < c.len() && !(c[i - 1] == '*' && c[i] == '/') {
                    i += 1;
                }
                i += 1;
            }
            ('r', '#' | '"') if !word_before => {
                let mut hashes = 0;
                i += 1;
                while at(i) == '#' {
                    hashes += 1;
                    i += 1;
                }
                // `r#ident` (a raw identifier) has no quote after its hashes.
                if at(i) == '"' {
                    i += 1;
                    while i < c.len() && !(c[i] == '"' && (1..=hashes).all(|k| at(i + k) == '#')) {
                        i += 1;
                    }
                    i += 1 + hashes;
                    out.push_str("\"\"");
                }
            }
            ('"', _) => {
                i += 1;
                while i < c.len() && c[i] != '"' {
                    i += if c[i] == '\\' { 2 } else { 1 };
                }
                i += 1;
                out.push_str("\"\"");
            }
            // A character literal ('"', '\'', '\\') — not a lifetime ('a).
            ('\'', '\\') => {
                // Past the quote, the backslash and the escaped character, then to the
                // closing quote ('\u{…}' is longer).
                i += 3;
                while i < c.len() && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
                out.push_str("' '");
            }
            ('\'', _) if at(i + 2) == '\'' => {
                i += 3;
                out.push_str("' '");
            }
            (ch, _) => {
                out.push(ch);
                i += 1;
            }
        }
    }
    out
}

fn identifier_at(text: &str) -> &str {
    let end = text
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(text.len());
    &text[..end]
}

/// The first path segments of the items of a `{…}` group starting at `text` (just after
/// its `{`): `a, b::c, d::{e}` gives a, b, d.
fn group_heads(text: &str) -> Vec<&str> {
    let mut heads = Vec::new();
    let mut depth = 0usize;
    let mut item_start = true;
    for (i, c) in text.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => break,
            '}' => depth -= 1,
            ',' if depth == 0 => item_start = true,
            c if item_start && (c.is_ascii_alphabetic() || c == '_') && depth == 0 => {
                heads.push(identifier_at(&text[i..]));
                item_start = false;
            }
            _ => {}
        }
    }
    heads
}

/// The top-level modules `code` names through `crate::` paths.
fn modules_used(code: &str) -> BTreeSet<String> {
    let mut used = BTreeSet::new();
    for (at, _) in code.match_indices("crate::") {
        // `railwear::crate::` does not occur; skip `$crate::` of macros and identifiers that
        // end in "crate".
        let before = code[..at].chars().next_back();
        if before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == '$') {
            continue;
        }
        let rest = &code[at + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            used.extend(group_heads(group).into_iter().map(str::to_string));
        } else {
            used.insert(identifier_at(rest).to_string());
        }
    }
    used
}

/// An arrow that runs up or sideways: (module, module it uses).
fn upward_uses(module: &str, code: &str) -> Result<Vec<String>, String> {
    let own = layer_of(module).ok_or_else(|| format!("module {module} is in no layer"))?;
    let mut wrong = Vec::new();
    for used in modules_used(code) {
        if used == module {
            continue;
        }
        match layer_of(&used) {
            Some(l) if l < own => {}
            Some(_) => wrong.push(used),
            None => return Err(format!("{module} uses {used}, which is in no layer")),
        }
    }
    Ok(wrong)
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The top-level module a file of `src/` belongs to (`None` for lib.rs and main.rs).
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let relative = file.strip_prefix(src).unwrap();
    let first = relative.components().next()?.as_os_str().to_str()?;
    match first {
        "lib.rs" | "main.rs" => None,
        f => Some(f.trim_end_matches(".rs").to_string()),
    }
}

#[test]
fn every_arrow_of_the_library_runs_down() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    let mut problems = Vec::new();
    for file in &files {
        let Some(module) = module_of(&src, file) else {
            continue;
        };
        let code = code_of(&std::fs::read_to_string(file).unwrap());
        match upward_uses(&module, &code) {
            Ok(wrong) => problems.extend(wrong.into_iter().map(|used| {
                format!(
                    "{}: {module} (layer {}) uses {used} (layer {})",
                    file.display(),
                    layer_of(&module).unwrap(),
                    layer_of(&used).unwrap()
                )
            })),
            Err(e) => problems.push(format!("{}: {e}", file.display())),
        }
    }
    assert!(
        problems.is_empty(),
        "arrows against the layers:\n{}",
        problems.join("\n")
    );
    // Every layer's module exists: a list that names a module that is gone is stale.
    let modules: BTreeSet<String> = files.iter().filter_map(|f| module_of(&src, f)).collect();
    for module in LAYERS.iter().flat_map(|l| l.iter()) {
        assert!(
            modules.contains(*module),
            "layer list names {module}, not in src/"
        );
    }
}

#[test]
fn an_upward_use_is_found() {
    // wear (layer 3) taking a planner type is the arrow the test exists to catch; the same
    // path in a comment or a string is none.
    let code = code_of(
        "use crate::contact::Side;\n\
         use crate::planner::Forecast; // crate::report::x\n\
         /// [`crate::cli`]\n\
         fn f() { let s = \"crate::validate\"; }\n",
    );
    assert_eq!(upward_uses("wear", &code).unwrap(), vec!["planner"]);
    let grouped = code_of("use crate::{profile::Profile, scenario::{Scenario, x}};");
    assert_eq!(upward_uses("fleet", &grouped).unwrap(), vec!["scenario"]);
    // Sideways (same layer) is no more allowed than up.
    assert_eq!(
        upward_uses("network", "crate::contact::Side").unwrap(),
        vec!["contact"]
    );
    assert!(upward_uses("nowhere", "").is_err());
    // Literals that hold quotes or slashes do not hide the code after them.
    let literals = code_of(
        "let q = '\"'; let s = r#\"a \"b\" // c\"#; let t = '\\\\'; let u = '\\'';\n\
         use crate::planner::x;",
    );
    assert_eq!(upward_uses("wear", &literals).unwrap(), vec!["planner"]);
}
