//! Running the `ares` binary on a fuzzed input with a time limit, for the fuzz tests.

use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs `ares` with `args` (no standard input); None if it outlived `limit` (then it is
/// killed): a hang is a failure of its own.
pub fn ares_within(limit: Duration, args: &[&std::ffi::OsStr]) -> Option<Output> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ares"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run ares");
    let start = Instant::now();
    while child.try_wait().expect("wait for ares").is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    Some(child.wait_with_output().expect("ares's output"))
}
