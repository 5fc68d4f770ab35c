//! # ares-cli: the `ares` command
//!
//! A thin layer over the ares library crates: arguments are parsed by clap, files are read and
//! checked by the libraries, and every failure is reported once, on stderr. Bad input (a
//! scenario that does not check, a file that cannot be read, bad arguments) exits with code 2,
//! any other failure with code 1.
//!
//! ```text
//! ares simulate experiments/scenarios/arsim-default.toml --svg run.svg
//! ares evolve experiments/obstacle-avoidance.toml
//! ares compare --group ga=results/ga --group cmaes=results/cmaes --trials 100
//! ares check experiments/*.toml
//! ares bench
//! ```

mod archive;
mod archive_page;
mod archive_svg;
mod bench;
mod check;
mod clock;
mod cluster;
mod compare;
mod compare_plot;
mod compare_search;
mod completions;
mod evolve;
mod failure;
mod io_paths;
mod matrix_plot;
mod output;
mod plot;
mod plot_range;
mod progress_bar;
mod replay;
mod replay_team;
mod resume_state;
mod run_folder;
mod run_lock;
mod schema;
mod simulate;
mod simulate_team;
mod staging;
mod stop;
mod team_rows;
mod trace;
mod validate;
mod viewer;

pub use cluster::{Cluster, Engine};
pub use failure::{BadInput, Failure};
pub use stop::{STOPPED, clear_stop, request_stop};

/// The thread count of `--threads` (default: one per core), refusing 0.
pub(crate) fn threads(requested: Option<usize>) -> Result<usize, Failure> {
    match requested {
        Some(0) => Err(Failure::bad_input("--threads 0: give at least 1 thread")),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

use clap::{CommandFactory, Parser, Subcommand};
use std::process::ExitCode;

/// ares, the Autonomous Robot Evolution Simulator.
#[derive(Debug, Parser)]
#[command(name = "ares", version, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run one scenario file and write its trajectory (CSV, JSON, SVG) or print a summary.
    Simulate(simulate::SimulateArgs),
    /// Evolve a brain for an experiment file (or resume a run) and write its run folder.
    Evolve(evolve::EvolveArgs),
    /// Draw a run's fitness curve, its champion's trajectory and its validation plot (SVG).
    Plot(plot::PlotArgs),
    /// Re-run one trial of a champion (as its evaluation ran it, or a fresh one) with its trace.
    Replay(replay::ReplayArgs),
    /// Test a champion on fresh trials under matched and mismatched noise, or build the
    /// reality-gap matrix of several runs.
    Validate(validate::ValidateArgs),
    /// Compare groups of runs (for example optimisers) on common fresh trials: medians,
    /// Mann-Whitney U, A12, pictures.
    Compare(compare::CompareArgs),
    /// Measure robot-steps per second on one core for the fixed benchmark workloads.
    Bench(bench::BenchArgs),
    /// Read and check experiment and scenario files without running them.
    Check(check::CheckArgs),
    /// Write the JSON Schema of experiment or scenario files (for editors' TOML support).
    Schema(schema::SchemaArgs),
    /// Write a shell's completion script for `ares` to standard output.
    Completions(completions::CompletionsArgs),
    /// Write the manual page of `ares` (roff) to standard output, or every page to a folder.
    Man(completions::ManArgs),
}

/// Runs the `ares` command with the process's arguments.
///
/// Under `mpirun` (with the `mpi` feature) every rank runs it: `evolve`, `validate` and
/// `compare` spread their evaluations over the ranks, rank 0 alone writing and printing; the
/// other commands run on rank 0 only.
pub fn main() -> ExitCode {
    let cluster = Cluster::join();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            if cluster.is_coordinator() {
                let _ = e.print();
            }
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    match dispatch(cli, &cluster) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => cluster.fail(&failure),
    }
}

/// Runs the `ares` command with the arguments `args` (the first is the program's name, as in
/// `std::env::args`) in this process, on one node, printing what the command prints: for
/// callers such as the Python package. A bad argument is a bad-input failure.
pub fn run_args<I, T>(args: I) -> Result<(), Failure>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = Cli::try_parse_from(args).map_err(|e| Failure::bad_input(e.render()))?;
    dispatch(cli, &Cluster::join())
}

/// Runs a parsed command on `cluster`.
fn dispatch(cli: Cli, cluster: &Cluster) -> Result<(), Failure> {
    let distributed = matches!(
        cli.command,
        Command::Evolve(_) | Command::Validate(_) | Command::Compare(_)
    );
    if !distributed && !cluster.is_coordinator() {
        return Ok(());
    }
    match cli.command {
        Command::Simulate(args) => simulate::run(&args),
        Command::Evolve(args) => evolve::run(&args, cluster),
        Command::Plot(args) => plot::run(&args),
        Command::Replay(args) => replay::run(&args),
        Command::Validate(args) => validate::run(&args, cluster),
        Command::Compare(args) => compare::run(&args, cluster),
        Command::Bench(args) => bench::run(&args),
        Command::Check(args) => check::run(&args),
        Command::Schema(args) => schema::run(&args),
        Command::Completions(args) => completions::completions(&args, Cli::command()),
        Command::Man(args) => completions::man(&args, Cli::command()),
    }
}
