#!/usr/bin/env bash
# The whole test suite, optimised (the learning tests need it), as CI runs it.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
# libtorch for the torch backend (limbic-torch): installed once into .cache/, LIBTORCH exported.
source scripts/torch.sh
# Ray for the Ray front (python/limbic_ray) and its test.
source scripts/ray.sh
# libcosimpy: a third-party FMI master in the tests.
source scripts/masters.sh
# Build every member first: the FMU tests package the shared libraries that the two cdylib
# crates (fmu/, harness/plant-fmu/) produce. The harness's `torch` feature adds
# `limbic run --backend torch` (libtorch never reaches the FMU: a test checks its ldd).
cargo build --release --workspace --features limbic-harness/torch
# The test targets too, before the portable build: their dev-dependencies (proptest) widen the
# features of shared dependencies, which rebuilds the core and relinks the native cdylibs. Built
# now, the portable libraries below are the newest and the ones the FMU tests package.
cargo test --release --workspace --features limbic-harness/torch --no-run
# The libraries the FMUs ship, linked against glibc 2.17 (cargo-zigbuild); the FMU tests package
# them and check their symbol versions.
source scripts/portable.sh
cargo test --release --workspace --features limbic-harness/torch
