#!/usr/bin/env bash
# The main job on the embedded default configuration: build everything, then collect 20
# random-policy episodes from the rapier cart-pole, fit the probabilistic ensemble and write
# results/fit/ (report.json and the SVG figures). Extra arguments go to `limbic fit`.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --release --workspace
target/release/limbic fit --task cartpole --episodes 20 --seed 0 --out results/fit "$@"
