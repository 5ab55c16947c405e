# Shared by the scripts (sourced): small helpers that several of them need.

# The run folders of DIR/seed-* that finished (hold a trajectory.csv), in seed order.
finished_runs() {
  find "$1" -mindepth 2 -maxdepth 2 -name trajectory.csv -printf '%h\n' 2>/dev/null | sort -V
}

# The Python the build found (Debian's, with numpy and matplotlib), else the first python3.
build_python() {
  local p
  p=$(sed -n 's/^CELLPOTTS_PYTHON_EXECUTABLE:INTERNAL=//p' "${1:-build}/CMakeCache.txt" 2>/dev/null)
  echo "${p:-python3}"
}

# The cellpotts binary the scripts run: CELLPOTTS_BIN, else build/bin/cellpotts, built first
# (with what it needs installed) when it is not there yet.
cellpotts_binary() {
  local bin=${CELLPOTTS_BIN:-build/bin/cellpotts}
  [[ -x "$bin" ]] || { scripts/install-deps.sh >&2; scripts/build.sh >&2; }
  echo "$bin"
}
