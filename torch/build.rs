//! tch links libtorch but sets no rpath: write the folder torch-sys found it in into the rpath
//! of this crate's tests, examples and benchmarks, so that they run without LD_LIBRARY_PATH.
//! (Dependents that link libtorch into their own binaries do the same in their build scripts.)
fn main() {
    println!("cargo:rerun-if-env-changed=DEP_TCH_LIBTORCH_LIB");
    if let Ok(lib) = std::env::var("DEP_TCH_LIBTORCH_LIB") {
        println!("cargo:rustc-link-arg=-Wl,-rpath,{lib}");
    }
}
