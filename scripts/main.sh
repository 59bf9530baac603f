#!/usr/bin/env bash
# The main job on the embedded default configuration: build everything, then let the default
# controller (emotion-modulated H-step control, H_max = 6) learn the rapier cart-pole swing-up
# from scratch for 20 episodes and write results/run/ (report.json, learning_curve.svg,
# traces.json).
# Extra arguments go to `limbic run`.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --release --workspace
target/release/limbic run --task cartpole --episodes 20 --seed 0 --out results/run "$@"
