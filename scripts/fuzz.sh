#!/usr/bin/env bash
# Builds the libFuzzer targets with clang and runs one (or all) of them.
#   scripts/fuzz.sh list                 names of the targets
#   scripts/fuzz.sh NAME [SECONDS]       run one target (default 300 s)
#   scripts/fuzz.sh all [SECONDS]        run every target in turn
# The seed corpus is written by facet_make_seeds into build-fuzz/seeds/NAME (made by the code,
# not kept in the repository); new inputs go to build-fuzz/corpus/NAME; crashes are written to
# fuzz/findings/NAME/ (ignored by git).
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-fuzz
log="$build/build.log"
mkdir -p "$build"
if ! { CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
         -DFACET_BUILD_FUZZERS=ON -DFACET_BUILD_TESTS=OFF && ninja -C "$build"; } >"$log" 2>&1; then
  echo "fuzz.sh: the fuzz build failed; the end of $log:" >&2
  tail -n 40 "$log" >&2
  exit 1
fi
targets=$(cd "$build/fuzz" && ls facet_fuzz_* | sed 's/^facet_fuzz_//')
rm -rf "$build/seeds"
"$build/fuzz/facet_make_seeds" "$build/seeds"
run_one() {
  local name=$1 seconds=$2
  mkdir -p "$build/corpus/$name" "fuzz/findings/$name"
  echo "== fuzzing $name for $seconds s"
  "$build/fuzz/facet_fuzz_$name" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
    -artifact_prefix="fuzz/findings/$name/" -print_final_stats=1 \
    "$build/corpus/$name" "$build/seeds/$name"
}
case "${1:-list}" in
  list) echo "$targets" ;;
  all) for t in $targets; do run_one "$t" "${2:-300}"; done ;;
  *) run_one "$1" "${2:-300}" ;;
esac
