#!/usr/bin/env bash
# Installs what limbic needs on a fresh Debian machine of this project's kind, and nothing when
# it is already there. Sourced by main.sh and test.sh.
#
# Needs the Rust toolchain that the machine ships (cargo, rustc; the crates come from crates.io
# on the first build). From Debian: Bullet 3.24 (libbullet-dev, whose double-precision -float64
# libraries simulate the Jaco arm; the harness builds its C++ shim with cc), and gcc/g++ and
# valgrind for the FMU tests' C host. From PyPI: fmpy for the machine's python3 (the fmpy master
# loop and `fmpy validate`).
set -euo pipefail

if ! command -v cargo >/dev/null 2>&1 && [ -x "$HOME/.cargo/bin/cargo" ]; then
    export PATH="$HOME/.cargo/bin:$PATH"
fi
if ! command -v cargo >/dev/null 2>&1; then
    echo "limbic setup: cargo not found; install the Rust toolchain (rustup) first" >&2
    exit 1
fi

# Debian packages needed by the build or the tests; installed only when missing.
APT_PACKAGES=(gcc g++ valgrind libbullet-dev)
missing=()
for p in "${APT_PACKAGES[@]}"; do
    dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    sudo_cmd=""
    [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
    $sudo_cmd apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}"
fi

# fmpy (and numpy, which it brings) for the FMU tests, into the machine's python3.
FMPY_VERSION="0.3.32"
if ! command -v python3 >/dev/null 2>&1; then
    echo "limbic setup: python3 not found (the FMU tests drive the FMUs from fmpy)" >&2
    exit 1
fi
if ! python3 -c "import fmpy, numpy" >/dev/null 2>&1; then
    python3 -m pip install --quiet --disable-pip-version-check "fmpy==${FMPY_VERSION}"
fi
