#!/usr/bin/env bash
# Installs what limbic needs on a fresh Debian machine of this project's kind, and nothing when
# it is already there. Sourced by main.sh and test.sh.
#
# Needs the Rust toolchain that the machine ships (cargo, rustc; the crates come from crates.io
# on the first build). From Debian: Bullet 3.24 (libbullet-dev, whose double-precision -float64
# libraries simulate the Jaco arm; the harness builds its C++ shim with cc), and gcc/g++ and
# valgrind for the FMU tests' C host. From PyPI, into the project's virtual environment
# (.cache/venv): fmpy (the fmpy master loop and `fmpy validate`).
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

# Python tools live in the project's own virtual environment, .cache/venv: fmpy (and numpy, which
# it brings) for the FMU tests here, Ray, libcosimpy and zig from the scripts that source this
# one. The system's interpreter is never written to (Debian's refuses it: PEP 668), nor the
# user's. To use an interpreter that already has fmpy instead, name it:
#   LIMBIC_PYTHON=/path/to/python3 ./scripts/test.sh
# (its missing packages are then installed into it). The venv's bin/ goes first on PATH, so
# `python3` in the scripts, the tests and the examples is this interpreter.
FMPY_VERSION="0.3.32"
LIMBIC_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ -z "${LIMBIC_PYTHON:-}" ]; then
    if ! command -v python3 >/dev/null 2>&1; then
        echo "limbic setup: python3 not found (the FMU tests drive the FMUs from fmpy)" >&2
        exit 1
    fi
    LIMBIC_VENV="$LIMBIC_ROOT/.cache/venv"
    if [ ! -x "$LIMBIC_VENV/bin/python3" ]; then
        echo "limbic setup: creating the Python virtual environment $LIMBIC_VENV" >&2
        if ! python3 -m venv "$LIMBIC_VENV" >/dev/null 2>&1; then
            # Debian's python3 needs its venv module (ensurepip) from python3-venv.
            rm -rf "$LIMBIC_VENV"
            sudo_cmd=""
            [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
            $sudo_cmd apt-get update -qq
            DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq python3-venv
            python3 -m venv "$LIMBIC_VENV"
        fi
    fi
    LIMBIC_PYTHON="$LIMBIC_VENV/bin/python3"
    case ":$PATH:" in
        *":$LIMBIC_VENV/bin:"*) ;;
        *) export PATH="$LIMBIC_VENV/bin:$PATH" ;;
    esac
fi
export LIMBIC_PYTHON
if ! "$LIMBIC_PYTHON" -c "import fmpy, numpy" >/dev/null 2>&1; then
    echo "limbic setup: installing fmpy==$FMPY_VERSION into $LIMBIC_PYTHON" >&2
    "$LIMBIC_PYTHON" -m pip install --quiet --disable-pip-version-check "fmpy==${FMPY_VERSION}"
fi
