#!/usr/bin/env bash
# The README's gallery: every camera of the demo pack at its own time of day as a 1280x720 JPEG in
# docs/gallery/, and what each view shows (sky, ocean, terrain, the terrain's local contrast) in
# docs/gallery/coverage.md. Rebakes the demo first (a changed terrain recipe leaves its sources
# unchanged, so the demo alone would keep the old pack). About 5 minutes on lavapipe (2 cores).
#
#   bash scripts/gallery.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release --locked --bin demo -- --rebake --gallery docs/gallery
