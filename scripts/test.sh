#!/usr/bin/env bash
# The whole test suite, optimised (the learning tests need it), as CI runs it.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo test --release --workspace
