//! The FMUs stand alone: the libraries they ship (the controller's and the cart-pole plant's)
//! need nothing but the C runtime, use no glibc symbol newer than 2.17 (so they load on every
//! distribution that co-simulation tools still target), and export nothing but the FMI
//! functions.

mod common;

use limbic_harness::fmu_build::{build_plant_fmu, locate_library, PLANT_LIBRARY};
use limbic_harness::master::library::FMI2_FUNCTIONS;
use limbic_harness::master::library3::FMI3_FUNCTIONS;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The newest glibc symbol version a shipped library may need (scripts/portable.sh).
const NEWEST_GLIBC: (u32, u32) = (2, 17);

fn shipped_libraries() -> Vec<PathBuf> {
    let task = common::small_task();
    let controller = common::unpacked(&task, "fmu_standalone");
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fmu_standalone_plant");
    let _ = std::fs::remove_dir_all(&dir);
    let plant = build_plant_fmu(&task, &locate_library(PLANT_LIBRARY).unwrap(), &dir).unwrap();
    let plant = limbic_harness::master::unpack(&plant, &dir.join("plant_unpacked")).unwrap();
    vec![controller.library_path(), plant.library_path()]
}

fn run(cmd: &str, args: &[&str], so: &Path) -> String {
    let out = Command::new(cmd)
        .args(args)
        .arg(so)
        .output()
        .unwrap_or_else(|e| panic!("{cmd}: {e}"));
    assert!(out.status.success(), "{cmd} {}", so.display());
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Every `GLIBC_x.y[.z]` version the library's dynamic symbols require, as (x, y).
fn glibc_versions(objdump: &str) -> Vec<(u32, u32)> {
    objdump
        .split(|c: char| c.is_whitespace() || c == '(' || c == ')')
        .filter_map(|w| w.strip_prefix("GLIBC_"))
        .filter_map(|v| {
            let mut parts = v.split('.').map(|p| p.parse::<u32>().ok());
            Some((parts.next()??, parts.next()??))
        })
        .collect()
}

#[test]
fn the_libraries_need_only_the_c_runtime_of_glibc_2_17_and_export_only_fmi2_and_fmi3() {
    for so in shipped_libraries() {
        let text = run("ldd", &[], &so);
        let allowed = [
            "linux-vdso.so",
            "libc.so",
            "libm.so",
            "libgcc_s.so",
            "libpthread.so",
            "libdl.so",
            "librt.so",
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
        let versions = glibc_versions(&run("objdump", &["-T"], &so));
        assert!(
            !versions.is_empty(),
            "{}: no glibc symbols read",
            so.display()
        );
        let newest = versions.iter().max().copied().unwrap();
        assert!(
            newest <= NEWEST_GLIBC,
            "{} needs GLIBC_{}.{} (at most {}.{} allowed): build the shipped libraries with \
             scripts/portable.sh (scripts/test.sh does)",
            so.display(),
            newest.0,
            newest.1,
            NEWEST_GLIBC.0,
            NEWEST_GLIBC.1
        );
        let symbols = run("nm", &["-D", "--defined-only"], &so);
        let mut exported: Vec<&str> = symbols
            .lines()
            .filter_map(|l| l.split_whitespace().nth(2))
            .collect();
        exported.sort_unstable();
        // Exactly the two standards' functions (34 + 75), nothing of Rust's or of any crate's.
        let mut expected: Vec<&str> = FMI2_FUNCTIONS
            .iter()
            .chain(FMI3_FUNCTIONS)
            .copied()
            .collect();
        expected.sort_unstable();
        assert_eq!(exported, expected, "{}", so.display());
    }
}

#[test]
fn symbol_versions_are_read_from_objdump() {
    let sample = "0000 DF *UND* 0000 (GLIBC_2.2.5) memcpy\n0000 DF *UND* 0000 (GLIBC_2.34) \
                  pthread_create\n0000 DF *UND* GLIBCXX_3.4 _Znwm";
    assert_eq!(glibc_versions(sample), vec![(2, 2), (2, 34)]);
}
