//! Builds the C part of the harness (never part of an FMU): the FMI 2.0 logger shim of the Rust
//! master (a variadic callback). The Jaco arm's Bullet shim is built by the plants crate.

fn main() {
    println!("cargo:rerun-if-changed=csrc/fmi_logger.c");
    cc::Build::new()
        .file("csrc/fmi_logger.c")
        .warnings(true)
        .extra_warnings(true)
        .warnings_into_errors(true)
        .compile("limbic_fmi_logger");

    commit();

    // With the `torch` feature: tch sets no rpath; write libtorch's folder into ours.
    println!("cargo:rerun-if-env-changed=DEP_TCH_LIBTORCH_LIB");
    if let Ok(lib) = std::env::var("DEP_TCH_LIBTORCH_LIB") {
        println!("cargo:rustc-link-arg=-Wl,-rpath,{lib}");
    }
}

/// `LIMBIC_COMMIT`: the commit run reports record (`jobs::run::Provenance`), "-dirty" when
/// tracked files differ from it. Recomputed when HEAD moves and when any source the binaries
/// are built from changes, so the mark follows the code that is compiled.
fn commit() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .current_dir(&root)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let commit = match git(&["rev-parse", "HEAD"]) {
        Some(head) => match git(&["status", "--porcelain", "--untracked-files=no"]) {
            Some(changes) if changes.is_empty() => head,
            _ => format!("{head}-dirty"),
        },
        None => "unknown".into(),
    };
    let mut watched: Vec<std::path::PathBuf> = ["src", "models", "fmu", "harness", "Cargo.lock"]
        .iter()
        .map(|p| root.join(p))
        .collect();
    if let Some(dir) = git(&["rev-parse", "--absolute-git-dir"]) {
        let dir = std::path::PathBuf::from(dir);
        watched.push(dir.join("HEAD"));
        if let Some(reference) = git(&["symbolic-ref", "-q", "HEAD"]) {
            watched.push(dir.join(reference));
        }
        watched.push(dir.join("packed-refs"));
    }
    // A path that does not exist would rerun the script on every build.
    for path in watched.iter().filter(|p| p.exists()) {
        println!("cargo:rerun-if-changed={}", path.display());
    }
    println!("cargo:rustc-env=LIMBIC_COMMIT={commit}");
}
