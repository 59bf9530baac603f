//! The crate boundaries, as Cargo sees them. The controller FMU's crate stays free of what must
//! never reach its library: no plant (rapier, the plants crate and its Bullet shim, the
//! harness), no libtorch (tch), no command line or archive handling (clap, zip), no dynamic
//! loading (libloading); the plant FMU's crate has rapier but nothing else of that list, no
//! Bullet and no controller (neither the core nor the controller FMU: the plants share only
//! `limbic-conventions` with the core); the FMI layer knows no model (not even the core), and
//! the core no FMI. Read from
//! `cargo tree`, so a dependency added anywhere below these crates fails here before it can leak
//! into a shipped `.so`.

use std::process::Command;

const FORBIDDEN: [&str; 10] = [
    "limbic-harness",
    "limbic-plants",
    "limbic-torch",
    "rapier2d-f64",
    "parry2d-f64",
    "tch",
    "torch-sys",
    "clap",
    "zip",
    "libloading",
];

/// Every package below `package` (itself included), one `name version` line each with the
/// features it is built with.
fn tree(package: &str) -> Vec<(String, String)> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let out = Command::new(env!("CARGO"))
        .args(["tree", "--offline", "-p", package, "-e", "normal,build"])
        .args(["--prefix", "none", "--format", "{p}|{f}"])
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
        .filter_map(|l| {
            let (p, f) = l.split_once('|')?;
            Some((p.split_whitespace().next()?.to_string(), f.to_string()))
        })
        .collect()
}

fn dependencies(package: &str) -> Vec<String> {
    tree(package).into_iter().map(|(p, _)| p).collect()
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
fn the_plant_fmu_crate_has_rapier_and_nothing_else_forbidden_and_no_bullet() {
    // The plant FMU simulates the cart-pole with rapier: the same reading finds it there (so
    // the guard sees a forbidden crate where there is one).
    let tree = tree("limbic-plant-fmu");
    let deps: Vec<&str> = tree.iter().map(|(p, _)| p.as_str()).collect();
    assert!(deps.contains(&"rapier2d-f64"), "{deps:?}");
    for name in FORBIDDEN {
        if !matches!(name, "rapier2d-f64" | "parry2d-f64" | "limbic-plants") {
            assert!(
                !deps.contains(&name),
                "limbic-plant-fmu depends on {name}: {deps:?}"
            );
        }
    }
    let plants = tree.iter().find(|(p, _)| p == "limbic-plants");
    let (_, features) = plants.expect("the plant FMU is built from limbic-plants");
    assert!(
        !features.split(',').any(|f| f == "bullet"),
        "the plant FMU's plants are built with Bullet: {features}"
    );
}

#[test]
fn the_plants_and_the_plant_fmu_carry_no_controller() {
    // They share the task file's conventions with the core (limbic-conventions), not the core.
    for package in ["limbic-plants", "limbic-plant-fmu"] {
        let deps = dependencies(package);
        assert!(
            deps.iter().any(|d| d == "limbic-conventions"),
            "the tree was read: {deps:?}"
        );
        for name in ["limbic", "limbic-controller-fmu", "faer", "clarabel"] {
            assert!(
                !deps.iter().any(|d| d == name),
                "{package} depends on {name}: {deps:?}"
            );
        }
    }
}

#[test]
fn the_fmi_layer_knows_no_model_and_the_core_no_fmi() {
    let fmi = dependencies("limbic-fmi");
    assert!(fmi.iter().any(|d| d == "thiserror"), "{fmi:?}");
    for name in [
        "limbic",
        "limbic-controller-fmu",
        "faer",
        "nalgebra",
        "clarabel",
    ] {
        assert!(
            !fmi.iter().any(|d| d == name),
            "limbic-fmi depends on {name}: {fmi:?}"
        );
    }
    let core = dependencies("limbic");
    assert!(core.iter().any(|d| d == "faer"), "{core:?}");
    for name in ["limbic-fmi", "limbic-controller-fmu", "libloading"] {
        assert!(
            !core.iter().any(|d| d == name),
            "the core depends on {name}: {core:?}"
        );
    }
}
