//! Crash-safe learned state (issue 16): a process killed with SIGKILL while it writes leaves
//! either the old or the new complete file, never a mix. The writer is this test binary itself,
//! re-run as a child on the ignored `writer_child` test; it rewrites one file in a loop through
//! `persist::write_atomic` (as `limbic run` writes controller_state.bin, weights.json and the
//! reports) with versions the parent can check byte for byte.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

const WRITER_ENV: &str = "LIMBIC_CRASH_WRITER_FILE";
const VERSION_BYTES: usize = 2 << 20;

/// Version `k` of the file: its number, then a body that depends on it in every byte.
fn version(k: u64) -> Vec<u8> {
    let mut bytes = k.to_le_bytes().to_vec();
    let mut state = k.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    while bytes.len() < VERSION_BYTES {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        bytes.extend_from_slice(&state.to_le_bytes());
    }
    bytes
}

/// The version the file holds, if it is one complete version.
fn complete_version(path: &Path) -> Option<u64> {
    let bytes = std::fs::read(path).ok()?;
    let k = u64::from_le_bytes(bytes.get(..8)?.try_into().ok()?);
    (bytes == version(k)).then_some(k)
}

#[test]
#[ignore = "the writer the crash test kills; run by it"]
fn writer_child() {
    let Some(path) = std::env::var_os(WRITER_ENV) else {
        return;
    };
    let path = PathBuf::from(path);
    let start = complete_version(&path).map_or(0, |k| k + 1);
    for k in start.. {
        limbic::persist::write_atomic(&path, &version(k)).unwrap();
    }
}

#[test]
fn a_writer_killed_at_any_moment_leaves_the_old_or_the_new_file() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("crash_safe");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("controller_state.bin");
    limbic::persist::write_atomic(&path, &version(0)).unwrap();
    let exe = std::env::current_exe().unwrap();
    // Seeded kill times between 5 and 120 ms: anywhere inside a write of 2 MiB or between two.
    let mut state: u64 = 0x5EED;
    let mut seen = Vec::new();
    for _ in 0..12 {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let delay = 5 + (state >> 33) % 116;
        let mut child = Command::new(&exe)
            .args([
                "--exact",
                "writer_child",
                "--ignored",
                "--test-threads",
                "1",
            ])
            .env(WRITER_ENV, &path)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(delay));
        child.kill().unwrap(); // SIGKILL on Unix: no destructor, no flush.
        child.wait().unwrap();
        let k = complete_version(&path)
            .unwrap_or_else(|| panic!("killed after {delay} ms: the file is not one version"));
        seen.push(k);
    }
    assert!(
        seen.windows(2).all(|w| w[0] <= w[1]),
        "versions only move forward: {seen:?}"
    );
    assert!(
        seen.last().copied().unwrap_or(0) > 0,
        "the writer never completed a write: {seen:?}"
    );
    // Nothing but the file and perhaps a dead writer's temporary remains.
    let stray: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "controller_state.bin" && !n.ends_with(".tmp"))
        .collect();
    assert!(stray.is_empty(), "{stray:?}");
}
