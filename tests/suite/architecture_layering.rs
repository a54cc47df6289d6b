//! The layering of `src/` cannot drift: every `crate::<module>` path in the code of a
//! module (comments aside) names a module its row of the layers table in docs/method.md
//! section 10 allows, every module of `src/` has a row, and the table has no cycle; and no
//! function of `src/` is longer than a screen (120 lines).

use std::collections::{BTreeMap, BTreeSet};

use super::docs_references::{root, rust_files};

/// A row's allowed imports; `None` for "every module".
type Allowed = Option<BTreeSet<String>>;

/// The layers table: module -> the modules it may import.
fn layers(method: &str) -> BTreeMap<String, Allowed> {
    let start = method
        .find("| module | may import |")
        .expect("method.md has the layers table");
    let mut rows = BTreeMap::new();
    for line in method[start..].lines().skip(2) {
        if !line.starts_with("| `") {
            break;
        }
        let cells: Vec<&str> = line.split('|').collect();
        let module = cells[1].trim().trim_matches('`').to_string();
        let allowed = cells[2].trim();
        let allowed = (allowed != "every module").then(|| {
            allowed
                .split(',')
                .filter_map(|a| a.trim().split('`').nth(1))
                .map(str::to_string)
                .collect()
        });
        rows.insert(module, allowed);
    }
    rows
}

/// The modules `text` imports: the first segment of every `crate::` path outside
/// comments, grouped imports (`crate::{a, b::c}`) included; with their 1-based lines.
fn imports(text: &str) -> Vec<(usize, String)> {
    let mut found = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let code = line.trim_start();
        if code.starts_with("//") {
            continue;
        }
        let code = code.split(" //").next().unwrap_or(code);
        let mut rest = code;
        while let Some(i) = rest.find("crate::") {
            rest = &rest[i + "crate::".len()..];
            if let Some(group) = rest.strip_prefix('{') {
                let mut depth = 0;
                let mut item_start = true;
                for (j, c) in group.char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' if depth == 0 => break,
                        '}' => depth -= 1,
                        ',' if depth == 0 => item_start = true,
                        c if item_start && (c.is_alphabetic() || c == '_') => {
                            let name: String = group[j..]
                                .chars()
                                .take_while(|c| c.is_alphanumeric() || *c == '_')
                                .collect();
                            found.push((k + 1, name));
                            item_start = false;
                        }
                        _ => {}
                    }
                }
            } else {
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                found.push((k + 1, name));
            }
        }
    }
    found
}

/// The top-level modules of `src/` (folders and files, the crate roots aside).
fn modules() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(root().join("src"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter_map(|p| {
            let name = p.file_stem()?.to_str()?.to_string();
            (p.is_dir() || p.extension().is_some_and(|e| e == "rs")).then_some(name)
        })
        .filter(|n| n != "lib" && n != "main")
        .collect();
    names.sort();
    names
}

/// The imports of `module`'s files that its row does not allow, as messages.
fn violations(
    module: &str,
    files: &[(String, String)],
    table: &BTreeMap<String, Allowed>,
) -> Vec<String> {
    let Some(allowed) = table.get(module) else {
        return vec![format!(
            "module `{module}` has no row in the layers table of method.md section 10"
        )];
    };
    let Some(allowed) = allowed else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for (path, text) in files {
        for (line, target) in imports(text) {
            if target != module && !allowed.contains(&target) {
                out.push(format!(
                    "{path}:{line} imports `crate::{target}`, which the layers table of method.md section 10 does not allow `{module}`"
                ));
            }
        }
    }
    out
}

/// A cycle of the table, if it has one (depth-first search).
fn cycle(table: &BTreeMap<String, Allowed>) -> Option<Vec<String>> {
    fn visit(
        m: &str,
        table: &BTreeMap<String, Allowed>,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(i) = path.iter().position(|p| p == m) {
            return Some(path[i..].to_vec());
        }
        if done.contains(m) {
            return None;
        }
        path.push(m.to_string());
        if let Some(Some(allowed)) = table.get(m) {
            for next in allowed {
                if let Some(c) = visit(next, table, path, done) {
                    return Some(c);
                }
            }
        }
        path.pop();
        done.insert(m.to_string());
        None
    }
    let mut done = BTreeSet::new();
    table
        .keys()
        .find_map(|m| visit(m, table, &mut Vec::new(), &mut done))
}

#[test]
fn every_module_imports_only_what_its_layer_allows() {
    let method = std::fs::read_to_string(root().join("docs/method.md")).unwrap();
    let table = layers(&method);
    let mut problems = Vec::new();
    for module in modules() {
        let src = root().join("src");
        let dir = src.join(&module);
        let paths = if dir.is_dir() {
            rust_files(&dir)
        } else {
            vec![src.join(format!("{module}.rs"))]
        };
        let files: Vec<(String, String)> = paths
            .iter()
            .map(|p| {
                let shown = p.strip_prefix(root()).unwrap().display().to_string();
                (shown, std::fs::read_to_string(p).unwrap())
            })
            .collect();
        problems.extend(violations(&module, &files, &table));
    }
    let extra: Vec<&String> = table.keys().filter(|m| !modules().contains(m)).collect();
    assert!(
        extra.is_empty(),
        "rows for modules that do not exist: {extra:?}"
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    assert_eq!(cycle(&table), None, "the layers table has a cycle");
}

#[test]
fn the_check_finds_a_forbidden_import_a_grouped_one_and_a_cycle() {
    let method = "| module | may import |\n|---|---|\n| `spd` | - |\n| `control` | `spd` |\n| `cli` | every module |\n";
    let table = layers(method);
    assert_eq!(table.len(), 3);
    let file = |text: &str| vec![("src/control/x.rs".to_string(), text.to_string())];
    // Allowed, in a comment, or its own module: no violation.
    let fine = "use crate::spd::SpdPoint;\n/// See [`crate::sim::World`].\nuse crate::control::Task;\nuse super::Task; // crate::sim\n";
    assert_eq!(
        violations("control", &file(fine), &table),
        Vec::<String>::new()
    );
    // A forbidden path, plain and grouped.
    let bad = "use crate::spd;\nfn f() { crate::sim::World::new(); }\nuse crate::{spd::mandel, scenario::{Scenario, Target}};\n";
    assert_eq!(
        violations("control", &file(bad), &table),
        vec![
            "src/control/x.rs:2 imports `crate::sim`, which the layers table of method.md section 10 does not allow `control`".to_string(),
            "src/control/x.rs:3 imports `crate::scenario`, which the layers table of method.md section 10 does not allow `control`".to_string(),
        ]
    );
    assert_eq!(violations("cli", &file(bad), &table), Vec::<String>::new());
    assert_eq!(violations("sim", &file(fine), &table).len(), 1);
    assert_eq!(cycle(&table), None);
    let cyclic =
        layers("| module | may import |\n|---|---|\n| `a` | `b` |\n| `b` | `c` |\n| `c` | `a` |\n");
    assert_eq!(
        cycle(&cyclic),
        Some(vec!["a".into(), "b".into(), "c".into()])
    );
}

/// The longest a function of `src/` may be, in lines (signature to closing brace).
const MAX_FUNCTION_LINES: usize = 120;

/// `line` without its string and character literals and its trailing comment.
fn code_of(line: &str) -> String {
    let mut out = String::new();
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' => {
                while let Some(d) = chars.next() {
                    match d {
                        '\\' => {
                            chars.next();
                        }
                        '"' => break,
                        _ => {}
                    }
                }
                out.push_str("\"\"");
            }
            '\'' => {
                // A character literal ('x', '\n', '{'), or a lifetime ('a).
                let rest: String = chars.clone().take(3).collect();
                let literal = rest.starts_with('\\') || rest.chars().nth(1) == Some('\'');
                if literal {
                    while let Some(d) = chars.next() {
                        if d == '\\' {
                            chars.next();
                        } else if d == '\'' {
                            break;
                        }
                    }
                }
                out.push('\'');
            }
            '/' if chars.peek() == Some(&'/') => break,
            _ => out.push(c),
        }
    }
    out
}

/// The functions of `text` longer than `max` lines: name, first line, length.
fn long_functions(text: &str, max: usize) -> Vec<(String, usize, usize)> {
    let lines: Vec<String> = text.lines().map(code_of).collect();
    let mut found = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let Some(at) = line.find("fn ").filter(|&at| {
            let before = line[..at].trim();
            before.is_empty()
                || before.split_whitespace().all(|w| {
                    ["pub", "const", "unsafe", "async"].contains(&w) || w.starts_with("pub(")
                })
        }) else {
            continue;
        };
        let name: String = line[at + 3..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        let (mut depth, mut brackets, mut opened) = (0i32, 0i32, false);
        'lines: for (j, l) in lines.iter().enumerate().skip(i) {
            for c in l.chars() {
                match c {
                    '(' | '[' => brackets += 1,
                    ')' | ']' => brackets -= 1,
                    '{' => {
                        depth += 1;
                        opened = true;
                    }
                    '}' => {
                        depth -= 1;
                        if opened && depth == 0 {
                            if j - i + 1 > max {
                                found.push((name.clone(), i + 1, j - i + 1));
                            }
                            break 'lines;
                        }
                    }
                    ';' if !opened && brackets == 0 => break 'lines,
                    _ => {}
                }
            }
        }
    }
    found
}

#[test]
fn no_function_in_src_is_longer_than_a_screen() {
    let mut long = Vec::new();
    for path in rust_files(&root().join("src")) {
        let text = std::fs::read_to_string(&path).unwrap();
        for (name, line, length) in long_functions(&text, MAX_FUNCTION_LINES) {
            let shown = path.strip_prefix(root()).unwrap().display().to_string();
            long.push(format!("{shown}:{line} `{name}` has {length} lines"));
        }
    }
    assert!(
        long.is_empty(),
        "functions over {MAX_FUNCTION_LINES} lines:\n{}",
        long.join("\n")
    );
}

#[test]
fn the_length_check_counts_a_body_with_braces_in_strings_and_a_declaration_without_one() {
    let long = format!(
        "/// A doc comment with fn inside.\npub(crate) fn long(a: [u8; 2]) -> usize {{\n    let s = \"{{ not a brace\";\n    let c = '{{';\n{}    0\n}}\nfn declared(x: u8);\nfn short() {{}}\n",
        "    let _ = 1;\n".repeat(10)
    );
    assert_eq!(long_functions(&long, 12), vec![("long".to_string(), 2, 15)]);
    assert_eq!(long_functions(&long, 15), Vec::new());
}
