#!/bin/sh
# The per-log table of docs/scanmatch.md: for each corrected CARMEN log, noisy odometry alone and
# scan matching with --odometry none / noisy, each without and with loop closure, evaluated
# against the log's corrected poses (1 m and 10 m relative errors, ATE). Prints one markdown row
# per run. FLAGS are added to every scanmatch run (e.g. FLAGS=--sub-cell).
# Usage: [MODES="noisy noisy-lc"] [FLAGS=...] bench/scanmatch/real_logs.sh FACET_BINARY DATA_DIR OUT_DIR [LOG_NAME...]
set -eu
facet=$1 data=$2 out=$3
shift 3
mkdir -p "$out"
logs=${*:-aces csail fhw freiburg-079 freiburg-101 intel orebro seattle}
for name in $logs; do
  log="$data/$name-corrected.log.gz"
  for mode in ${MODES:-odometry none none-lc noisy noisy-lc}; do
    case $mode in
      odometry) args="--odometry noisy --odometry-only" ;;
      none) args="--odometry none --no-loop-closure" ;;
      none-lc) args="--odometry none" ;;
      noisy) args="--odometry noisy --no-loop-closure" ;;
      noisy-lc) args="--odometry noisy --map $out/$name-map.pgm" ;;
    esac
    "$facet" scanmatch "$log" $args ${FLAGS:-} -o "$out/$name-$mode.txt" --json > "$out/$name-$mode.json"
    "$facet" eval trajectory --est "$out/$name-$mode.txt" --ref "$log" --json > "$out/$name-$mode-eval.json"
    python3 - "$name" "$mode" "$out/$name-$mode.json" "$out/$name-$mode-eval.json" <<'PY'
import json, sys
name, mode, run, ev = sys.argv[1], sys.argv[2], json.load(open(sys.argv[3])), json.load(open(sys.argv[4]))
seg = {round(s["length_m"]): s for s in ev["segments"]}
def cell(L):
    s = seg.get(L)
    return "–" if not s or not s["pairs"] else "%.3f / %.2f" % (s["translation_mean_m"], s["rotation_mean_deg"])
print("| %s | %d | %s | %.3f | %s | %s | %s | %d | %.1f |" % (
    name, run["scans"], mode, ev["ate_rmse_m"], cell(1), cell(10),
    "%d/%d" % (run["loop_closures"], run["loop_attempts"]) if run["loop_closure"] else "–",
    run["fallbacks"], run["time_ms"] / run["scans"]))
PY
  done
done
