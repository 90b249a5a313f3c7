#!/usr/bin/env bash
# run_fuzzer.sh BINARY SOURCE_DIR NAME WORK_DIR SECONDS [extra libFuzzer flags...]
# Replays tests/fuzz/regressions/NAME/* once each, then fuzzes NAME for SECONDS from the seeds in
# tests/fuzz/corpus/NAME/ (new inputs go to WORK_DIR/corpus, a finding to WORK_DIR/). The limits:
# 10 s for one input, 2 GiB of memory, 1 GiB in one allocation.
set -euo pipefail
bin="$1" src="$2" name="$3" work="$4" seconds="$5"; shift 5
limits=(-timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024)
dict=()
[ -f "$src/dictionaries/$name.dict" ] && dict=(-dict="$src/dictionaries/$name.dict")
mkdir -p "$work/corpus"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}" \
  LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$src/../lsan.supp}"
regressions="$src/regressions/$name"
if [ -d "$regressions" ] && [ -n "$(ls -A "$regressions")" ]; then
  "$bin" "${limits[@]}" "$regressions"/* 2>&1 | tail -n 3
  echo "fuzz $name: $(ls "$regressions" | wc -l) regression inputs replayed"
fi
"$bin" "${limits[@]}" "${dict[@]}" -max_total_time="$seconds" -print_final_stats=1 -artifact_prefix="$work/" "$@" \
  "$work/corpus" "$src/corpus/$name" 2> "$work/log.txt" || { tail -n 60 "$work/log.txt"; exit 1; }
grep -E "^stat::number_of_executed_units|^Done" "$work/log.txt" || true
echo "fuzz $name: ok"
