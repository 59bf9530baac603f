#!/usr/bin/env bash
# Installs what limbic needs on a fresh Debian machine of this project's kind, and nothing when
# it is already there. Sourced by main.sh and test.sh.
#
# Today the only requirement is the Rust toolchain that the machine ships (cargo, rustc); the
# crates come from crates.io on the first build. Debian packages the later tasks need (Bullet,
# Python with fmpy) will be installed here.
set -euo pipefail

if ! command -v cargo >/dev/null 2>&1 && [ -x "$HOME/.cargo/bin/cargo" ]; then
    export PATH="$HOME/.cargo/bin:$PATH"
fi
if ! command -v cargo >/dev/null 2>&1; then
    echo "limbic setup: cargo not found; install the Rust toolchain (rustup) first" >&2
    exit 1
fi

# Debian packages needed by the build or the tests (none yet); installed only when missing.
APT_PACKAGES=()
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
