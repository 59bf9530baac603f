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

    // With the `torch` feature: tch sets no rpath; write libtorch's folder into ours.
    println!("cargo:rerun-if-env-changed=DEP_TCH_LIBTORCH_LIB");
    if let Ok(lib) = std::env::var("DEP_TCH_LIBTORCH_LIB") {
        println!("cargo:rustc-link-arg=-Wl,-rpath,{lib}");
    }
}
