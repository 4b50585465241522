//! The WGSL the renderer and the viewport draw with: built in (embedded, so the binary needs
//! no files), or read from a folder (the shader lab, `--shaders DIR`). A folder's shader is
//! checked with naga before the GPU sees it; an error names the file, line and column.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use wgpu::naga;

/// The scene's shader, as built in.
pub const SCENE_WGSL: &str = include_str!("../../shaders/scene.wgsl");
/// The viewport's composite (the rendered image copied into the window), as built in.
pub const COMPOSITE_WGSL: &str = include_str!("../../shaders/composite.wgsl");

pub const SCENE_FILE: &str = "scene.wgsl";
pub const COMPOSITE_FILE: &str = "composite.wgsl";

/// The largest shader read (the built-in scene shader is 40 KiB).
pub const MAX_SHADER_BYTES: u64 = 1 << 20;
/// The deepest nesting of brackets (`(`, `[`, `{`) in a shader: the built-in one needs 7.
pub const MAX_SHADER_NESTING: usize = 64;
/// The most names, numbers and operators in one statement: the built-in shader's longest has
/// about 60. naga and the driver's compiler walk an expression's tree recursively, and a
/// 5,000-term sum overflowed a thread's stack.
pub const MAX_STATEMENT_TOKENS: usize = 2000;

/// A scene shader other than the built-in one: what a picture drawn with it records, so that
/// `--from` draws it again.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct CustomShader {
    /// The folder it was read from.
    pub folder: PathBuf,
    /// `scene.wgsl` as it was drawn with.
    pub source: String,
}

impl CustomShader {
    /// A shader typed in the shader lab's editor, read from no folder.
    pub fn edited(source: String) -> Self {
        CustomShader {
            folder: PathBuf::new(),
            source,
        }
    }

    /// Where it came from, for a person: its folder, or the lab's editor.
    pub fn origin(&self) -> String {
        if self.folder.as_os_str().is_empty() {
            "the shader lab's editor".into()
        } else {
            self.folder.display().to_string()
        }
    }
}

/// A shader that cannot be used, said as `scene.wgsl:LINE:COL: message` where naga knows the
/// place.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{}", self.headline())]
pub struct ShaderError {
    /// The file, as the user named it (the folder's path and the file's name).
    pub file: String,
    /// 1-based line and column, and the line's text.
    pub at: Option<(u32, u32, String)>,
    pub message: String,
}

impl ShaderError {
    fn headline(&self) -> String {
        match &self.at {
            Some((line, column, _)) => format!("{}:{line}:{column}: {}", self.file, self.message),
            None => format!("{}: {}", self.file, self.message),
        }
    }

    /// The line's text with a caret under the column, for a monospace display.
    pub fn caret(&self) -> Option<String> {
        let (_, column, text) = self.at.as_ref()?;
        let before: String = text
            .chars()
            .take(column.saturating_sub(1) as usize)
            .map(|c| if c == '\t' { '\t' } else { ' ' })
            .collect();
        Some(format!("{text}\n{before}^"))
    }
}

pub(super) fn error_chain(error: &dyn std::error::Error) -> String {
    let mut text = error.to_string();
    let mut source = error.source();
    while let Some(cause) = source {
        let more = cause.to_string();
        if !text.contains(&more) {
            text += &format!(": {more}");
        }
        source = cause.source();
    }
    text
}

/// A place in `source` as [`ShaderError::at`] holds it: 1-based line and column, and the
/// line's text.
pub(super) fn place(source: &str, line: u32, column: u32) -> (u32, u32, String) {
    let text = source.lines().nth(line.saturating_sub(1) as usize);
    (line, column, text.unwrap_or("").to_string())
}

/// Parses and validates `source` as WGSL (naga, the same version wgpu uses); `file` names it
/// in the error. A panic inside naga on some odd text is an error too, not the end of the
/// window. The module, for what it declares, and naga's account of it.
pub fn check(
    file: &str,
    source: &str,
) -> Result<(naga::Module, naga::valid::ModuleInfo), ShaderError> {
    crate::guard::without_panic(|| check_unguarded(file, source)).unwrap_or_else(|| {
        Err(ShaderError {
            file: file.to_string(),
            at: None,
            message: "the WGSL checker (naga) failed on this text; look for an unusual construct"
                .into(),
        })
    })
}

fn check_unguarded(
    file: &str,
    source: &str,
) -> Result<(naga::Module, naga::valid::ModuleInfo), ShaderError> {
    bound(file, source)?;
    let at = |location: Option<naga::SourceLocation>| {
        location.map(|l| place(source, l.line_number, l.line_position))
    };
    let module = naga::front::wgsl::parse_str(source).map_err(|e| ShaderError {
        file: file.to_string(),
        at: at(e.location(source)),
        message: e.message().to_string(),
    })?;
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .map_err(|e| ShaderError {
        file: file.to_string(),
        at: at(e.location(source)),
        message: error_chain(e.as_inner()),
    })?;
    Ok((module, info))
}

/// Refuses a source too big or too deeply built for naga and a driver's compiler, which
/// recurse on it (a stack overflow ends the process: no error can be caught), before they see
/// it: its size, its brackets' nesting, its statements' length. Comments do not count.
fn bound(file: &str, source: &str) -> Result<(), ShaderError> {
    let refuse = |line: Option<(u32, u32)>, message: String| {
        Err(ShaderError {
            file: file.to_string(),
            at: line.map(|(line, column)| place(source, line, column)),
            message,
        })
    };
    if source.len() as u64 > MAX_SHADER_BYTES {
        return refuse(
            None,
            format!(
                "it is {} KiB, more than the {} KiB a shader may be",
                source.len() >> 10,
                MAX_SHADER_BYTES >> 10
            ),
        );
    }
    let (mut depth, mut tokens) = (0usize, 0usize);
    let (mut line, mut column) = (1u32, 0u32);
    let mut chars = source.chars().peekable();
    // Inside a run of name or number characters: one token.
    let mut in_word = false;
    while let Some(c) = chars.next() {
        column += 1;
        if c == '\n' {
            (line, column) = (line + 1, 0);
        }
        let word = c.is_alphanumeric() || c == '_' || c == '.';
        if word && !in_word {
            tokens += 1;
        }
        in_word = word;
        match c {
            '/' if chars.peek() == Some(&'/') => {
                for c in chars.by_ref() {
                    if c == '\n' {
                        (line, column) = (line + 1, 0);
                        break;
                    }
                }
            }
            '/' if chars.peek() == Some(&'*') => {
                // Block comments nest in WGSL.
                chars.next();
                let mut open = 1;
                let mut last = ' ';
                for c in chars.by_ref() {
                    column += 1;
                    match (last, c) {
                        (_, '\n') => (line, column) = (line + 1, 0),
                        ('/', '*') => open += 1,
                        ('*', '/') => open -= 1,
                        _ => {}
                    }
                    if open == 0 {
                        break;
                    }
                    last = if (last, c) == ('*', '/') || (last, c) == ('/', '*') {
                        ' '
                    } else {
                        c
                    };
                }
            }
            '(' | '[' | '{' => {
                depth += 1;
                if depth > MAX_SHADER_NESTING {
                    return refuse(
                        Some((line, column)),
                        format!("brackets nest deeper than the {MAX_SHADER_NESTING} allowed"),
                    );
                }
            }
            ')' | ']' | '}' => depth = depth.saturating_sub(1),
            _ => {}
        }
        if matches!(c, ';' | '{' | '}') {
            tokens = 0;
        } else if !word && !c.is_whitespace() {
            tokens += 1;
        }
        if tokens > MAX_STATEMENT_TOKENS {
            return refuse(
                Some((line, column)),
                format!(
                    "a statement longer than the {MAX_STATEMENT_TOKENS} names, numbers and \
                     operators allowed (split it into several lets)"
                ),
            );
        }
    }
    Ok(())
}

/// `file` of `folder`, read (at most [`MAX_SHADER_BYTES`]) and checked.
pub fn read(folder: &Path, file: &str) -> Result<String, ShaderError> {
    let path = folder.join(file);
    let name = path.display().to_string();
    if !path.exists() {
        return Err(ShaderError {
            file: name,
            at: None,
            message: format!(
                "no such file: the folder needs a {file} (the shader lab's \"Edit in folder…\" writes the built-in one there)"
            ),
        });
    }
    let bytes = crate::limits::read_file(&path, MAX_SHADER_BYTES).map_err(|e| ShaderError {
        file: name.clone(),
        at: None,
        message: e.to_string(),
    })?;
    let source = String::from_utf8(bytes).map_err(|_| ShaderError {
        file: name.clone(),
        at: None,
        message: "not UTF-8 text".into(),
    })?;
    check(&name, &source)?;
    Ok(source)
}

/// The folder's scene shader, as [`crate::render::GpuCache::set_scene_shader`] takes it.
pub fn custom_from(folder: &Path) -> Result<CustomShader, ShaderError> {
    Ok(CustomShader {
        folder: folder.to_path_buf(),
        source: read(folder, SCENE_FILE)?,
    })
}

/// Writes the built-in shaders into `folder` where it has none of its own yet (a file the user
/// has is never replaced); returns the files written.
pub fn write_builtin(folder: &Path) -> Result<Vec<PathBuf>, String> {
    let mut written = Vec::new();
    for (file, source) in [(SCENE_FILE, SCENE_WGSL), (COMPOSITE_FILE, COMPOSITE_WGSL)] {
        let path = folder.join(file);
        if path.exists() {
            continue;
        }
        crate::output::write_atomically(&path, source.as_bytes())
            .map_err(|e| format!("{}: {e}", path.display()))?;
        written.push(path);
    }
    Ok(written)
}
