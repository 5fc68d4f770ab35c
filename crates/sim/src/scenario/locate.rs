//! Finding where a key sits in a TOML file, so that errors can name the line.

use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// One step of a key path: a table key or an array index.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Segment {
    /// A key in a table.
    Key(String),
    /// An element of an array.
    Index(usize),
}

/// Splits a path written as `robot.ir_sensors[1].rays` into its segments.
pub fn parse_path(path: &str) -> Vec<Segment> {
    let mut segments = Vec::new();
    for part in path.split('.') {
        let mut rest = part;
        if let Some(open) = rest.find('[') {
            if open > 0 {
                segments.push(Segment::Key(rest[..open].to_string()));
            }
            rest = &rest[open..];
            while let Some(stripped) = rest.strip_prefix('[') {
                let close = stripped.find(']').unwrap_or(stripped.len());
                if let Ok(i) = stripped[..close].parse() {
                    segments.push(Segment::Index(i));
                }
                rest = stripped.get(close + 1..).unwrap_or("");
            }
        } else if !rest.is_empty() {
            segments.push(Segment::Key(rest.to_string()));
        }
    }
    segments
}

/// The 1-based line and column of a byte offset.
pub fn line_column(src: &str, offset: usize) -> (usize, usize) {
    let before = &src[..offset.min(src.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, column)
}

/// The byte offset where the deepest existing part of `path` is written in `src`: the key
/// itself for a table entry, the element for an array index.
pub fn offset_of(src: &str, path: &str) -> Option<usize> {
    let root = DeTable::parse(src).ok()?;
    let mut value: Option<&Spanned<DeValue>> = None;
    let mut found = None;
    for seg in parse_path(path) {
        let next = match (&seg, value.map(|v| v.get_ref())) {
            (Segment::Key(k), None) => entry(root.get_ref(), k),
            (Segment::Key(k), Some(DeValue::Table(t))) => entry(t, k),
            (Segment::Index(i), Some(DeValue::Array(items))) => {
                items.get(*i).map(|item| (item.span().start, item))
            }
            _ => None,
        };
        let Some((offset, v)) = next else { break };
        found = Some(offset);
        value = Some(v);
    }
    found
}

/// The offset of key `k` in `table` and its value.
fn entry<'a, 'i>(table: &'a DeTable<'i>, k: &str) -> Option<(usize, &'a Spanned<DeValue<'i>>)> {
    table
        .iter()
        .find(|(key, _)| key.get_ref() == k)
        .map(|(key, v)| (key.span().start, v))
}

/// The key path whose value contains the byte offset `at` (the deepest such), written as
/// `robot.ir_sensors[1].rays`.
pub fn path_at(src: &str, at: usize) -> Option<String> {
    let root = DeTable::parse(src).ok()?;
    let mut path = String::new();
    walk_table(root.get_ref(), at, &mut path).then_some(path)
}

fn walk_table(table: &DeTable, at: usize, path: &mut String) -> bool {
    for (key, value) in table.iter() {
        let on_key = key.span().contains(&at);
        if on_key || value.span().contains(&at) || contains_deep(value.get_ref(), at) {
            if !path.is_empty() {
                path.push('.');
            }
            path.push_str(key.get_ref());
            if !on_key {
                walk_value(value.get_ref(), at, path);
            }
            return true;
        }
    }
    false
}

fn walk_value(value: &DeValue, at: usize, path: &mut String) {
    match value {
        DeValue::Table(t) => {
            walk_table(t, at, path);
        }
        DeValue::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                if item.span().contains(&at) || contains_deep(item.get_ref(), at) {
                    path.push_str(&format!("[{i}]"));
                    walk_value(item.get_ref(), at, path);
                    return;
                }
            }
        }
        _ => {}
    }
}

/// Whether `at` falls inside any key or value nested in `value` (tables declared with headers
/// have no span of their own covering their contents).
fn contains_deep(value: &DeValue, at: usize) -> bool {
    match value {
        DeValue::Table(t) => t.iter().any(|(k, v)| {
            k.span().contains(&at) || v.span().contains(&at) || contains_deep(v.get_ref(), at)
        }),
        DeValue::Array(items) => items
            .iter()
            .any(|v| v.span().contains(&at) || contains_deep(v.get_ref(), at)),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = "steps = 10\n\n[robot]\nx = 1.0\n\n[[robot.ir_sensors]]\nangle = 0.5\n[[robot.ir_sensors]]\nangle = 0.1\nrays = 0\n";

    #[test]
    fn paths_parse_into_segments() {
        assert_eq!(
            parse_path("robot.ir_sensors[1].rays"),
            vec![
                Segment::Key("robot".into()),
                Segment::Key("ir_sensors".into()),
                Segment::Index(1),
                Segment::Key("rays".into())
            ]
        );
    }

    #[test]
    fn keys_are_found_on_their_lines() {
        let line = |p: &str| offset_of(SRC, p).map(|o| line_column(SRC, o).0);
        assert_eq!(line("steps"), Some(1));
        assert_eq!(line("robot.x"), Some(4));
        assert_eq!(line("robot.ir_sensors[1].rays"), Some(10));
        assert_eq!(line("robot.ir_sensors[0].angle"), Some(7));
        // A key that is not written falls back to the deepest part that is.
        assert_eq!(line("robot.ir_sensors[0].rays"), Some(6));
        assert_eq!(line("nothing"), None);
    }

    #[test]
    fn offsets_map_back_to_paths() {
        let at = SRC.find("rays = 0").unwrap() + 7;
        assert_eq!(
            path_at(SRC, at).as_deref(),
            Some("robot.ir_sensors[1].rays")
        );
        assert_eq!(path_at(SRC, 2).as_deref(), Some("steps"));
    }
}
