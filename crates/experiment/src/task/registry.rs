//! Which tasks an experiment may name, and how a kind's own keys become a checked [`Task`].

use super::{Task, TaskConfig, TaskContext};
use ares_sim::scenario::Problem;
use ares_sim::scenario::quote::text;
use serde::Serialize;
use serde::de::DeserializeOwned;

/// A task kind's own `[task]` keys, as a serde type with its defaults (`Default`) and its
/// checks (`check`, which turns it into the checked task).
pub trait TaskKindConfig: Default + Serialize + DeserializeOwned + 'static {
    /// The kind's name, as written in `[task] kind`.
    const KIND: &'static str;
    /// The kind's own keys (those of its serde type).
    const KEYS: &'static [&'static str];
    /// Whether the task scores a team as a whole (and so needs `team.size` of 2 or more).
    const TEAM: bool = false;

    /// Checks the keys against the world and builds the task (its derived data, such as a
    /// grid over the arena, made here once). A refusal names its key, `task.<key>`.
    fn check(self, context: &TaskContext<'_>) -> Result<Box<dyn Task>, Problem>;
}

/// A registered task kind.
#[derive(Clone, Copy)]
pub struct TaskEntry {
    /// The kind's name.
    pub kind: &'static str,
    /// The kind's own keys.
    pub keys: &'static [&'static str],
    /// Whether it scores a team as a whole.
    pub team: bool,
    build: BuildTask,
}

/// How an entry turns its kind's own keys into the checked task.
type BuildTask = fn(&toml::Table, &TaskContext<'_>) -> Result<Box<dyn Task>, Problem>;

impl std::fmt::Debug for TaskEntry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TaskEntry")
            .field("kind", &self.kind)
            .field("keys", &self.keys)
            .field("team", &self.team)
            .finish()
    }
}

impl TaskEntry {
    /// The entry of the kind whose own keys are `C`.
    pub fn of<C: TaskKindConfig>() -> Self {
        Self {
            kind: C::KIND,
            keys: C::KEYS,
            team: C::TEAM,
            build: build::<C>,
        }
    }
}

fn build<C: TaskKindConfig>(
    own: &toml::Table,
    context: &TaskContext<'_>,
) -> Result<Box<dyn Task>, Problem> {
    read_own::<C>(own)?.check(context)
}

/// The kind's config from its own keys; a value of the wrong type is refused at its key.
fn read_own<C: TaskKindConfig>(own: &toml::Table) -> Result<C, Problem> {
    toml::Value::Table(own.clone())
        .try_into::<C>()
        .map_err(|e| {
            let culprit = own.iter().find(|(k, v)| {
                let alone = toml::Table::from_iter([((*k).clone(), (*v).clone())]);
                toml::Value::Table(alone).try_into::<C>().is_err()
            });
            let key = culprit.map_or(String::new(), |(k, _)| format!(".{k}"));
            Problem::new(format!("task{key}"), e.message().trim().to_string())
        })
}

/// The own keys of `config` as a table (for [`Task::keys`]).
pub fn own_keys<C: Serialize>(config: &C) -> toml::Table {
    toml::Table::try_from(config).unwrap_or_default()
}

/// The task kinds an experiment may name.
#[derive(Clone, Debug)]
pub struct TaskRegistry {
    entries: Vec<TaskEntry>,
}

impl Default for TaskRegistry {
    fn default() -> Self {
        Self::builtin()
    }
}

impl TaskRegistry {
    /// The tasks that ship with ares ([`crate::tasks::builtin`]).
    pub fn builtin() -> Self {
        Self {
            entries: crate::tasks::builtin(),
        }
    }

    /// These tasks and `entry` (which replaces a task of the same kind).
    pub fn with(mut self, entry: TaskEntry) -> Self {
        self.entries.retain(|e| e.kind != entry.kind);
        self.entries.push(entry);
        self
    }

    /// The registered kinds, in order.
    pub fn kinds(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.entries.iter().map(|e| e.kind)
    }

    /// The entry of `task.kind`, its own keys checked: a key of another kind, or of none, is
    /// refused with the kind's allowed keys.
    pub fn entry(&self, task: &TaskConfig) -> Result<&TaskEntry, Problem> {
        let Some(entry) = self.entries.iter().find(|e| e.kind == task.kind) else {
            let kinds: Vec<&str> = self.kinds().collect();
            return Err(Problem::new(
                "task.kind",
                format!(
                    "{:?} is not a task: allowed are {}",
                    text(&task.kind),
                    kinds.join(", ")
                ),
            ));
        };
        for key in task.own.keys() {
            let key: &str = key;
            if entry.keys.contains(&key) {
                continue;
            }
            if let Some(owner) = self.entries.iter().find(|e| e.keys.contains(&key)) {
                return Err(Problem::new(
                    format!("task.{key}"),
                    format!(
                        "`{key}` belongs to the {} task, and this experiment's task is {}: \
                         remove it, or set task.kind = \"{}\"",
                        owner.kind, entry.kind, owner.kind
                    ),
                ));
            }
            let mut allowed = vec!["kind"];
            allowed.extend(TaskConfig::SHARED_KEYS);
            allowed.extend(entry.keys);
            return Err(Problem::new(
                format!("task.{key}"),
                format!(
                    "unknown field `{}`: the {} task's keys are {}",
                    text(key),
                    entry.kind,
                    allowed.join(", ")
                ),
            ));
        }
        Ok(entry)
    }

    /// The checked task of `task` (see [`TaskRegistry::entry`]).
    pub fn build(
        &self,
        task: &TaskConfig,
        context: &TaskContext<'_>,
    ) -> Result<(TaskEntry, Box<dyn Task>), Problem> {
        let entry = *self.entry(task)?;
        (entry.build)(&task.own, context).map(|t| (entry, t))
    }

    /// Drops the keys of other registered kinds from `task`: champion files written before
    /// `[task]` was a tagged table held every kind's keys with their defaults.
    pub fn drop_foreign_keys(&self, task: &mut TaskConfig) {
        let Some(entry) = self.entries.iter().find(|e| e.kind == task.kind) else {
            return;
        };
        task.own.retain(|key: &str, _| {
            entry.keys.contains(&key) || !self.entries.iter().any(|e| e.keys.contains(&key))
        });
    }
}
