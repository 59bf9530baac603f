#!/usr/bin/env bash
# Installs the Ray front's one dependency, Ray (pinned: the version limbic_ray is tested
# against), into the project's Python (scripts/setup.sh: .cache/venv or $LIMBIC_PYTHON) — only
# for the Ray front and its test; the FMU and the harness never need it. Sourced by test.sh
# after setup.sh.
set -euo pipefail

RAY_VERSION="2.40.0"
if ! "$LIMBIC_PYTHON" -c "import ray, ray.tune; assert ray.__version__ == '$RAY_VERSION'" >/dev/null 2>&1; then
    echo "limbic setup: installing ray[tune]==$RAY_VERSION (the Ray front)" >&2
    "$LIMBIC_PYTHON" -m pip install --quiet --disable-pip-version-check "ray[tune]==$RAY_VERSION"
fi
