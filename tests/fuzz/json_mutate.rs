//! Structure-aware mutations of the JSON files ares writes (champion files, checkpoints, run
//! records, fitness logs): a value somewhere in the tree made huge, negative, zero, another
//! type, a string with control characters or a long one; a key removed or added; an array
//! lengthened or shortened; or the text itself cut, a byte changed, a NUL put in. A mutation
//! is three numbers, so proptest can shrink it.

use serde_json::{Map, Number, Value};

/// One perturbation: its kind and two numbers that pick where and what.
pub type Mutation = (u8, u32, u32);

/// One step from a value to one inside it.
#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

/// Every path from `value` to a value inside it (itself included), in document order.
fn paths(value: &Value, path: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    out.push(path.clone());
    match value {
        Value::Object(map) => {
            for (k, v) in map {
                path.push(Step::Key(k.clone()));
                paths(v, path, out);
                path.pop();
            }
        }
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                path.push(Step::Index(i));
                paths(v, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn get_mut<'a>(root: &'a mut Value, path: &[Step]) -> Option<&'a mut Value> {
    let mut here = root;
    for step in path {
        here = match step {
            Step::Key(k) => here.get_mut(k.as_str())?,
            Step::Index(i) => here.get_mut(*i)?,
        };
    }
    Some(here)
}

/// The value that replaces another under mutation kind `kind`.
fn replacement(kind: u8, pick: u32, old: &Value) -> Value {
    let number = |v: f64| Number::from_f64(v).map_or(Value::Null, Value::Number);
    match kind % 14 {
        0 => number(1e308),
        1 => Value::Number(Number::from(u64::MAX)),
        2 => Value::Number(Number::from(-1)),
        3 => Value::Number(Number::from(0)),
        4 => Value::String("\u{1b}[2J\u{1b}]0;owned\u{7}".into()),
        5 => Value::Null,
        6 => Value::Bool(pick.is_multiple_of(2)),
        7 => Value::Array(Vec::new()),
        8 => Value::Object(Map::new()),
        9 => Value::String("x".repeat(10_000)),
        10 => match old.as_f64() {
            Some(v) => number(v * 2.0 + 1.0),
            None => Value::String(format!("{old}{pick}")),
        },
        11 => number(f64::from(pick % 1000) / 7.0 - 50.0),
        12 => Value::Number(Number::from(u64::from(pick % 100))),
        _ => Value::String("ares-checkpoint-2".into()),
    }
}

/// Applies `m` to the tree `root`.
pub fn apply(root: &mut Value, m: Mutation) {
    let (kind, at, pick) = m;
    let mut all = Vec::new();
    paths(root, &mut Vec::new(), &mut all);
    let path = all[at as usize % all.len()].clone();
    let Some(target) = get_mut(root, &path) else {
        return;
    };
    match kind % 20 {
        // Remove the value from its parent, or add an unknown key beside it.
        14 | 15 => {
            let parent_path = &path[..path.len().saturating_sub(1)];
            let last = path.last().cloned();
            let Some(parent) = get_mut(root, parent_path) else {
                return;
            };
            match (parent, last) {
                (Value::Object(map), Some(Step::Key(k))) if kind % 20 == 14 => {
                    map.remove(&k);
                }
                (Value::Object(map), _) => {
                    map.insert(format!("unknown_{pick}"), Value::Number(Number::from(1)));
                }
                (Value::Array(items), Some(Step::Index(i))) if i < items.len() => {
                    items.remove(i);
                }
                _ => {}
            }
        }
        // Lengthen or shorten an array.
        16 | 17 => {
            if let Value::Array(items) = target {
                if kind % 20 == 16 {
                    if let Some(last) = items.last().cloned() {
                        items.push(last);
                    } else {
                        items.push(Value::Number(Number::from(pick)));
                    }
                } else {
                    items.pop();
                }
            } else {
                *target = replacement(kind, pick, target);
            }
        }
        k => *target = replacement(k, pick, target),
    }
}

/// The text of `root` after `mutations`, pretty-printed as ares writes it; a mutation of kind
/// 200 or more instead damages the text itself (cut, a byte changed, a NUL put in).
pub fn render(root: &Value, mutations: &[Mutation], pretty: bool) -> Vec<u8> {
    let mut tree = root.clone();
    for &m in mutations.iter().filter(|m| m.0 < 200) {
        apply(&mut tree, m);
    }
    let mut bytes = if pretty {
        serde_json::to_vec_pretty(&tree)
    } else {
        serde_json::to_vec(&tree)
    }
    .expect("a JSON tree renders");
    for &(kind, at, pick) in mutations.iter().filter(|m| m.0 >= 200) {
        if bytes.is_empty() {
            break;
        }
        let i = at as usize % bytes.len();
        match kind % 3 {
            0 => bytes.truncate(i),
            1 => bytes[i] = (pick % 256) as u8,
            _ => bytes.insert(i, 0),
        }
    }
    bytes
}
