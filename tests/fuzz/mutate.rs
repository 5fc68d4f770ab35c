//! Structure-aware mutations of the shipped experiment and scenario files: each file is read
//! as a TOML tree, its run made small (few steps, trials, genomes), then perturbed where its
//! structure allows: a value made huge, tiny, negative, NaN, a string or another type; a key
//! added (a typo, another task's), removed, or an array lengthened or shortened; a polygon
//! added; a table written twice. A mutation is a few numbers, so proptest can shrink it.

use toml::{Table, Value};

/// One perturbation: its kind and two numbers that pick where and what.
pub type Mutation = (u8, u32, u32);

/// Keys whose valid values make a run long (steps, trials, population, sizes): replaced only
/// by invalid values or small valid ones, so that every case stays fast.
const BUDGET_KEYS: [&str; 14] = [
    "steps",
    "trials",
    "selection_trials",
    "measure_trials",
    "selection_candidates",
    "population",
    "generations",
    "evaluations",
    "hidden",
    "dt",
    "rays",
    "max_restarts",
    "period",
    "inputs",
];

/// Values a budget key may take.
fn budget_value(pick: u32) -> Value {
    match pick % 12 {
        0 => Value::Integer(0),
        1 => Value::Integer(-1),
        2 => Value::Integer(1),
        3 => Value::Integer(2),
        4 => Value::Integer(i64::MAX),
        5 => Value::Integer(20_000_000),
        6 => Value::Float(f64::NAN),
        7 => Value::Float(1.5),
        8 => Value::String("many".into()),
        9 => Value::Float(0.02),
        10 => Value::Float(-0.01),
        _ => Value::Array(vec![Value::Integer(1)]),
    }
}

/// Values any other key may take.
fn any_value(pick: u32, old: &Value) -> Value {
    let scaled = |k: f64| match old {
        Value::Float(f) => Value::Float(f * k),
        Value::Integer(i) => Value::Float(*i as f64 * k),
        _ => Value::Float(k),
    };
    match pick % 24 {
        0 => Value::Float(1e308),
        1 => Value::Float(-1.7e308),
        2 => Value::Float(1e-300),
        3 => Value::Float(5e-324),
        4 => Value::Float(f64::NAN),
        5 => Value::Float(f64::INFINITY),
        6 => Value::Float(f64::NEG_INFINITY),
        7 => Value::Float(-1.0),
        8 => Value::Integer(0),
        9 => scaled(-1.0),
        10 => scaled(1e6),
        11 => scaled(1e-6),
        12 => Value::String("nan".into()),
        13 => Value::String("x".repeat(300)),
        14 => Value::String(String::new()),
        15 => Value::Boolean(true),
        16 => Value::Array(vec![
            Value::Float(1.0),
            Value::Float(2.0),
            Value::Float(3.0),
        ]),
        17 => Value::Table(Table::from_iter([("a".to_string(), Value::Integer(1))])),
        18 => Value::Integer(i64::MAX),
        19 => Value::Integer(i64::MIN),
        20 => scaled(10.0),
        21 => scaled(0.5),
        22 => Value::String("ga".into()),
        _ => Value::Float(0.3),
    }
}

/// Every path to a leaf or array of `value`, as key/index steps.
fn paths(value: &Value, path: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match value {
        Value::Table(t) => {
            for (k, v) in t {
                path.push(Step::Key(k.clone()));
                out.push(path.clone());
                paths(v, path, out);
                path.pop();
            }
        }
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                path.push(Step::Index(i));
                out.push(path.clone());
                paths(v, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

/// One step of a path.
#[derive(Clone, Debug)]
pub enum Step {
    /// A key of a table.
    Key(String),
    /// An element of an array.
    Index(usize),
}

fn get_mut<'a>(root: &'a mut Value, path: &[Step]) -> Option<&'a mut Value> {
    let mut v = root;
    for s in path {
        v = match (s, v) {
            (Step::Key(k), Value::Table(t)) => t.get_mut(k)?,
            (Step::Index(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(v)
}

fn last_key(path: &[Step]) -> Option<&str> {
    path.iter().rev().find_map(|s| match s {
        Step::Key(k) => Some(k.as_str()),
        Step::Index(_) => None,
    })
}

fn table<'a>(root: &'a mut Table, name: &str) -> &'a mut Table {
    let v = root
        .entry(name.to_string())
        .or_insert_with(|| Value::Table(Table::new()));
    if !v.is_table() {
        *v = Value::Table(Table::new());
    }
    v.as_table_mut().expect("a table")
}

/// Makes an experiment file's run small: few steps, trials and genomes, one generation.
pub fn shrink_experiment(root: &mut Table) {
    table(root, "simulation").insert("steps".into(), Value::Integer(30));
    let task = table(root, "task");
    task.insert("trials".into(), Value::Integer(1));
    task.insert("selection_trials".into(), Value::Integer(1));
    task.insert("measure_trials".into(), Value::Integer(1));
    let optimizer = table(root, "optimizer");
    optimizer.insert("population".into(), Value::Integer(4));
    optimizer.insert("generations".into(), Value::Integer(1));
    if optimizer.get("kind").and_then(Value::as_str) == Some("ga") {
        optimizer.insert("elites".into(), Value::Integer(1));
    }
    let brain = table(root, "brain");
    if let Some(Value::Array(h)) = brain.get_mut("hidden") {
        for n in h.iter_mut() {
            *n = Value::Integer(2);
        }
    }
}

/// Makes a scenario file's run small.
pub fn shrink_scenario(root: &mut Table) {
    root.insert("steps".into(), Value::Integer(30));
}

/// Keys to add: typos, and keys of another task, operator or table.
const EXTRA_KEYS: [(&str, &str); 10] = [
    ("task", "cell_size"),
    ("task", "sensor"),
    ("task", "light"),
    ("optimizer", "creep_width"),
    ("optimizer", "sigma"),
    ("optimizer", "tournament_size"),
    ("simulation", "stepz"),
    ("robot", "speed"),
    ("", "generations"),
    ("noise", "sonar"),
];

/// Applies `m` to `root` (text-level mutations are applied later, by [`render`]).
pub fn apply(root: &mut Table, m: Mutation) {
    let (kind, a, b) = m;
    let mut value = Value::Table(std::mem::take(root));
    let mut all = Vec::new();
    paths(&value, &mut Vec::new(), &mut all);
    let pick =
        |n: u32| -> Option<&Vec<Step>> { (!all.is_empty()).then(|| &all[n as usize % all.len()]) };
    match kind % 8 {
        // Replace a value.
        0 | 1 => {
            if let Some(path) = pick(a).cloned()
                && let Some(v) = get_mut(&mut value, &path)
                && !v.is_table()
            {
                let budget = last_key(&path).is_some_and(|k| BUDGET_KEYS.contains(&k));
                *v = if budget {
                    budget_value(b)
                } else {
                    any_value(b, v)
                };
            }
        }
        // Remove a key or an element.
        2 => {
            if let Some(path) = pick(a).cloned()
                && let Some((last, parent)) = path.split_last()
                && let Some(p) = get_mut(&mut value, parent)
            {
                match (last, p) {
                    (Step::Key(k), Value::Table(t)) => {
                        t.remove(k);
                    }
                    (Step::Index(i), Value::Array(items)) => {
                        items.remove(*i);
                    }
                    _ => {}
                }
            }
        }
        // Lengthen an array (a third coordinate, a fourth hidden layer...).
        3 => {
            if let Some(path) = pick(a).cloned()
                && let Some(Value::Array(items)) = get_mut(&mut value, &path)
                && let Some(first) = items.first().cloned()
                && !first.is_table()
                && items.len() < 8
            {
                items.push(any_value(b, &first));
            }
        }
        // Add a key.
        4 => {
            let (t, k) = EXTRA_KEYS[a as usize % EXTRA_KEYS.len()];
            if let Value::Table(root) = &mut value {
                let target = if t.is_empty() { root } else { table(root, t) };
                target.insert(k.into(), Value::Integer(i64::from(b % 4)));
            }
        }
        // Add a polygon of 1 to 6 points, mostly small, sometimes huge.
        5 => {
            if let Value::Table(root) = &mut value {
                let arena = table(root, "arena");
                let n = 1 + (a % 6) as usize;
                let coordinate = |i: u32| -> f64 {
                    let h = (b ^ i.wrapping_mul(0x9e37_79b9)).wrapping_mul(0x85eb_ca6b) >> 8;
                    match h % 29 {
                        0 => 1.7e308,
                        1 => -2e6,
                        _ => -1.6 + (h % 320) as f64 / 100.0,
                    }
                };
                let poly: Vec<Value> = (0..n as u32)
                    .map(|i| {
                        Value::Array(vec![
                            Value::Float(coordinate(2 * i)),
                            Value::Float(coordinate(2 * i + 1)),
                        ])
                    })
                    .collect();
                let polygons = arena
                    .entry("polygons".to_string())
                    .or_insert_with(|| Value::Array(Vec::new()));
                if let Value::Array(list) = polygons {
                    list.push(Value::Array(poly));
                }
            }
        }
        // Switch an enumeration to another valid name or an unknown one.
        6 => {
            const NAMES: [&str; 10] = [
                "exploration",
                "homing",
                "wall-following",
                "obstacle-avoidance",
                "cmaes",
                "openai-es",
                "ctrnn",
                "recurrent",
                "arsim-1.1.9",
                "bogus",
            ];
            if let Some(path) = pick(a).cloned()
                && let Some(v) = get_mut(&mut value, &path)
                && v.is_str()
            {
                *v = Value::String(NAMES[b as usize % NAMES.len()].into());
            }
        }
        // Text-level: handled by `render`.
        _ => {}
    }
    if let Value::Table(t) = value {
        *root = t;
    }
}

/// The file text of `root`, with the text-level mutations of `mutations` applied: a table
/// written twice, a key written twice, a line cut short.
pub fn render(root: &Table, mutations: &[Mutation]) -> String {
    let mut text = toml::to_string(root).unwrap_or_default();
    for &(kind, a, _) in mutations {
        if kind % 8 == 7 {
            match a % 3 {
                0 => text.push_str("\n[simulation]\ndt = 0.01\n"),
                1 => text = format!("seed = 1\n{text}"),
                _ => {
                    let cut = text.len() * (a as usize % 7 + 1) / 8;
                    let cut = (0..=cut)
                        .rev()
                        .find(|&i| text.is_char_boundary(i))
                        .unwrap_or(0);
                    text.truncate(cut);
                }
            }
        }
    }
    text
}
