//! The library's layers hold: every file of `src/` uses only modules below its own in
//! `lightbench::LAYERS`, and no two files (or modules) use each other, however indirectly.
//! Read from the sources themselves: every `crate::`, `super::` and `self::` path, in `use`
//! declarations (with their `{ }` groups) and in code, each followed through the `pub use`
//! re-exports to the file that defines what it names.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::{Path, PathBuf};

/// A file of the crate and the module it is.
struct Source {
    /// Relative to `src/`.
    file: String,
    module: Vec<String>,
    paths: Vec<Use>,
}

/// One path a file names: where it is written (the module, inline modules included), and its
/// segments as written, `crate`, `super` and `self` still in them.
struct Use {
    within: Vec<String>,
    segments: Vec<String>,
    /// A `pub use`: it re-exports what it names.
    public_use: bool,
}

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Ident(String),
    Path,
    Open,
    Close,
    Comma,
    Semi,
    Star,
    Other,
}

/// The tokens of Rust source that matter for paths; comments, strings and characters left out.
fn tokens(text: &str) -> Vec<Token> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < chars.len() {
                if chars[i] == '/' && chars.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if chars[i] == '*' && chars.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if c == 'r'
            && (next == Some('"') || next == Some('#'))
            && raw_string_end(&chars, i).is_some()
        {
            i = raw_string_end(&chars, i).unwrap();
        } else if c == 'b' && next == Some('"') {
            i = string_end(&chars, i + 1);
        } else if c == '"' {
            i = string_end(&chars, i);
        } else if c == '\'' {
            // A character ('a', '\n', '\u{..}') or a lifetime ('a).
            if next == Some('\\') {
                i += 2;
                while i < chars.len() && chars[i] != '\'' {
                    i += 1;
                }
                i += 1;
            } else if chars.get(i + 2) == Some(&'\'') {
                i += 3;
            } else {
                i += 1;
            }
        } else if c.is_whitespace() {
            i += 1;
        } else if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            out.push(Token::Ident(chars[start..i].iter().collect()));
        } else {
            out.push(match c {
                ':' if next == Some(':') => {
                    i += 1;
                    Token::Path
                }
                '{' => Token::Open,
                '}' => Token::Close,
                ',' => Token::Comma,
                ';' => Token::Semi,
                '*' => Token::Star,
                _ => Token::Other,
            });
            i += 1;
        }
    }
    out
}

/// Past the string starting with the quote at `i`.
fn string_end(chars: &[char], i: usize) -> usize {
    let mut i = i + 1;
    while i < chars.len() && chars[i] != '"' {
        if chars[i] == '\\' {
            i += 1;
        }
        i += 1;
    }
    i + 1
}

/// Past the raw string `r#"..."#` starting at `i`, if one starts there.
fn raw_string_end(chars: &[char], i: usize) -> Option<usize> {
    let mut j = i + 1;
    let mut hashes = 0;
    while chars.get(j) == Some(&'#') {
        hashes += 1;
        j += 1;
    }
    if chars.get(j) != Some(&'"') {
        return None;
    }
    j += 1;
    loop {
        if j >= chars.len() {
            return Some(j);
        }
        if chars[j] == '"' && (0..hashes).all(|k| chars.get(j + 1 + k) == Some(&'#')) {
            return Some(j + 1 + hashes);
        }
        j += 1;
    }
}

/// The paths of a use tree starting at `tokens[i]` (after `use`, or at `crate::` in code):
/// each leaf's segments, and where the tree ends.
fn use_tree(
    tokens: &[Token],
    mut i: usize,
    prefix: &[String],
    out: &mut Vec<Vec<String>>,
) -> usize {
    let mut path = prefix.to_vec();
    loop {
        match tokens.get(i) {
            Some(Token::Ident(name)) => {
                path.push(name.clone());
                i += 1;
                if tokens.get(i) == Some(&Token::Path) {
                    i += 1;
                    continue;
                }
                // `as NAME` renames the leaf; the path is what it was.
                if tokens.get(i) == Some(&Token::Ident("as".into())) {
                    i += 2;
                }
                out.push(path);
                return i;
            }
            Some(Token::Star) => {
                out.push(path);
                return i + 1;
            }
            Some(Token::Open) => {
                i += 1;
                loop {
                    match tokens.get(i) {
                        Some(Token::Close) => return i + 1,
                        Some(Token::Comma) => i += 1,
                        None => return i,
                        _ => {
                            let before = i;
                            i = use_tree(tokens, i, &path, out);
                            if i == before {
                                i += 1;
                            }
                        }
                    }
                }
            }
            _ => {
                if path.len() > prefix.len() {
                    out.push(path);
                }
                return i;
            }
        }
    }
}

fn read_source(src: &Path, file: &Path) -> Source {
    let relative = file
        .strip_prefix(src)
        .unwrap()
        .to_string_lossy()
        .replace('\\', "/");
    let mut module: Vec<String> = relative
        .trim_end_matches(".rs")
        .split('/')
        .map(String::from)
        .collect();
    if matches!(module.last().map(String::as_str), Some("mod" | "lib")) {
        module.pop();
    }
    let text = std::fs::read_to_string(file).unwrap();
    let tokens = tokens(&text);
    let mut paths = Vec::new();
    // Inline modules (`mod tests { .. }`): the brace depth each opened at, and its name.
    let mut inline: Vec<(usize, String)> = Vec::new();
    let mut depth = 0;
    let mut i = 0;
    while i < tokens.len() {
        let within: Vec<String> = module
            .iter()
            .cloned()
            .chain(inline.iter().map(|(_, n)| n.clone()))
            .collect();
        match &tokens[i] {
            Token::Open => depth += 1,
            Token::Close => {
                depth -= 1;
                if inline.last().is_some_and(|(d, _)| *d == depth) {
                    inline.pop();
                }
            }
            Token::Ident(word) if word == "mod" => {
                if let (Some(Token::Ident(name)), Some(Token::Open)) =
                    (tokens.get(i + 1), tokens.get(i + 2))
                {
                    inline.push((depth, name.clone()));
                    depth += 1;
                    i += 3;
                    continue;
                }
            }
            Token::Ident(word) if word == "use" => {
                let public_use = i > 0 && tokens[i - 1] == Token::Ident("pub".into());
                let mut leaves = Vec::new();
                let end = use_tree(&tokens, i + 1, &[], &mut leaves);
                for segments in leaves {
                    paths.push(Use {
                        within: within.clone(),
                        segments,
                        public_use,
                    });
                }
                i = end.max(i + 1);
                continue;
            }
            Token::Ident(word)
                if matches!(word.as_str(), "crate" | "super" | "self")
                    && tokens.get(i + 1) == Some(&Token::Path)
                    && (i == 0 || tokens[i - 1] != Token::Path) =>
            {
                let mut leaves = Vec::new();
                let end = use_tree(&tokens, i, &[], &mut leaves);
                for segments in leaves {
                    paths.push(Use {
                        within: within.clone(),
                        segments,
                        public_use: false,
                    });
                }
                i = end.max(i + 1);
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    Source {
        file: relative,
        module,
        paths,
    }
}

/// Every `.rs` file under `dir`.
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

/// The crate's files, by module, and what each file uses: file → the files it uses.
struct Crate {
    files: BTreeMap<Vec<String>, String>,
    uses: BTreeMap<String, BTreeSet<String>>,
}

impl Crate {
    fn read(src: &Path) -> Crate {
        let mut found = Vec::new();
        rust_files(src, &mut found);
        let sources: Vec<Source> = found
            .iter()
            .filter(|f| !f.ends_with("main.rs") || f.parent() != Some(src))
            .map(|f| read_source(src, f))
            .collect();
        let files: BTreeMap<Vec<String>, String> = sources
            .iter()
            .map(|s| (s.module.clone(), s.file.clone()))
            .collect();
        // What each module re-exports: (module, name) → the absolute path it stands for.
        let mut exports: HashMap<(Vec<String>, String), Vec<String>> = HashMap::new();
        for source in &sources {
            for u in source.paths.iter().filter(|u| u.public_use) {
                if let Some(path) = absolute(&u.within, &u.segments, &files)
                    && let Some(name) = path.last()
                {
                    exports.insert((u.within.clone(), name.clone()), path);
                }
            }
        }
        let mut uses: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for source in &sources {
            let used = uses.entry(source.file.clone()).or_default();
            // A re-export is another name for what it names, not a use: what uses the name
            // uses the file it leads to.
            for u in source.paths.iter().filter(|u| !u.public_use) {
                let Some(path) = absolute(&u.within, &u.segments, &files) else {
                    continue;
                };
                if let Some(file) = defining_file(&path, &files, &exports, 0)
                    && file != source.file
                {
                    used.insert(file);
                }
            }
        }
        Crate { files, uses }
    }
}

/// `segments` written in module `within` as a path from the crate's root; None for paths
/// outside the crate (std, other crates).
fn absolute(
    within: &[String],
    segments: &[String],
    files: &BTreeMap<Vec<String>, String>,
) -> Option<Vec<String>> {
    let first = segments.first()?;
    let mut path: Vec<String> = match first.as_str() {
        "crate" => Vec::new(),
        "self" => within.to_vec(),
        "super" => {
            let mut base = within.to_vec();
            let mut rest = segments;
            while rest.first().is_some_and(|s| s == "super") {
                base.pop();
                rest = &rest[1..];
            }
            base.extend(rest.iter().cloned());
            return Some(base);
        }
        // A child module used by its name (`use light::Light;` in scene/mod.rs).
        name => {
            let mut child = within.to_vec();
            child.push(name.to_string());
            if !files.contains_key(&child) {
                return None;
            }
            within.to_vec()
        }
    };
    let skip = usize::from(matches!(first.as_str(), "crate" | "self"));
    path.extend(segments[skip..].iter().cloned());
    Some(path)
}

/// The file that defines what `path` names: the deepest module file on it, followed through
/// that module's re-exports.
fn defining_file(
    path: &[String],
    files: &BTreeMap<Vec<String>, String>,
    exports: &HashMap<(Vec<String>, String), Vec<String>>,
    hops: usize,
) -> Option<String> {
    let depth = (0..=path.len())
        .rev()
        .find(|&n| files.contains_key(&path[..n]))?;
    let module = &path[..depth];
    if let Some(name) = path.get(depth)
        && hops < 8
        && let Some(target) = exports.get(&(module.to_vec(), name.clone()))
    {
        return defining_file(target, files, exports, hops + 1);
    }
    files.get(module).cloned()
}

/// The circles of a graph: each set of two or more nodes that reach one another.
fn circles(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    let reach = |from: &String| {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from.clone()];
        while let Some(node) = stack.pop() {
            for next in graph.get(&node).into_iter().flatten() {
                if seen.insert(next.clone()) {
                    stack.push(next.clone());
                }
            }
        }
        seen
    };
    let reaches: BTreeMap<&String, BTreeSet<String>> =
        graph.keys().map(|n| (n, reach(n))).collect();
    let mut found: Vec<Vec<String>> = Vec::new();
    let mut placed = BTreeSet::new();
    for node in graph.keys() {
        if placed.contains(node) || !reaches[node].contains(node) {
            continue;
        }
        let circle: Vec<String> = reaches[node]
            .iter()
            .filter(|other| reaches.get(other).is_some_and(|r| r.contains(node)))
            .cloned()
            .collect();
        placed.extend(circle.iter().cloned());
        found.push(circle);
    }
    found
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Why the crate's layering does not hold, a line a problem; empty when it does.
fn problems(src: &Path, layers: &[&str]) -> Vec<String> {
    let krate = Crate::read(src);
    let mut problems = Vec::new();
    let top = |file: &str| file.split(['/', '.']).next().unwrap_or("").to_string();
    let rank = |module: &str| layers.iter().position(|l| *l == module);
    for module in krate.files.keys().filter(|m| m.len() == 1) {
        if rank(&module[0]).is_none() {
            problems.push(format!(
                "module `{}` is not in lightbench::LAYERS",
                module[0]
            ));
        }
    }
    for (file, used) in &krate.uses {
        let from = top(file);
        for to_file in used {
            let to = top(to_file);
            if from == to || from == "lib" {
                continue;
            }
            if let (Some(a), Some(b)) = (rank(&from), rank(&to))
                && b > a
            {
                problems.push(format!(
                    "{file} uses {to_file}: `{from}` is below `{to}` and may use only the modules under it"
                ));
            }
        }
    }
    let files: BTreeMap<String, BTreeSet<String>> = krate
        .uses
        .iter()
        .filter(|(f, _)| f.as_str() != "lib.rs")
        .map(|(f, u)| (f.clone(), u.clone()))
        .collect();
    for circle in circles(&files) {
        problems.push(format!(
            "these files use one another: {}",
            circle.join(", ")
        ));
    }
    problems
}

#[test]
fn each_module_uses_only_the_modules_below_it_and_no_files_use_one_another() {
    let found = problems(&src(), lightbench::LAYERS);
    assert!(
        found.is_empty(),
        "the layers do not hold:\n{}",
        found.join("\n")
    );
}

/// The test sees what it is for: a planted import of a higher module, a circle of two files,
/// a path in a `{ }` group, one through a re-export, and paths in comments and strings left out.
#[test]
fn the_layering_check_finds_a_planted_import_and_a_circle() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path();
    let write = |file: &str, text: &str| {
        let path = src.join(file);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    };
    write("lib.rs", "pub mod low;\npub mod high;\n");
    write(
        "low/mod.rs",
        "mod a;\nmod b;\npub use a::Thing;\n// crate::high::Nothing\nconst S: &str = \"crate::high::Nothing\";\n",
    );
    write("low/a.rs", "pub struct Thing;\n");
    write("low/b.rs", "use super::Thing;\n");
    write("high.rs", "use crate::low::Thing;\n");
    let layers = ["low", "high"];
    assert_eq!(problems(src, &layers), Vec::<String>::new());

    // A lower module using a higher one, in a group.
    write(
        "low/b.rs",
        "use super::Thing;\nuse crate::{high::{self, Other}};\n",
    );
    let found = problems(src, &layers);
    assert_eq!(
        found,
        ["low/b.rs uses high.rs: `low` is below `high` and may use only the modules under it"],
        "{found:?}"
    );

    // Two files of one module using each other (through the re-export of a::Thing).
    write("low/b.rs", "pub struct Other;\n");
    write(
        "low/a.rs",
        "pub struct Thing;\nfn f(_: super::b::Other) {}\n",
    );
    write("low/b.rs", "pub struct Other;\nfn g(_: super::Thing) {}\n");
    let found = problems(src, &layers);
    assert_eq!(
        found,
        ["these files use one another: low/a.rs, low/b.rs"],
        "{found:?}"
    );
}

/// What compiles for the web page but panics there (wasm32 has no clock, no threads and no
/// temporary folder in std): the source names none of it but where it is kept from the page.
const PANICS_IN_THE_PAGE: [(&str, &str); 6] = [
    ("std::time::Instant", "web_time::Instant"),
    ("SystemTime::now", "web_time::SystemTime::now"),
    (
        "std::env::temp_dir",
        "a folder of the page's files (page_files)",
    ),
    ("thread::Builder", "crate::guard::spawn"),
    ("thread::scope", "crate::guard::spawn"),
    ("thread::spawn", "crate::guard::spawn"),
];

/// Where a name of [`PANICS_IN_THE_PAGE`] stands in `text`, outside comments, as lines.
fn panicking_uses(file: &str, text: &str, allowed: &[(&str, &str)]) -> Vec<String> {
    let mut found = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        for (name, instead) in PANICS_IN_THE_PAGE {
            if code.contains(name) && !allowed.contains(&(file, name)) {
                found.push(format!(
                    "src/{file}:{}: {name} panics in the web page: use {instead}",
                    number + 1
                ));
            }
        }
    }
    found
}

#[test]
fn the_library_names_nothing_that_panics_in_the_web_page() {
    // guard.rs starts the desktop's threads, and a sweep's workers are threads: both kept from
    // the page by a cfg (there a sweep runs its one worker itself).
    let allowed = [
        ("guard.rs", "thread::Builder"),
        ("sweep.rs", "thread::scope"),
    ];
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    let mut found = Vec::new();
    for path in &files {
        let file = path
            .strip_prefix(src())
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let text = std::fs::read_to_string(path).unwrap();
        found.extend(panicking_uses(&file, &text, &allowed));
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
    // The check sees a use, and not one in a comment.
    let planted = "let t = std::time::Instant::now(); // not std::env::temp_dir\n";
    assert_eq!(panicking_uses("x.rs", planted, &allowed).len(), 1);
}
