#!/usr/bin/env bash
# The bench on a real GPU: builds the report in release, runs `report --only bench` (bake figures on this
# machine's cores, time to first frame and frame times of the demo at 1280x720 on the first Vulkan
# adapter), and copies report.json and REPORT.md to OUT (default target/bench-gpu). Fails when the
# adapter is a CPU rasteriser unless ALLOW_CPU=1, so a missing driver does not pass for GPU numbers.
#
#   bash scripts/bench-gpu.sh [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-target/bench-gpu}"
mkdir -p "$out"
if [ -z "${XDG_RUNTIME_DIR:-}" ]; then
  XDG_RUNTIME_DIR="$(mktemp -d)"
  export XDG_RUNTIME_DIR
fi
cargo build --release --locked --bin report
./target/release/report --only bench --out "$out" 2>&1 | tee "$out/bench.log"
if grep -q '"cpu_adapter": true' "$out/report.json" && [ "${ALLOW_CPU:-0}" != 1 ]; then
  echo "the adapter is a CPU rasteriser: these are not GPU numbers (ALLOW_CPU=1 keeps them)" >&2
  exit 1
fi
echo "wrote $out/REPORT.md and $out/report.json"
