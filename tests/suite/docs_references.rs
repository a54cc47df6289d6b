//! The documentation cannot drift from the tree: every backticked file path of README.md and
//! the pages of docs/ that names a file of the repository exists, every backticked
//! `module::item` names an item declared in that module of `src/`, and the module map lists
//! every file of `src/`.

use std::path::{Path, PathBuf};

/// The repository's top-level folders whose files the documentation names.
const TREE_FOLDERS: [&str; 9] = [
    "src/",
    "tests/",
    "docs/",
    "scenarios/",
    "robots/",
    "benches/",
    "fuzz/",
    "assets/",
    ".ci/",
];

/// The declarations that make a name an item of a module.
const DECLARATIONS: [&str; 9] = [
    "fn ",
    "const fn ",
    "struct ",
    "enum ",
    "const ",
    "static ",
    "type ",
    "trait ",
    "mod ",
];

/// The repository's root.
pub(crate) fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The backticked spans of `text` (on one line) with their 1-based lines.
fn backticked(text: &str) -> Vec<(usize, &str)> {
    let mut spans = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let mut parts = line.split('`');
        parts.next();
        while let (Some(inside), Some(_)) = (parts.next(), parts.next()) {
            spans.push((k + 1, inside.trim()));
        }
    }
    spans
}

/// A span that names a file or folder of the tree: path characters only, with a folder
/// separator, starting with a top-level folder or naming a Rust file (module-map paths
/// are relative to `src/`). Output files of runs (`human/figure4_sm.svg`) are neither.
fn tree_path(span: &str) -> Option<&str> {
    let path_chars = |c: char| c.is_alphanumeric() || "._-/".contains(c);
    (span.contains('/')
        && span.chars().all(path_chars)
        && (TREE_FOLDERS.iter().any(|f| span.starts_with(f)) || span.ends_with(".rs")))
    .then_some(span)
}

/// The Rust files of the module at `segments` below `src/`, if it is a module.
fn module_files(segments: &[&str]) -> Option<Vec<PathBuf>> {
    let base = segments.iter().fold(root().join("src"), |p, s| p.join(s));
    let file = base.with_extension("rs");
    if file.is_file() {
        return Some(vec![file]);
    }
    base.is_dir().then(|| rust_files(&base))
}

/// The Rust files below `dir`, sorted.
pub(crate) fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files.extend(rust_files(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
    files.sort();
    files
}

/// Whether `text` declares `name`: an item (`fn name`, `struct name`, ...) or an enum
/// variant or field (a line that starts with `name` followed by `,`, `(`, `{` or `:`).
fn declares(text: &str, name: &str) -> bool {
    let word_after = |rest: &str| !rest.starts_with(|c: char| c.is_alphanumeric() || c == '_');
    text.lines().any(|line| {
        let code = line.trim_start();
        let code = code.strip_prefix("pub(crate) ").unwrap_or(code);
        let code = code.strip_prefix("pub ").unwrap_or(code);
        DECLARATIONS.iter().any(|d| {
            code.strip_prefix(d)
                .and_then(|r| r.strip_prefix(name))
                .is_some_and(word_after)
        }) || code
            .strip_prefix(name)
            .is_some_and(|r| r.starts_with([',', '(', '{', ':']) && !r.starts_with("::"))
    })
}

/// For a span `module::...::item` (optionally `crate::`-prefixed, call parentheses
/// allowed) whose first segment is a top module of `src/`: `Err` with the reason when the
/// item is not declared in the module; `None` for any other span.
fn module_item(span: &str) -> Option<Result<(), String>> {
    let path = span.strip_prefix("crate::").unwrap_or(span);
    let path = path.split('(').next()?;
    let segments: Vec<&str> = path.split("::").collect();
    let ident = |s: &str| !s.is_empty() && s.chars().all(|c| c.is_alphanumeric() || c == '_');
    if segments.len() < 2 || !segments.iter().all(|s| ident(s)) {
        return None;
    }
    module_files(&segments[..1])?;
    let mut depth = 1;
    while depth < segments.len() && module_files(&segments[..=depth]).is_some() {
        depth += 1;
    }
    let Some(item) = segments.get(depth..).and_then(|items| items.last()) else {
        return Some(Ok(()));
    };
    let files = module_files(&segments[..depth])?;
    let found = files
        .iter()
        .any(|f| declares(&std::fs::read_to_string(f).unwrap(), item));
    Some(if found {
        Ok(())
    } else {
        Err(format!(
            "`{item}` is declared nowhere in src/{}",
            segments[..depth].join("/")
        ))
    })
}

#[test]
fn every_named_file_and_item_exists() {
    let mut missing = Vec::new();
    let mut checked = 0;
    let mut docs = vec![root().join("README.md")];
    for entry in std::fs::read_dir(root().join("docs")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "md") {
            docs.push(path);
        }
    }
    docs.sort();
    for path in &docs {
        let doc = path.strip_prefix(root()).unwrap().display();
        let text = std::fs::read_to_string(path).unwrap();
        for (line, span) in backticked(&text) {
            if let Some(path) = tree_path(span) {
                checked += 1;
                if !root().join(path).exists() && !root().join("src").join(path).exists() {
                    missing.push(format!("{doc}:{line}: `{path}` does not exist"));
                }
            } else if let Some(outcome) = module_item(span) {
                checked += 1;
                if let Err(why) = outcome {
                    missing.push(format!("{doc}:{line}: `{span}`: {why}"));
                }
            }
        }
    }
    assert!(
        checked > 300,
        "only {checked} references found: the parser lost them"
    );
    assert!(missing.is_empty(), "{}", missing.join("\n"));
}

#[test]
fn the_checks_tell_a_real_reference_from_a_drifted_one() {
    assert_eq!(module_item("control::Saturation"), Some(Ok(())));
    assert_eq!(module_item("sim::World::from_urdf_file"), Some(Ok(())));
    assert_eq!(module_item("control::pinv::NULL_RELATIVE"), Some(Ok(())));
    assert_eq!(
        module_item("control::solve_within_bounds"),
        Some(Err(
            "`solve_within_bounds` is declared nowhere in src/control".to_string()
        ))
    );
    assert_eq!(module_item("std::fs::read"), None);
    assert_eq!(tree_path("human/figure4_sm.svg"), None);
    assert_eq!(tree_path("spd/functions.rs"), Some("spd/functions.rs"));
    assert_eq!(backticked("a `x` b `y::z` c"), vec![(1, "x"), (1, "y::z")]);
}

/// The files the module map of docs/method.md section 10 lists: the first backticked name of
/// a row's first cell is a path below `src/`, the others are files of its folder.
fn module_map_files(method: &str) -> Vec<String> {
    let start = method.find("## 10. Module map").unwrap();
    let end = method.find("## 11. ").unwrap();
    let section = &method[start..end];
    let table = &section[section.find("| file | what it holds").unwrap()..];
    let mut files = Vec::new();
    for row in table.lines().filter(|l| l.starts_with("| `")) {
        let cell = row.split('|').nth(1).unwrap_or("");
        let mut folder = String::new();
        for (_, name) in backticked(cell) {
            match name.rfind('/') {
                Some(i) => {
                    folder = name[..=i].to_string();
                    files.push(name.to_string());
                }
                None => files.push(format!("{folder}{name}")),
            }
        }
    }
    files
}

/// Whether a Rust file declares anything (a `mod.rs` that only declares and re-exports its
/// files needs no row of its own).
fn declares_items(text: &str) -> bool {
    text.lines().any(|line| {
        let code = line.strip_prefix("pub ").unwrap_or(line);
        [
            "fn ", "struct ", "enum ", "const ", "static ", "type ", "trait ", "impl",
        ]
        .iter()
        .any(|d| code.starts_with(d))
    })
}

#[test]
fn the_module_map_lists_every_file_of_src_and_no_other() {
    let method = std::fs::read_to_string(root().join("docs/method.md")).unwrap();
    let listed = module_map_files(&method);
    let src = root().join("src");
    let mut unlisted = Vec::new();
    for file in rust_files(&src) {
        let relative = file
            .strip_prefix(&src)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let plain_mod = relative.ends_with("mod.rs")
            && !declares_items(&std::fs::read_to_string(&file).unwrap());
        if !(relative.ends_with("tests.rs") || plain_mod || listed.contains(&relative)) {
            unlisted.push(relative);
        }
    }
    let absent: Vec<&String> = listed.iter().filter(|f| !src.join(f).is_file()).collect();
    assert!(
        unlisted.is_empty() && absent.is_empty(),
        "files of src/ missing from method.md section 10: {unlisted:?}; listed there but absent: {absent:?}"
    );
}
