#!/bin/sh
# Runs a test command when the shared scenes exist; otherwise exits 77 (ctest: skipped) and says why.
# Usage: run_if_shared.sh SHARED_DIR COMMAND...
dir=$1; shift
if [ ! -f "$dir/scenes/sponza.obj" ] || [ ! -f "$dir/scenes/CornellBox-Original.obj" ]; then
  echo "skipped: the shared scenes are not at $dir/scenes (set VKD_SHARED_DIR)"
  exit 77
fi
VKD_SHARED_DIR=$dir exec "$@"
