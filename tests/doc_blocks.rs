//! Every runnable shell block of `README.md` and `docs/*.md` runs, as written, and succeeds.
//!
//! # The marker
//!
//! A fenced ` ```sh ` block whose line before is `<!-- runnable -->` is run; one marked
//! `<!-- runnable long -->` is run with a smaller budget (below). Every other ` ```sh ` block
//! must say why it is not run, on the line before: `<!-- not run: needs OpenMPI -->`; a shell
//! block with neither marker fails the test, so that no new block goes untested by accident.
//!
//! # How blocks run
//!
//! Each document gets its own scratch copy of the repository's inputs (`experiments/`,
//! `results/`, `bench/`), and its runnable blocks run there in order (a later block may use
//! what an earlier one wrote), each with `bash -euo pipefail`, the `ares` built for this test
//! first on `PATH`, and a time limit. A block fails the test when it exits non-zero, and the
//! document fails when a block changed a file of the shipped `results/` (the commands of the
//! documentation must never rewrite the reference results).
//!
//! # Budgets
//!
//! `ARES_DOC_BUDGET` chooses how long blocks run: `small` (the default) runs `long` blocks
//! through a wrapper that gives `ares evolve` `--generations 2`, `ares validate` and `ares
//! compare` `--trials 5`, and `ares bench` `--evaluations 2 --steps 200 --repeats 1`, replacing
//! any value the block gives; `full` runs them as written. Blocks not marked long always run as
//! written.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A shell block of a Markdown document.
#[derive(Debug, Clone, PartialEq)]
struct Block {
    /// The line of its opening fence (1-based).
    line: usize,
    /// What the marker said.
    kind: BlockKind,
    /// The commands.
    code: String,
}

/// The marker of a shell block.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum BlockKind {
    /// `<!-- runnable -->`.
    Runnable,
    /// `<!-- runnable long -->`: run with the smaller budget unless `ARES_DOC_BUDGET=full`.
    Long,
    /// `<!-- not run: ... -->`.
    NotRun,
    /// No marker: an error.
    Unmarked,
}

/// The shell blocks (` ```sh `, ` ```bash `, ` ```console `) of `markdown`, with their markers.
fn shell_blocks(markdown: &str) -> Vec<Block> {
    let lines: Vec<&str> = markdown.lines().collect();
    let mut blocks = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let fence = lines[i].trim_start();
        if let Some(info) = fence.strip_prefix("```") {
            let shell = matches!(info.trim(), "sh" | "bash" | "shell" | "console");
            let start = i;
            i += 1;
            let mut code = String::new();
            while i < lines.len() && !lines[i].trim_start().starts_with("```") {
                code.push_str(lines[i]);
                code.push('\n');
                i += 1;
            }
            if shell {
                let before = match start {
                    0 => "",
                    _ => lines[start - 1].trim(),
                };
                let kind = match before {
                    "<!-- runnable -->" => BlockKind::Runnable,
                    "<!-- runnable long -->" => BlockKind::Long,
                    m if m.starts_with("<!-- not run:") && m.ends_with("-->") => BlockKind::NotRun,
                    _ => BlockKind::Unmarked,
                };
                blocks.push(Block {
                    line: start + 1,
                    kind,
                    code,
                });
            }
        }
        i += 1;
    }
    blocks
}

/// The longest one block may run.
const BLOCK_TIMEOUT: Duration = Duration::from_secs(150);

/// The wrapper that runs `long` blocks with the smaller budget: a shell function `ares`,
/// defined before the block's commands, that replaces the budget flags of `evolve`,
/// `validate`, `compare` and `bench` and runs the real binary. (A function rather than a
/// script written to disk: a file just written may still be open in another test's fork, and
/// executing it then fails with "text file busy".)
fn budget_wrapper() -> &'static str {
    r#"ares() {
  local cmd="${1:-}" drop add=() args=() skip=0 resume=0 a d
  case "$cmd" in
    evolve) drop="--generations"; add=(--generations 2) ;;
    validate|compare) drop="--trials"; add=(--trials 5) ;;
    bench) drop="--evaluations --steps --repeats"; add=(--evaluations 2 --steps 200 --repeats 1) ;;
    *) command ares "$@"; return ;;
  esac
  for a in "$@"; do
    if [ "$skip" = 1 ]; then skip=0; continue; fi
    [ "$a" = "--resume" ] && resume=1
    for d in $drop; do
      if [ "$a" = "$d" ]; then skip=1; fi
      case "$a" in "$d="*) skip=2 ;; esac
    done
    if [ "$skip" = 2 ]; then skip=0; continue; fi
    if [ "$skip" = 1 ]; then continue; fi
    args+=("$a")
  done
  if [ "$cmd" = evolve ] && [ "$resume" = 1 ]; then add=(--generations 3); fi
  command ares "${args[@]}" "${add[@]}"
}
"#
}

/// Copies `from` into `to`, recursively.
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).unwrap();
        }
    }
}

/// Every file under `dir` with its bytes, by path relative to `root`.
fn snapshot(root: &Path, dir: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            snapshot(root, &path, out);
        } else {
            let bytes = std::fs::read(&path).unwrap();
            out.insert(path.strip_prefix(root).unwrap().to_path_buf(), bytes);
        }
    }
}

/// A scratch folder that removes itself.
struct Scratch(PathBuf);

impl Scratch {
    fn new(label: &str) -> Self {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let dir = std::env::temp_dir().join(format!(
            "ares-doc-blocks-{}-{label}-{nanos}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// What a run of a document's blocks found wrong.
#[derive(Debug)]
struct Failed(String);

/// Whether long blocks run with the smaller budget (`ARES_DOC_BUDGET` not `full`).
fn small_budget() -> bool {
    std::env::var("ARES_DOC_BUDGET").map_or(true, |v| v != "full")
}

/// Runs the runnable blocks of the document `name` (its text `markdown`) in a scratch copy of
/// the repository's inputs at `repo`, with the `ares` binary `ares`; the error names the
/// document, the block's line and what went wrong.
fn run_document(name: &str, markdown: &str, repo: &Path, ares: &Path) -> Result<usize, Failed> {
    let blocks = shell_blocks(markdown);
    if let Some(b) = blocks.iter().find(|b| b.kind == BlockKind::Unmarked) {
        return Err(Failed(format!(
            "{name}:{}: a shell block without a marker: put `<!-- runnable -->`, `<!-- runnable long -->` or `<!-- not run: why -->` on the line before it",
            b.line
        )));
    }
    let runnable: Vec<&Block> = blocks
        .iter()
        .filter(|b| matches!(b.kind, BlockKind::Runnable | BlockKind::Long))
        .collect();
    if runnable.is_empty() {
        return Ok(0);
    }
    let label: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect();
    let scratch = Scratch::new(&label);
    let work = scratch.0.join("repo");
    for dir in ["experiments", "results", "bench"] {
        if repo.join(dir).is_dir() {
            copy_tree(&repo.join(dir), &work.join(dir));
        }
    }
    let mut shipped = BTreeMap::new();
    if work.join("results").is_dir() {
        snapshot(&work, &work.join("results"), &mut shipped);
    }
    // A folder with `ares` in it, for the PATH.
    let plain = scratch.0.join("bin");
    std::fs::create_dir_all(&plain).unwrap();
    // A link, not a copy: a copy is a file open for writing that another test's fork may
    // inherit for a moment, and executing it then fails ("text file busy").
    let real = plain.join("ares");
    #[cfg(unix)]
    std::os::unix::fs::symlink(ares, &real).unwrap();
    #[cfg(not(unix))]
    std::fs::copy(ares, &real).unwrap();
    let path = std::env::var("PATH").unwrap_or_default();
    for block in &runnable {
        let code = match (block.kind, small_budget()) {
            (BlockKind::Long, true) => format!("{}{}", budget_wrapper(), block.code),
            _ => block.code.clone(),
        };
        let mut child = Command::new("bash")
            .args(["-euo", "pipefail", "-c", &code])
            .current_dir(&work)
            .env("PATH", format!("{}:{path}", plain.display()))
            .env("NO_COLOR", "1")
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| Failed(format!("{name}:{}: cannot run bash: {e}", block.line)))?;
        let started = Instant::now();
        while child.try_wait().unwrap().is_none() {
            if started.elapsed() > BLOCK_TIMEOUT {
                let _ = child.kill();
                let _ = child.wait();
                return Err(Failed(format!(
                    "{name}:{}: the block ran longer than {BLOCK_TIMEOUT:?}:\n{}",
                    block.line, block.code
                )));
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let out = child.wait_with_output().unwrap();
        if !out.status.success() {
            return Err(Failed(format!(
                "{name}:{}: the block failed with {:?}:\n{}\n--- stdout ---\n{}\n--- stderr ---\n{}",
                block.line,
                out.status.code(),
                block.code,
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            )));
        }
    }
    for (file, bytes) in &shipped {
        match std::fs::read(work.join(file)) {
            Ok(now) if &now == bytes => {}
            Ok(_) => {
                return Err(Failed(format!(
                    "{name}: a block rewrote the shipped file {}",
                    file.display()
                )));
            }
            Err(_) => {
                return Err(Failed(format!(
                    "{name}: a block removed the shipped file {}",
                    file.display()
                )));
            }
        }
    }
    Ok(runnable.len())
}

/// `README.md` and every `docs/*.md`, by name.
fn documents(repo: &Path) -> Vec<(String, String)> {
    let mut names = vec![PathBuf::from("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(repo.join("docs"))
        .map(|d| {
            d.map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|e| e == "md"))
                .map(|p| p.strip_prefix(repo).unwrap().to_path_buf())
                .collect()
        })
        .unwrap_or_default();
    docs.sort();
    names.extend(docs);
    names
        .into_iter()
        .map(|n| {
            let text = std::fs::read_to_string(repo.join(&n)).unwrap();
            (n.display().to_string(), text)
        })
        .collect()
}

#[test]
fn every_runnable_block_of_the_readme_and_the_guide_runs() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let ares = Path::new(env!("CARGO_BIN_EXE_ares"));
    let docs = documents(repo);
    assert!(docs.len() >= 8, "README.md and the guide's chapters");
    // Two documents at a time (CI machines have two cores; each block may use both).
    let mut total = 0;
    let mut failures = Vec::new();
    for pair in docs.chunks(2) {
        let results: Vec<Result<usize, Failed>> = std::thread::scope(|s| {
            let handles: Vec<_> = pair
                .iter()
                .map(|(name, text)| {
                    s.spawn(move || {
                        let started = Instant::now();
                        let r = run_document(name, text, repo, ares);
                        if let Ok(n) = &r {
                            let seconds = started.elapsed().as_secs_f64();
                            eprintln!("{name}: {n} runnable blocks in {seconds:.1} s");
                        }
                        r
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for r in results {
            match r {
                Ok(n) => total += n,
                Err(Failed(m)) => failures.push(m),
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    assert!(total >= 20, "only {total} runnable blocks");
}

// ---------------------------------------------------------------------------------------------
// The harness itself
// ---------------------------------------------------------------------------------------------

#[test]
fn markers_are_read_from_the_line_before_the_fence() {
    let md = "Text.\n\n<!-- runnable -->\n```sh\nares check a.toml\n```\n\n\
              <!-- runnable long -->\n```sh\nares evolve x.toml\nares plot r\n```\n\
              <!-- not run: needs OpenMPI -->\n```sh\nmpirun ares\n```\n\
              ```toml\nsteps = 1\n```\n```sh\necho unmarked\n```\n";
    let blocks = shell_blocks(md);
    let kinds: Vec<(usize, BlockKind)> = blocks.iter().map(|b| (b.line, b.kind)).collect();
    assert_eq!(
        kinds,
        vec![
            (4, BlockKind::Runnable),
            (9, BlockKind::Long),
            (14, BlockKind::NotRun),
            (20, BlockKind::Unmarked)
        ]
    );
    assert_eq!(blocks[1].code, "ares evolve x.toml\nares plot r\n");
}

#[test]
fn a_broken_block_fails_the_harness_naming_its_line() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let ares = Path::new(env!("CARGO_BIN_EXE_ares"));
    let good = "<!-- runnable -->\n```sh\nares check experiments/homing.toml\n```\n";
    assert_eq!(run_document("good.md", good, repo, ares).unwrap(), 1);
    let broken = format!(
        "{good}\nThen:\n\n<!-- runnable -->\n```sh\nares check experiments/no-such-file.toml\n```\n"
    );
    let Failed(message) = run_document("broken.md", &broken, repo, ares).unwrap_err();
    assert!(
        message.starts_with("broken.md:9: the block failed with Some(2)"),
        "{message}"
    );
    assert!(message.contains("no-such-file.toml"), "{message}");
    // A failing command in the middle of a block fails it (bash -e), as does a failing pipe.
    let middle = "<!-- runnable -->\n```sh\nfalse\necho after\n```\n";
    assert!(run_document("middle.md", middle, repo, ares).is_err());
    let pipe = "<!-- runnable -->\n```sh\nares simulate nothing.toml | head -1\n```\n";
    assert!(run_document("pipe.md", pipe, repo, ares).is_err());
    // An unmarked block fails the document before anything runs.
    let unmarked = "```sh\nares check experiments/homing.toml\n```\n";
    let Failed(message) = run_document("unmarked.md", unmarked, repo, ares).unwrap_err();
    assert!(message.starts_with("unmarked.md:1: a shell block without a marker"));
}

#[test]
fn a_block_that_rewrites_a_shipped_result_fails() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let ares = Path::new(env!("CARGO_BIN_EXE_ares"));
    let md = "<!-- runnable -->\n```sh\necho changed >> results/README.md\n```\n";
    let Failed(message) = run_document("rewrite.md", md, repo, ares).unwrap_err();
    assert_eq!(
        message,
        "rewrite.md: a block rewrote the shipped file results/README.md"
    );
}

#[test]
fn long_blocks_run_with_the_smaller_budget() {
    if !small_budget() {
        return;
    }
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let ares = Path::new(env!("CARGO_BIN_EXE_ares"));
    // 300 generations as written; 2 with the smaller budget, which the run folder records.
    let md = "<!-- runnable long -->\n```sh\n\
              ares evolve experiments/homing.toml --generations 300 -o run -q\n\
              grep -q '\"generations\": 2,' run/run.json\n\
              ares validate run --trials=100 -q | grep -q '5 fresh trials per level'\n```\n";
    assert_eq!(run_document("long.md", md, repo, ares).unwrap(), 1);
    // The same commands in a block not marked long run as written.
    let plain = md.replace("runnable long", "runnable").replace("300", "1");
    let Failed(message) = run_document("plain.md", &plain, repo, ares).unwrap_err();
    assert!(
        message.starts_with("plain.md:2: the block failed"),
        "{message}"
    );
}

// ---------------------------------------------------------------------------------------------
// Links
// ---------------------------------------------------------------------------------------------

/// GitHub's anchor of a heading: lower case, punctuation but `-` and `_` dropped, spaces as `-`.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || matches!(c, ' ' | '-' | '_'))
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// The anchors of a document's headings (outside code blocks).
fn anchors(markdown: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut fenced = false;
    for line in markdown.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
        } else if !fenced && line.starts_with('#') {
            out.push(anchor(line.trim_start_matches('#')));
        }
    }
    out
}

/// The relative link targets `](target)` of a document.
fn relative_links(markdown: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = markdown;
    while let Some(i) = rest.find("](") {
        rest = &rest[i + 2..];
        let Some(end) = rest.find(')') else { break };
        let target = &rest[..end];
        if !target.contains("://") && !target.starts_with("mailto:") {
            out.push(target.to_string());
        }
        rest = &rest[end..];
    }
    out
}

#[test]
fn every_relative_link_of_the_readme_and_the_guide_resolves() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    assert_eq!(anchor(" The brain's inputs"), "the-brains-inputs");
    assert_eq!(
        anchor("How honest is a champion's record"),
        "how-honest-is-a-champions-record"
    );
    assert_eq!(
        relative_links("[a](x.md#y) and [b](https://z) ![c](../r/p.svg)"),
        vec!["x.md#y".to_string(), "../r/p.svg".to_string()]
    );
    assert_eq!(
        anchors("# A\n```sh\n# not a heading\n```\n## B c"),
        vec!["a", "b-c"]
    );
    let mut bad = Vec::new();
    let mut checked = 0;
    for (name, text) in documents(repo) {
        let dir = repo.join(&name).parent().unwrap().to_path_buf();
        for link in relative_links(&text) {
            let (file, fragment) = match link.split_once('#') {
                Some((f, a)) => (f, Some(a)),
                None => (link.as_str(), None),
            };
            let path = if file.is_empty() {
                repo.join(&name)
            } else {
                dir.join(file)
            };
            checked += 1;
            if !path.exists() {
                bad.push(format!("{name}: {link}: no such file"));
                continue;
            }
            if let Some(fragment) = fragment {
                let target = std::fs::read_to_string(&path).unwrap_or_default();
                if !anchors(&target).iter().any(|a| a == fragment) {
                    bad.push(format!("{name}: {link}: no such heading"));
                }
            }
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
    assert!(checked >= 30, "only {checked} links");
}
