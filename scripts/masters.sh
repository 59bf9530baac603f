#!/usr/bin/env bash
# Installs the third-party co-simulation master the tests drive the FMUs with: libcosim (Open
# Simulation Platform) through libcosimpy, pinned; its wheel carries libcosim itself. Sourced by
# test.sh after setup.sh. (ecospy is not installed: it needs Debian's libtbb12 and an executable
# bit set by hand on the proxy it ships; see the README.)
set -euo pipefail

LIBCOSIMPY_VERSION="0.0.6"
if ! "$LIMBIC_PYTHON" -c "import libcosimpy" >/dev/null 2>&1; then
    echo "limbic setup: installing libcosimpy==$LIBCOSIMPY_VERSION (a third-party FMI master)" >&2
    "$LIMBIC_PYTHON" -m pip install --quiet --disable-pip-version-check "libcosimpy==$LIBCOSIMPY_VERSION"
fi
