#!/usr/bin/env bash
# Runs the libFuzzer targets one after another: fuzz/run.sh [SECONDS] [FORMAT ...]
# (default 180 s each, formats obj off ply stl; `cli` is the command-line parser). Needs `cmake --preset fuzz &&
# cmake --build --preset fuzz` first. The working corpus grows in build/fuzz/corpus/<format>
# (seeded from fuzz/seeds/<format>); crashers land in build/fuzz/artifacts/<format>/.
# FUZZ_TIMEOUT (seconds, default 10) is libFuzzer's per-input limit, in wall-clock time: on a
# busy machine (or under nice) raise it, or CPU starvation reports inputs that take 0.2 s alone.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-180}
shift || true
formats=("$@")
[ ${#formats[@]} -gt 0 ] || formats=(obj off ply stl)
for f in "${formats[@]}"; do
  corpus=build/fuzz/corpus/$f
  artifacts=build/fuzz/artifacts/$f
  mkdir -p "$corpus" "$artifacts"
  echo "fuzz: $f for ${seconds}s (corpus $corpus, artifacts $artifacts)"
  target=fuzz_read_$f
  [ "$f" = cli ] && target=fuzz_command_line
  build/fuzz/bin/$target "$corpus" fuzz/seeds/$f -dict=fuzz/dict/$f.dict \
    -max_total_time="$seconds" -max_len=4096 -rss_limit_mb=2048 -timeout="${FUZZ_TIMEOUT:-10}" \
    -artifact_prefix="$artifacts/" -print_final_stats=1 || echo "fuzz: $f exited with status $? (a finding, or a bad option: see above)"
done
