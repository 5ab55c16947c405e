#!/usr/bin/env bash
# Configures and builds cellpotts (Release) into ${BUILD_DIR:-build}.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build_dir" -j "$(nproc)"
# Make `import cellpotts` work for this user's Python 3 (docs/python.md): a .pth file in the
# user site-packages naming this build's package folder. CELLPOTTS_NO_PTH=1 skips it.
if [[ -d "$build_dir/python/cellpotts" && -z "${CELLPOTTS_NO_PTH:-}" ]]; then
  source scripts/common.sh
  if site=$("$(build_python "$build_dir")" -m site --user-site 2>/dev/null) && mkdir -p "$site" 2>/dev/null; then
    realpath "$build_dir/python" > "$site/cellpotts-build.pth"
    echo "build: 'import cellpotts' now finds $(realpath "$build_dir/python") (via $site/cellpotts-build.pth)"
  fi
fi
