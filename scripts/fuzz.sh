#!/usr/bin/env bash
# tooluse fuzzing, for runs longer than the test suite's 10 s a target.
#
#   scripts/fuzz.sh [--runs N] [--seconds S] [--record] [TARGET...]
#
# Builds the libFuzzer targets of tests/fuzz (clang, ASan + UBSan) in build-fuzz/, then runs each
# TARGET (default: all of them), two at a time, until N executions (default 1 000 000) or S seconds
# (default 1 800). Corpora grow in build-fuzz/tests/fuzz/work/TARGET/corpus and are kept between
# runs; a finding is written beside them and ends that target's run. Prints one line a target:
# executions, seconds, and the finding if any; --record also writes those lines into
# docs/results/fuzz.txt, in place of the same targets' earlier lines (and the command, commit and
# day to fuzz.run) for the results page.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TOOLUSE_FUZZ_BUILD_DIR:-$root/build-fuzz}"
runs=1000000 seconds=1800 record=0 targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --record) record=1; shift ;;
    -*) echo "usage: scripts/fuzz.sh [--runs N] [--seconds S] [--record] [TARGET...]" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
all=(fuzz_cloud_ply fuzz_cloud_pcd fuzz_cloud_xyz fuzz_mesh_obj fuzz_mesh_stl fuzz_mesh_ply fuzz_mesh_dae fuzz_urdf fuzz_settings
     fuzz_result_json fuzz_trajectory_csv fuzz_corpus_names)
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DTOOLUSE_BUILD_TESTS=ON -DTOOLUSE_SANITIZE=ON -DTOOLUSE_FUZZ=ON \
  -DTOOLUSE_BUILD_BENCHMARKS=OFF -DTOOLUSE_BUILD_EXAMPLES=OFF -DTOOLUSE_BUILD_APPS=OFF -DTOOLUSE_BUILD_COMPILED=OFF >/dev/null
cmake --build "$build" -j2 --target "${targets[@]}"
export LSAN_OPTIONS="suppressions=$root/tests/lsan.supp"
fuzz_one() {
  local name="$1" work="$build/tests/fuzz/work/$1" src="$root/tests/fuzz"
  mkdir -p "$work/corpus"
  local dict=()
  [ -f "$src/dictionaries/$name.dict" ] && dict=(-dict="$src/dictionaries/$name.dict")
  local start status=0
  start=$(date +%s)
  "$build/tests/fuzz/$name" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 "${dict[@]}" -runs="$runs" -max_total_time="$seconds" \
    -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" "$src/corpus/$name" > "$work/log.txt" 2>&1 || status=$?
  local executed finding=""
  executed=$(grep -a "^stat::number_of_executed_units" "$work/log.txt" | awk '{print $2}')
  [ "$status" -ne 0 ] && finding="finding: $(grep -aoE "(crash|leak|timeout|oom|slow-unit)-[0-9a-f]+" "$work/log.txt" | tail -n 1) ($(grep -aE "^SUMMARY|ERROR: libFuzzer" "$work/log.txt" | head -n 1))"
  printf "%-22s %10s executions %6s s %s\n" "$name" "${executed:-?}" "$(( $(date +%s) - start ))" "${finding:-no finding}"
}
export -f fuzz_one
export build root runs seconds
table="$(printf "%s\n" "${targets[@]}" | xargs -P 2 -I{} bash -c 'fuzz_one {}' | sort)"
echo "$table"
if [ "$record" -eq 1 ]; then  # the lines of the targets run replace theirs; the others stay
  kept="$(grep -v -E "^($(IFS='|'; echo "${targets[*]}")) " "$root/docs/results/fuzz.txt" 2>/dev/null || true)"
  printf "%s\n%s\n" "$kept" "$table" | sed '/^$/d' | sort > "$root/docs/results/fuzz.txt"
  printf "scripts/fuzz.sh --runs %s --seconds %s\n%s\n%s\n" "$runs" "$seconds" "$(git -C "$root" rev-parse --short HEAD)" "$(date +%F)" > "$root/docs/results/fuzz.run"
fi
