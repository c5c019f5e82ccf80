#!/usr/bin/env bash
# The out-of-core goal (#22): a UDIM set of ≥ 8 GiB of .tx files rendered under tile-cache
# budgets, each render its own process, timed and its peak RSS measured (GNU time), beside the
# same frame with a procedural texture (the renderer's own memory) and with a budget that
# holds every tile the frame touches (nothing evicted: the "all resident" reference).
#
#   bench/out_of_core.sh [DIR] [TILES]    (default /tmp/dgtex-out-of-core, 32 tiles)
#
# Prints a Markdown table for bench/RESULTS.md. Generating the set takes ~6 s a tile.
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${1:-/tmp/dgtex-out-of-core}"
tiles="${2:-32}"
bin=build/release
"$bin/bench/dgtex_out_of_core" "$dir" "$tiles"
dgtex="$PWD/$bin/tools/dgtex/dgtex"
run() {  # name scene budget
  local log
  log="$(mktemp)"
  ( cd "$dir" && /usr/bin/time -f "%M %e" "$dgtex" render "$2" -o "$1.png" --threads 2 \
      ${3:+--texture-cache-mb "$3"} ) 2>"$log" >/dev/null
  local cache rss secs
  cache="$(sed -n 's/^dgtex render: texture cache: //p' "$log")"
  read -r rss secs < <(tail -n 1 "$log")
  printf '| %s | %s | %.0f | %s | %s |\n' "$1" "${3:--}" "$((rss / 1024))" "$secs" "${cache:--}"
  rm -f "$log"
}
echo "| render | --texture-cache-mb | peak RSS (MiB) | wall (s) | tile cache |"
echo "|---|---:|---:|---:|---|"
run baseline baseline.json ""
run resident udim.json 16384
run budget-256 udim.json 256
run budget-64 udim.json 64
run budget-16 udim.json 16
