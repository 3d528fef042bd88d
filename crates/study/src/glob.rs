//! File-name patterns of a manifest's trials: `*` (any run of characters within one path
//! component), `?` (one character) and `**` (any number of folders), matched component by
//! component below a base folder; the matches sorted, so a study's trials come in one order
//! on every machine.

use std::path::{Path, PathBuf};

/// Whether `name` matches `pattern` (`*` and `?`, no separators).
pub fn matches(pattern: &str, name: &str) -> bool {
    let (p, n): (Vec<char>, Vec<char>) = (pattern.chars().collect(), name.chars().collect());
    // iterative wildcard match with one back-track point (the last `*`)
    let (mut i, mut j, mut star, mut mark) = (0usize, 0usize, None::<usize>, 0usize);
    while j < n.len() {
        if i < p.len() && (p[i] == '?' || p[i] == n[j]) {
            i += 1;
            j += 1;
        } else if i < p.len() && p[i] == '*' {
            star = Some(i);
            mark = j;
            i += 1;
        } else if let Some(s) = star {
            i = s + 1;
            mark += 1;
            j = mark;
        } else {
            return false;
        }
    }
    while i < p.len() && p[i] == '*' {
        i += 1;
    }
    i == p.len()
}

fn has_wildcard(s: &str) -> bool {
    s.contains(['*', '?'])
}

/// The files below `base` that `pattern` (`/`-separated, relative to `base`, or absolute)
/// names, sorted; hidden entries (`.name`) match only a pattern that starts with a dot.
/// Errors when a folder cannot be read.
pub fn expand(base: &Path, pattern: &str) -> std::io::Result<Vec<PathBuf>> {
    let (root, rest) = if let Some(stripped) = pattern.strip_prefix('/') {
        (PathBuf::from("/"), stripped)
    } else {
        (base.to_path_buf(), pattern)
    };
    let parts: Vec<&str> = rest.split('/').filter(|p| !p.is_empty() && *p != ".").collect();
    let mut out = Vec::new();
    walk(&root, &parts, &mut out)?;
    out.sort();
    out.dedup();
    Ok(out)
}

fn walk(dir: &Path, parts: &[&str], out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    let Some((&first, rest)) = parts.split_first() else {
        if dir.is_file() {
            out.push(dir.to_path_buf());
        }
        return Ok(());
    };
    if first == "**" {
        // zero folders, then each sub-folder with `**` kept
        walk(dir, rest, out)?;
        for entry in sorted_entries(dir)? {
            if entry.is_dir() && !hidden(&entry) {
                walk(&entry, parts, out)?;
            }
        }
        return Ok(());
    }
    if !has_wildcard(first) {
        let next = dir.join(first);
        if next.exists() {
            walk(&next, rest, out)?;
        }
        return Ok(());
    }
    if !dir.is_dir() {
        return Ok(());
    }
    for entry in sorted_entries(dir)? {
        let name = entry.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        if name.starts_with('.') && !first.starts_with('.') {
            continue;
        }
        if matches(first, &name) {
            walk(&entry, rest, out)?;
        }
    }
    Ok(())
}

fn hidden(p: &Path) -> bool {
    p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.'))
}

fn sorted_entries(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    if !dir.is_dir() {
        return Ok(Vec::new());
    }
    let mut v = Vec::new();
    for e in std::fs::read_dir(dir)? {
        v.push(e?.path());
    }
    v.sort();
    Ok(v)
}

#[cfg(test)]
#[path = "tests/glob_unit.rs"]
mod tests;
