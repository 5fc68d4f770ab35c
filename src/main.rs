//! The `ares` command; all of its work is done by the `ares-cli` library.

fn main() -> std::process::ExitCode {
    ares_cli::main()
}
