//! Dependencies in src/ run one way: no two files import each other, as
//! docs/architecture.md says. A file imports another when a `crate::`,
//! `super::` or `self::` path in its code (outside comments) names that
//! file's module or an item the module defines or re-exports from a child.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// Every .rs file under `dir`.
fn rust_files(dir: &Path, files: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, files);
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
}

/// A file's module path below the crate: src/a/b.rs and src/a/b/mod.rs are
/// `["a", "b"]`; src/lib.rs and src/main.rs are `[]`.
fn module_of(file: &Path) -> Vec<String> {
    let relative = file.strip_prefix("src").unwrap();
    let mut parts: Vec<String> = relative
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    let last = parts.pop().unwrap();
    match last.as_str() {
        "mod.rs" | "lib.rs" | "main.rs" => {}
        name => parts.push(name.trim_end_matches(".rs").to_owned()),
    }
    parts
}

/// The code of a file without its comments (line comments and doc lines)
/// and without its unit tests, whose `super` is the file itself.
fn code_of(text: &str) -> String {
    let text = text.split("#[cfg(test)]\nmod tests").next().unwrap();
    text.lines()
        .map(|line| match line.find("//") {
            Some(at) => &line[..at],
            None => line,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// `a::{b, c::{d, e as f}}` as the paths `a::b`, `a::c::d`, `a::c::e`.
fn expand(tree: &str) -> Vec<String> {
    let tree = tree.trim();
    let Some(open) = tree.find('{') else {
        let path = tree.split(" as ").next().unwrap().trim();
        return vec![path.to_owned()];
    };
    let prefix = tree[..open].trim_end_matches("::").trim();
    let inner = &tree[open + 1..tree.rfind('}').unwrap()];
    let mut parts = Vec::new();
    let (mut depth, mut start) = (0, 0);
    for (i, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&inner[start..]);
    parts
        .into_iter()
        .filter(|p| !p.trim().is_empty())
        .flat_map(expand)
        .map(|p| {
            if p == "self" {
                prefix.to_owned()
            } else {
                format!("{prefix}::{p}")
            }
        })
        .collect()
}

/// Every `crate::`/`super::`/`self::` path in `code`, from `use` trees and
/// from paths written inline, made absolute (segments below the crate).
fn paths_in(code: &str, module: &[String]) -> Vec<Vec<String>> {
    let mut paths = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find("use ") {
        let before = rest[..at].chars().last();
        rest = &rest[at + 4..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let Some(end) = rest.find(';') else { break };
        let tree = &rest[..end];
        // A path that starts elsewhere is a child module's (`use
        // child::Name` in a module file) or another crate's, which no file
        // of this crate is.
        paths.extend(expand(tree).into_iter().map(|path| {
            if ["crate::", "super::", "self::"]
                .iter()
                .any(|p| path.starts_with(p))
            {
                path
            } else {
                format!("self::{path}")
            }
        }));
    }
    // Inline paths such as `crate::physics::ContactParty::Robot(j)`.
    for (at, _) in code.match_indices("crate::") {
        let tail: String = code[at..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
            .collect();
        // `crate::a::{` opens a `use` tree, read whole above.
        if !tail.ends_with("::") {
            paths.push(tail);
        }
    }
    paths
        .into_iter()
        .filter_map(|path| {
            let segments: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
            let mut absolute: Vec<String> = match *segments.first()? {
                "crate" => Vec::new(),
                "self" => module.to_vec(),
                "super" => {
                    // super of src/a/b.rs is `a`; of src/a/b/mod.rs, `a` too.
                    let mut parent = module.to_vec();
                    parent.pop();
                    parent
                }
                _ => return None,
            };
            absolute.extend(segments[1..].iter().map(|s| (*s).to_owned()));
            Some(absolute)
        })
        .collect()
}

struct Crate {
    /// Module path to its file.
    files: BTreeMap<Vec<String>, PathBuf>,
    /// Module path to the names it re-exports from each child: `pub use child::Name`.
    re_exports: BTreeMap<Vec<String>, BTreeMap<String, Vec<String>>>,
}

impl Crate {
    /// The file a path (below the crate) points into: the deepest module
    /// it names, followed through one re-export of the next segment.
    fn file_of(&self, path: &[String]) -> Option<&PathBuf> {
        let depth = (0..=path.len())
            .rev()
            .find(|&n| self.files.contains_key(&path[..n]))?;
        let module = &path[..depth];
        if let Some(name) = path.get(depth)
            && let Some(child) = self.re_exports.get(module).and_then(|r| r.get(name))
        {
            return self.files.get(child);
        }
        self.files.get(module)
    }
}

#[test]
fn no_two_files_in_src_import_each_other() {
    let mut files = Vec::new();
    rust_files(Path::new("src"), &mut files);
    files.retain(|f| !f.ends_with("main.rs"));
    let mut krate = Crate {
        files: BTreeMap::new(),
        re_exports: BTreeMap::new(),
    };
    let mut codes = Vec::new();
    for file in &files {
        let module = module_of(file);
        let code = code_of(&fs::read_to_string(file).unwrap());
        // `pub use child::{A, B}` in a module file re-exports from a child.
        let mut re_exports = BTreeMap::new();
        for line in code.split(';') {
            let line = line.trim();
            let Some(tree) = line.strip_prefix("pub use ") else {
                continue;
            };
            for path in expand(tree) {
                let segments: Vec<&str> = path.split("::").collect();
                if segments.len() >= 2 {
                    let from: Vec<String> = if segments[0] == "crate" {
                        segments[1..segments.len() - 1]
                            .iter()
                            .map(|s| (*s).to_owned())
                            .collect()
                    } else {
                        let mut child = module.clone();
                        child.push(segments[0].to_owned());
                        child
                    };
                    re_exports.insert(segments.last().unwrap().to_string(), from);
                }
            }
        }
        krate.re_exports.insert(module.clone(), re_exports);
        krate.files.insert(module.clone(), file.clone());
        codes.push((file.clone(), module, code));
    }
    let mut imports: BTreeMap<PathBuf, BTreeSet<PathBuf>> = BTreeMap::new();
    for (file, module, code) in &codes {
        for path in paths_in(code, module) {
            if let Some(target) = krate.file_of(&path)
                && target != file
            {
                imports
                    .entry(file.clone())
                    .or_default()
                    .insert(target.clone());
            }
        }
    }
    assert!(
        imports.values().map(BTreeSet::len).sum::<usize>() > 100,
        "the check sees the crate's imports: {imports:?}"
    );
    let circles: Vec<(&PathBuf, &PathBuf)> = imports
        .iter()
        .flat_map(|(a, targets)| targets.iter().map(move |b| (a, b)))
        .filter(|(a, b)| a < b && imports.get(*b).is_some_and(|t| t.contains(*a)))
        .collect();
    assert!(
        circles.is_empty(),
        "files that import each other: {circles:?}"
    );
}
