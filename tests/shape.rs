//! The shape of the code, checked: the README's table of laws is the laws' own
//! declarations; no two source files import each other, directly or around a circle;
//! no source file is over 600 lines and no function over 120 (tables aside).

mod common;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use truckride::elements::{LAWS, markdown_table};

/// The README's table of laws is exactly what the laws declare.
#[test]
fn the_readme_law_table_is_the_laws_declarations() {
    let readme = std::fs::read_to_string(common::root().join("README.md")).unwrap();
    let start = readme
        .find("<!-- laws: generated")
        .expect("the README marks its table of laws");
    let body = &readme[readme[start..].find('\n').unwrap() + start + 1..];
    let end = body.find("<!-- end of laws -->").expect("the table's end");
    let generated = markdown_table(LAWS);
    assert_eq!(
        &body[..end],
        generated,
        "regenerate the README's table with `truckride laws --markdown`"
    );
    // Every law is in it, and every role it may take.
    for l in LAWS {
        assert!(generated.contains(&format!("| `{}` |", l.name)));
    }
}

/// The source files of `src`, by module path.
fn modules(root: &Path) -> BTreeMap<Vec<String>, PathBuf> {
    let mut out = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let rel = p.strip_prefix(root).unwrap().with_extension("");
                let mut parts: Vec<String> = rel
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect();
                if parts.last().is_some_and(|l| l == "mod") {
                    parts.pop();
                }
                if parts == ["lib"] || parts == ["main"] {
                    parts.clear();
                }
                out.insert(parts, p);
            }
        }
    }
    out
}

/// The code of a file without comments, strings and its `#[cfg(test)]` module.
fn code(text: &str) -> String {
    let text = text.split("#[cfg(test)]").next().unwrap_or("");
    text.lines()
        .map(|l| {
            let l = match l.find("//") {
                Some(i) => &l[..i],
                None => l,
            };
            let mut out = String::new();
            let mut in_string = false;
            for c in l.chars() {
                if c == '"' {
                    in_string = !in_string;
                } else if !in_string {
                    out.push(c);
                }
            }
            out
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The modules a file names by path (`crate::a::b`, `super::c`), resolved to the longest
/// prefix that is a module; a parent's `mod child;` and a child's use of its parent's
/// items through `super` are the module tree, not imports of a sibling.
fn imports(
    me: &[String],
    is_mod_rs: bool,
    code: &str,
    all: &BTreeMap<Vec<String>, PathBuf>,
) -> BTreeSet<Vec<String>> {
    let resolve = |path: Vec<String>| -> Option<Vec<String>> {
        (1..=path.len())
            .rev()
            .map(|n| path[..n].to_vec())
            .find(|p| all.contains_key(p))
    };
    let mut out = BTreeSet::new();
    let tokens: Vec<&str> = code
        .split(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':' || c == '{' || c == ','))
        .collect();
    for t in tokens {
        for head in ["crate::", "super::"] {
            let Some(at) = t.find(head) else { continue };
            let rest = &t[at + head.len()..];
            let mut base: Vec<String> = if head == "crate::" {
                Vec::new()
            } else {
                let _ = is_mod_rs;
                me[..me.len().saturating_sub(1)].to_vec()
            };
            let mut segments: Vec<&str> = rest.split("::").collect();
            while segments.first() == Some(&"super") {
                base.pop();
                segments.remove(0);
            }
            let prefix: Vec<String> = segments
                .iter()
                .take_while(|s| !s.contains('{') && !s.is_empty())
                .map(|s| s.to_string())
                .collect();
            let mut path = base.clone();
            path.extend(prefix.clone());
            if let Some(m) = resolve(path) {
                out.insert(m);
            }
            // `use a::{b, c::d}`: each item.
            if let Some(brace) = rest.find('{') {
                for item in rest[brace + 1..].split(',') {
                    let item = item.trim_matches(|c| c == '{' || c == '}' || c == ' ');
                    let mut path = base.clone();
                    path.extend(prefix.clone());
                    path.extend(item.split("::").filter(|s| !s.is_empty()).map(String::from));
                    if let Some(m) = resolve(path) {
                        out.insert(m);
                    }
                }
            }
        }
    }
    out.remove(me);
    out
}

#[test]
fn no_two_source_files_import_each_other() {
    let src = common::root().join("src");
    let all = modules(&src);
    let mut edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for (m, p) in &all {
        let text = std::fs::read_to_string(p).unwrap();
        let is_mod = p.file_name().is_some_and(|f| f == "mod.rs");
        edges.insert(m.clone(), imports(m, is_mod, &code(&text), &all));
    }
    // A circle: a module that reaches itself.
    let mut circles = Vec::new();
    for start in edges.keys() {
        let mut seen = BTreeSet::new();
        let mut stack: Vec<(Vec<String>, Vec<Vec<String>>)> =
            vec![(start.clone(), vec![start.clone()])];
        while let Some((m, path)) = stack.pop() {
            for next in edges.get(&m).into_iter().flatten() {
                if next == start {
                    circles.push(
                        path.iter()
                            .map(|p| p.join("::"))
                            .collect::<Vec<_>>()
                            .join(" -> "),
                    );
                } else if seen.insert(next.clone()) {
                    let mut p = path.clone();
                    p.push(next.clone());
                    stack.push((next.clone(), p));
                }
            }
        }
    }
    assert!(
        circles.is_empty(),
        "import circles:\n{}",
        circles.join("\n")
    );
}

/// Most lines a source file may have: past it, a file holds more than one concept.
const MAX_FILE_LINES: usize = 600;
/// Most lines a function may have: past it, it does more than one thing.
const MAX_FUNCTION_LINES: usize = 120;
/// Functions that are tables (the URDF schema's elements and attributes), not logic.
const TABLES: [(&str, &str); 2] = [
    ("vehicle/urdf_schema.rs", "element"),
    ("vehicle/urdf_schema.rs", "schema"),
];

/// A line's code: string and character literals emptied, a `//` comment cut.
fn code_of(line: &str) -> String {
    let mut out = String::new();
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' => {
                out.push('"');
                while let Some(d) = chars.next() {
                    match d {
                        '\\' => {
                            chars.next();
                        }
                        '"' => break,
                        _ => {}
                    }
                }
                out.push('"');
            }
            // A character literal ('{', '\n'), not a lifetime ('a).
            '\'' => {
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
                    out.push_str("''");
                } else {
                    out.push('\'');
                }
            }
            '/' if chars.peek() == Some(&'/') => break,
            _ => out.push(c),
        }
    }
    out
}

/// The functions of a file with their lengths in lines (from `fn` to its closing brace).
fn function_lengths(text: &str) -> Vec<(String, usize, usize)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let code = code_of(line);
        let words: Vec<&str> = code.split_whitespace().collect();
        let Some(at) = words.iter().position(|w| *w == "fn") else {
            continue;
        };
        let before_ok = words[..at].iter().all(|w| {
            w.starts_with("pub") || ["const", "async", "unsafe", "extern", "\"C\""].contains(w)
        });
        let Some(name) = words.get(at + 1).filter(|_| before_ok) else {
            continue;
        };
        let name: String = name
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        let (mut depth, mut started) = (0i64, false);
        for (j, l) in lines.iter().enumerate().skip(i) {
            let c = code_of(l);
            for ch in c.chars() {
                match ch {
                    '{' => {
                        depth += 1;
                        started = true;
                    }
                    '}' => depth -= 1,
                    _ => {}
                }
            }
            if started && depth == 0 {
                out.push((name.clone(), i + 1, j - i + 1));
                break;
            }
            if !started && c.trim_end().ends_with(';') {
                break;
            }
        }
    }
    out
}

#[test]
fn function_lengths_are_measured_from_fn_to_its_closing_brace() {
    let text = "fn a() {\n    let s = \"}\";\n    let c = '{';\n}\npub(crate) fn b<'a>(x: &'a str) -> &'a str {\n    // }\n    x\n}\n    fn declared(&self);\n";
    let got = function_lengths(text);
    assert_eq!(got, vec![("a".to_string(), 1, 4), ("b".to_string(), 5, 4)]);
}

/// No source file is over [`MAX_FILE_LINES`] and no function over [`MAX_FUNCTION_LINES`]
/// (tables aside): each says where it is and how long.
#[test]
fn no_source_file_or_function_is_too_long() {
    let root = common::root();
    let mut too_long = Vec::new();
    let mut functions = 0;
    // The library's sources, the FMU crate's and the Python extension's.
    let files: Vec<PathBuf> = ["src", "fmu/src", "python/src"]
        .iter()
        .flat_map(|d| modules(&root.join(d)).into_values())
        .collect();
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let rel = path
            .strip_prefix(root.join("src"))
            .unwrap_or(path.strip_prefix(&root).unwrap())
            .display()
            .to_string();
        let lines = text.lines().count();
        if lines > MAX_FILE_LINES {
            too_long.push(format!("{rel}: {lines} lines (at most {MAX_FILE_LINES})"));
        }
        for (name, line, n) in function_lengths(&text) {
            functions += 1;
            if n > MAX_FUNCTION_LINES && !TABLES.contains(&(rel.as_str(), name.as_str())) {
                too_long.push(format!(
                    "{rel}:{line} fn {name}: {n} lines (at most {MAX_FUNCTION_LINES})"
                ));
            }
        }
    }
    assert!(functions > 1000, "only {functions} functions found in src");
    assert!(too_long.is_empty(), "too long:\n{}", too_long.join("\n"));
}
