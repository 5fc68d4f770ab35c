//! `ares completions` and `ares man`: shell completions and manual pages, made from the
//! command's own argument definitions (clap_complete, clap_mangen).

use crate::Failure;
use crate::output::write_stdout;
use anyhow::Context;
use clap::Args;
use clap_complete::Shell;
use std::path::PathBuf;

/// Arguments of `ares completions`.
#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell: bash, zsh, fish, elvish or powershell.
    shell: Shell,
}

/// Arguments of `ares man`.
#[derive(Debug, Args)]
pub struct ManArgs {
    /// Write `ares.1` and one page per command (`ares-evolve.1`, ...) into this folder (made
    /// if missing) instead of `ares.1` to standard output.
    #[arg(short, long, value_name = "DIR")]
    out: Option<PathBuf>,
}

/// Writes the completion script for `args.shell` to standard output.
pub fn completions(args: &CompletionsArgs, mut command: clap::Command) -> Result<(), Failure> {
    let mut script = Vec::new();
    clap_complete::generate(args.shell, &mut command, "ares", &mut script);
    write_stdout(&String::from_utf8_lossy(&script))
}

/// Renders one manual page.
fn render(command: clap::Command) -> Result<Vec<u8>, Failure> {
    let mut page = Vec::new();
    clap_mangen::Man::new(command)
        .render(&mut page)
        .context("rendering the manual page")?;
    Ok(page)
}

/// Writes the manual page (or, with --out, every page) of `command`.
pub fn man(args: &ManArgs, command: clap::Command) -> Result<(), Failure> {
    let command = command.name("ares");
    let Some(dir) = &args.out else {
        return write_stdout(&String::from_utf8_lossy(&render(command)?));
    };
    std::fs::create_dir_all(dir)
        .with_context(|| format!("--out {}: cannot make the folder", dir.display()))?;
    let mut pages = vec![(dir.join("ares.1"), render(command.clone())?)];
    for sub in command.get_subcommands() {
        let name = format!("ares-{}", sub.get_name());
        let page = render(sub.clone().name(name.clone()))?;
        pages.push((dir.join(format!("{name}.1")), page));
    }
    let mut names = Vec::new();
    for (path, page) in &pages {
        ares_sim::export::write_atomic(path, page)
            .with_context(|| format!("{}: cannot write the file", path.display()))?;
        names.push(path.display().to_string());
    }
    write_stdout(&format!("wrote {}\n", names.join(", ")))
}
