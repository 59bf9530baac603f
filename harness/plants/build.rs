//! Builds the Jaco arm's Bullet shim (`csrc/jaco_bullet.cpp`, against Debian's double-precision
//! Bullet, `libbullet-dev`, installed by scripts/setup.sh) with the `bullet` feature; without it
//! (the plant FMU's library) nothing of C++ is built or linked.
use std::path::Path;

/// Debian's layout of `libbullet-dev` (see its `bullet-float64.pc`).
const BULLET_INCLUDE: &str = "/usr/include/bullet";
const BULLET_LIBS: &[&str] = &[
    "BulletDynamics-float64",
    "BulletCollision-float64",
    "LinearMath-float64",
];

fn main() {
    if std::env::var_os("CARGO_FEATURE_BULLET").is_some() {
        build_bullet_shim();
    }
}

fn build_bullet_shim() {
    println!("cargo:rerun-if-changed=csrc/jaco_bullet.cpp");
    println!("cargo:rerun-if-changed=csrc/jaco_bullet.h");
    let include = std::env::var("LIMBIC_BULLET_INCLUDE").unwrap_or(BULLET_INCLUDE.to_string());
    println!("cargo:rerun-if-env-changed=LIMBIC_BULLET_INCLUDE");
    if !Path::new(&include)
        .join("btBulletDynamicsCommon.h")
        .exists()
    {
        panic!(
            "Bullet's headers are not in {include}: install Debian's libbullet-dev \
             (scripts/setup.sh does), or point LIMBIC_BULLET_INCLUDE at them"
        );
    }
    cc::Build::new()
        .cpp(true)
        .std("c++17")
        .file("csrc/jaco_bullet.cpp")
        // Double precision everywhere: the -float64 libraries were built with it, and a
        // mismatch changes the layout of every Bullet type (silent memory corruption).
        .define("BT_USE_DOUBLE_PRECISION", None)
        .flag(format!("-isystem{include}"))
        .warnings(true)
        .extra_warnings(true)
        .warnings_into_errors(true)
        .compile("limbic_jaco_bullet");
    for lib in BULLET_LIBS {
        println!("cargo:rustc-link-lib=dylib={lib}");
    }
}
