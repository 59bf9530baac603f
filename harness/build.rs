//! Builds the C parts of the harness (never part of the FMU): the FMI logger shim of the Rust
//! master.
fn main() {
    println!("cargo:rerun-if-changed=csrc/fmi_logger.c");
    cc::Build::new()
        .file("csrc/fmi_logger.c")
        .warnings(true)
        .extra_warnings(true)
        .warnings_into_errors(true)
        .compile("limbic_fmi_logger");
}
