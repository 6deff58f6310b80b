#!/usr/bin/env bash
# Cycles references: renders each scene of tools/blender/reference_scenes.py (or the ones named) with its
# committed sample count into src/report/cycles/SCENE/ (scene.glb, reference.exr, meta.json), with
# Blender 3.4's Cycles on the CPU. About 15 minutes for all of them on 2 cores (each scene renders twice:
# the second render, with another seed, measures the noise written to meta.json).
#
#   bash scripts/cycles-references.sh [SCENE...]
set -euo pipefail
cd "$(dirname "$0")/.."
scenes=("$@")
if [ ${#scenes[@]} -eq 0 ]; then
  scenes=(sun_direct sun_bounce room helmet ambient units)
fi
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
for scene in "${scenes[@]}"; do
  out="src/report/cycles/$scene"
  # Blender exits 0 when a --python script raises, unless told an exit code for it.
  if ! blender -b --factory-startup --python-exit-code 1 --python tools/blender/reference_scenes.py \
    -- "$scene" "$out" >"$log" 2>&1; then
    tail -n 30 "$log" >&2
    echo "cycles-references: $scene failed" >&2
    exit 1
  fi
  grep '^reference_scenes:' "$log"
done
