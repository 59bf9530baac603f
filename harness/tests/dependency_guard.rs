//! The controller FMU's crate stays free of what must never reach its library: no plant (rapier,
//! the harness and its Bullet shim), no libtorch (tch), no command line or archive handling
//! (clap, zip), no dynamic loading (libloading). Read from `cargo tree`, so a dependency added
//! anywhere below the FMU crate fails here before it can leak into the shipped `.so`.

use std::process::Command;

const FORBIDDEN: [&str; 9] = [
    "limbic-harness",
    "limbic-torch",
    "rapier2d-f64",
    "parry2d-f64",
    "tch",
    "torch-sys",
    "clap",
    "zip",
    "libloading",
];

fn dependencies(package: &str) -> Vec<String> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let out = Command::new(env!("CARGO"))
        .args(["tree", "--offline", "-p", package, "-e", "normal,build"])
        .args(["--prefix", "none", "--format", "{p}"])
        .current_dir(root)
        .output()
        .expect("cargo tree");
    assert!(
        out.status.success(),
        "cargo tree: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_string)
        .collect()
}

#[test]
fn the_controller_fmu_crate_depends_on_no_plant_backend_or_tooling() {
    let deps = dependencies("limbic-fmu");
    assert!(deps.iter().any(|d| d == "limbic"), "{deps:?}");
    assert!(
        deps.iter().any(|d| d == "faer"),
        "the tree was read: {deps:?}"
    );
    for name in FORBIDDEN {
        assert!(
            !deps.iter().any(|d| d == name),
            "limbic-fmu depends on {name}: {deps:?}"
        );
    }
}

#[test]
fn the_guard_sees_a_forbidden_crate_where_there_is_one() {
    // The plant FMU simulates the cart-pole with rapier: the same reading finds it there.
    let deps = dependencies("limbic-plant-fmu");
    assert!(deps.iter().any(|d| d == "rapier2d-f64"), "{deps:?}");
}
