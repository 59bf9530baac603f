//! The controller FMU stands alone: its library needs nothing but the C runtime, and exports
//! nothing but the FMI functions.

mod common;

use std::process::Command;

#[test]
fn the_library_needs_only_the_c_runtime_and_exports_only_fmi2() {
    let fmu = common::unpacked(&common::small_task(), "fmu_standalone");
    let so = fmu.library_path();
    let out = Command::new("ldd").arg(&so).output().expect("ldd");
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let allowed = [
        "linux-vdso.so",
        "libc.so",
        "libm.so",
        "libgcc_s.so",
        "ld-linux",
    ];
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let name = line.split_whitespace().next().unwrap_or("");
        assert!(
            allowed.iter().any(|a| name.contains(a)),
            "{} depends on {name}:\n{text}",
            so.display()
        );
    }
    let out = Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(&so)
        .output()
        .expect("nm");
    let symbols = String::from_utf8_lossy(&out.stdout);
    let exported: Vec<&str> = symbols
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2))
        .collect();
    assert_eq!(exported.len(), 34, "{exported:?}");
    assert!(
        exported.iter().all(|s| s.starts_with("fmi2")),
        "{exported:?}"
    );
}
