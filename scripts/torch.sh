#!/usr/bin/env bash
# Installs libtorch 2.13.0 (what tch 0.26 expects) for limbic's torch backend, once, into
# .cache/torch-2.13.0 (or $LIMBIC_TORCH_DIR), and exports LIBTORCH for the build. Sourced by
# test.sh after setup.sh.
#
# PyPI's torch==2.13.0 wheel is a CUDA build; with all its dependencies it is 2.7 GB. The lean
# route: the wheel without its dependencies plus the two CUDA libraries libtorch_cpu.so needs
# (libcudart.so.13, libcupti.so.13; the wheel's RPATH finds them in nvidia/cu13/lib), about
# 540 MB to download. (Python's `import torch` needs the full CUDA set — cuDNN, cuBLAS, ... — so
# this folder serves the Rust side only; examples/export_torch_weights.py wants a full PyTorch.)
set -euo pipefail

TORCH_VERSION="2.13.0"
_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
LIMBIC_TORCH_DIR="${LIMBIC_TORCH_DIR:-$_root/.cache/torch-$TORCH_VERSION}"
if [ ! -f "$LIMBIC_TORCH_DIR/.limbic-complete" ]; then
    echo "limbic setup: installing libtorch $TORCH_VERSION into $LIMBIC_TORCH_DIR" >&2
    rm -rf "$LIMBIC_TORCH_DIR"
    "$LIMBIC_PYTHON" -m pip install --quiet --disable-pip-version-check --no-deps --target "$LIMBIC_TORCH_DIR" \
        "torch==$TORCH_VERSION" nvidia-cuda-runtime==13.0.96 nvidia-cuda-cupti==13.0.85
    touch "$LIMBIC_TORCH_DIR/.limbic-complete"
fi
export LIBTORCH="$LIMBIC_TORCH_DIR/torch"
