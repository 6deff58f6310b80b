#!/usr/bin/env bash
# The committed quick report (docs/report/quick): the report's --quick run in the release profile,
# written beside the checkout's docs. About 7.5 minutes on 2 cores with nothing beside it. CI runs
# only a smoke of three sections (.ci/run); run this after changing a technique or its measure, and
# commit what it writes with the README's figures that quote it.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -z "${XDG_RUNTIME_DIR:-}" ]; then
  XDG_RUNTIME_DIR="$(mktemp -d)"
  export XDG_RUNTIME_DIR
fi
cargo build --locked --release --bin report
out="$(mktemp -d)"
target/release/report --quick --out "$out"
rm -rf docs/report/quick
mkdir -p docs/report
cp -r "$out" docs/report/quick
echo "wrote docs/report/quick" >&2
