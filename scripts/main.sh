#!/usr/bin/env bash
# The main job on the embedded default configuration: build everything, package the controller
# as an FMU (results/run/fmu/limbic_cartpole.fmu) and let it - the default emotion-modulated
# H-step controller, H_max = 6, driven through its FMI 2.0 functions - learn the rapier
# cart-pole swing-up from scratch for 20 episodes; writes results/run/ (report.json,
# learning_curve.svg, traces.json, controller_state.bin).
# Extra arguments go to `limbic run`.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
# The default members: everything but the torch backend, which needs libtorch (test.sh).
cargo build --release
# The FMU's libraries linked against glibc 2.17, so the packaged FMU loads on older systems.
source scripts/portable.sh
target/release/limbic run --task cartpole --episodes 20 --seed 0 --out results/run "$@"
