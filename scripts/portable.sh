#!/usr/bin/env bash
# Builds the two libraries that FMUs ship (the controller's and the cart-pole plant's) against
# glibc 2.17's symbols, so that the FMUs load on every distribution that co-simulation tools
# still target (Ubuntu 20.04 has glibc 2.31, RHEL/CentOS 7 2.17). cargo-zigbuild links them
# with zig's glibc 2.17 stubs; zig comes from PyPI (ziglang), cargo-zigbuild from crates.io,
# both pinned and installed once. The libraries land in target/x86_64-unknown-linux-gnu/release/,
# where `limbic fmu build` (and `limbic run`) take them whenever they are at least as new as
# the native build's. Sourced by main.sh and test.sh after the native build.
set -euo pipefail

ZIGLANG_VERSION="0.13.0"
CARGO_ZIGBUILD_VERSION="0.25.0"
GLIBC_TARGET="x86_64-unknown-linux-gnu.2.17"

if ! "$LIMBIC_PYTHON" -m ziglang version 2>/dev/null | grep -qx "$ZIGLANG_VERSION"; then
    echo "limbic setup: installing ziglang==$ZIGLANG_VERSION (links the FMU libraries against glibc 2.17)" >&2
    "$LIMBIC_PYTHON" -m pip install --quiet --disable-pip-version-check "ziglang==$ZIGLANG_VERSION"
fi
if ! cargo-zigbuild --version 2>/dev/null | grep -qx "cargo-zigbuild $CARGO_ZIGBUILD_VERSION"; then
    echo "limbic setup: installing cargo-zigbuild $CARGO_ZIGBUILD_VERSION" >&2
    cargo install --quiet --locked --version "$CARGO_ZIGBUILD_VERSION" cargo-zigbuild
fi
# cargo-zigbuild runs zig as `python3 -m ziglang`: the project's interpreter, which has it.
export CARGO_ZIGBUILD_PYTHON_PATH="$LIMBIC_PYTHON"
# Each library alone: built on its own, the plant FMU's plants have no Bullet (their `bullet`
# feature is off), so it needs no libstdc++ either.
cargo zigbuild --release -p limbic-fmu --target "$GLIBC_TARGET"
cargo zigbuild --release -p limbic-plant-fmu --target "$GLIBC_TARGET"
# Up to date with the sources now (cargo rebuilt them or found them fresh): mark them so, so that
# they are preferred over a native build made earlier from the same sources.
touch "target/x86_64-unknown-linux-gnu/release/liblimbic_fmu.so" \
      "target/x86_64-unknown-linux-gnu/release/liblimbic_plant_fmu.so"
