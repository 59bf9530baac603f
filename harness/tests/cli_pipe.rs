//! The command line under a reader that stops early (`limbic … | head -1`).

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

/// Summaries far longer than a pipe's buffer (Fig. 8's, twenty times: about 120 KB against
/// Linux's 64 KiB), read one line and closed: the command ends without a panic's message
/// (before the fix, `println!` panicked with "failed printing to stdout: Broken pipe").
#[test]
fn a_closed_pipe_ends_the_command_quietly() {
    let data = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/figures/figure8.data.json"
    );
    let mut child = Command::new(env!("CARGO_BIN_EXE_limbic"))
        .args(["experiment", "--summarise"])
        .args([data; 20])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(
        first.contains("figure8.data.json"),
        "the first file named: {first:?}"
    );
    // The reader is gone: what the command still prints meets a closed pipe.
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out.status.success() || stderr.is_empty(), "{stderr}");
}
