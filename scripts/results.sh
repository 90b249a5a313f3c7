#!/usr/bin/env bash
# The results page, docs/results.md, written from the sweeps' JSON lines in docs/results/ by
# `tooluse report --reasons`. With --run NAME... it first runs those sweeps again (two shards under
# GNU parallel), replacing their JSON lines. It also writes docs/settings.md from `tooluse settings`.
# Run from the project root after a build.
#
#   bash scripts/results.sh                       # rewrite the page from the stored results
#   bash scripts/results.sh --run kitchen-cut ycb-scrape
#   RESUME=1 bash scripts/results.sh --run ycb-scoop   # go on with the shards of a sweep cut short
#
# Sweeps: kitchen-cut, kitchen-scrape, kitchen-scoop (every bundled tool and container), ycb-cut,
# ycb-scrape, ycb-scoop (the YCB tools with the YCB, pan and bundled containers; needs the assets);
# gen-scrape-varied (generated tools and containers, each container turned any way by the seed;
# run it with SEEDS=3), gen-scrape-varied-knife (its chef's knife alone, the same way),
# gen-scrape-heldout (the same kinds at indices 100 and 101, which no change was judged on; SEEDS=3),
# gen-cut-blades (generated cleavers and table knives; SEEDS=3), gen-cut-knives (generated chef's,
# paring and bread knives; SEEDS=3), gen-cut-heldout (all five knife kinds at 100-101; SEEDS=3),
# gen-scoop (generated ladles and spoons with generated containers turned any way; SEEDS=3),
# gen-scoop-heldout (the same kinds at index 100, bowls 100 and 101; SEEDS=3).
# Perception checks (`tooluse eval-perception`, a table each): perception-dev (the generated
# containers 0-33 of every kind), perception-heldout (100-199), tools-dev and tools-heldout (the
# generated tools, the same ranges: segmentation, grasp, tip and fitness per task), three scan
# seeds each. The tool checks run on one job, which makes them bit-identical run to run.
# superquadric-recovery: the fitter on the EMS protocol (BENCH, bench_superquadric_fit's BM_Recovery).
# CLI (default build/apps/tooluse) is the program, SEEDS (default 1) the seeds per pair.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cli="${CLI:-$root/build/apps/tooluse}"
seeds="${SEEDS:-1}"
dir="$root/docs/results"
A="${TOOLUSE_ASSETS_DIR:-$root/../shared/assets}/objects"
Y="$A/ycb"
ycb_tools="$Y/030_fork/google_16k/textured.obj,$Y/031_spoon/google_16k/textured.obj,$Y/032_knife/google_16k/textured.obj,$Y/033_spatula/google_16k/textured.obj"
ycb_containers="$Y/024_bowl/google_16k/textured.obj,$Y/025_mug/google_16k/textured.obj,$Y/029_plate/google_16k/textured.obj,$Y/019_pitcher_base/google_16k/textured.obj,$A/pan_tefal/pan_tefal.obj,kitchen"

gen_scrape_tools="gen:spatula:0-1,gen:turner:0,gen:scraper:0,gen:chef_knife:0,gen:serving_spoon:0"
gen_containers="gen:bowl:0-1,gen:pan:0-1,gen:pot:0,gen:mug:0,gen:cup:0,gen:bucket:0,gen:dish:0,gen:plate:0"
heldout_scrape_tools="gen:spatula:100-101,gen:turner:100,gen:scraper:100,gen:chef_knife:100,gen:serving_spoon:100"
gen_scoop_tools="gen:ladle:0,gen:serving_spoon:0,gen:spoon:0"
gen_scoop_containers="gen:bowl:0-1,gen:pot:0,gen:bucket:0,gen:pan:0,gen:mug:0,gen:jar:0,gen:dish:0"
heldout_scoop_tools="gen:ladle:100,gen:serving_spoon:100,gen:spoon:100"
heldout_scoop_containers="gen:bowl:100-101,gen:pot:100,gen:bucket:100,gen:pan:100,gen:mug:100,gen:jar:100,gen:dish:100"
heldout_containers="gen:bowl:100-101,gen:pan:100-101,gen:pot:100,gen:mug:100,gen:cup:100,gen:bucket:100,gen:dish:100,gen:plate:100"

sweep_arguments() {  # NAME → the trials arguments
  case "$1" in
    kitchen-cut) echo "--task cut --tools kitchen" ;;
    kitchen-scrape) echo "--task scrape --tools kitchen --containers kitchen" ;;
    kitchen-scoop) echo "--task scoop --tools kitchen --containers kitchen" ;;
    ycb-cut) echo "--task cut --tools $ycb_tools" ;;
    ycb-scrape) echo "--task scrape --tools $ycb_tools --containers $ycb_containers" ;;
    ycb-scoop) echo "--task scoop --tools $ycb_tools --containers $ycb_containers" ;;
    gen-scrape-varied) echo "--task scrape --tools $gen_scrape_tools --containers $gen_containers --set episode.container_yaw_spread=3.1416" ;;
    gen-scrape-heldout) echo "--task scrape --tools $heldout_scrape_tools --containers $heldout_containers --set episode.container_yaw_spread=3.1416" ;;
    gen-scoop) echo "--task scoop --tools $gen_scoop_tools --containers $gen_scoop_containers --set episode.container_yaw_spread=3.1416" ;;
    gen-scoop-heldout) echo "--task scoop --tools $heldout_scoop_tools --containers $heldout_scoop_containers --set episode.container_yaw_spread=3.1416" ;;
    gen-cut-blades) echo "--task cut --tools gen:cleaver:0-3,gen:table_knife:0-3" ;;
    gen-cut-knives) echo "--task cut --tools gen:chef_knife:0-3,gen:paring_knife:0-3,gen:bread_knife:0-3" ;;
    gen-cut-heldout) echo "--task cut --tools gen:chef_knife:100-101,gen:paring_knife:100-101,gen:bread_knife:100-101,gen:cleaver:100-101,gen:table_knife:100-101" ;;
    gen-scrape-varied-knife) echo "--task scrape --tools gen:chef_knife:0 --containers $gen_containers --set episode.container_yaw_spread=3.1416" ;;
    *) echo "scripts/results.sh: no sweep '$1'" >&2; exit 2 ;;
  esac
}

mkdir -p "$dir"
if [ "${1:-}" = "--run" ]; then
  shift
  built_from="$("$cli" --version | sed -n 's/.*(\(.*\))$/\1/p')"  # the commit the CLI was built from
  for name in "$@"; do
    case "$name" in
      perception-dev | perception-heldout)
        range="$([ "$name" = perception-dev ] && echo 0-33 || echo 100-199)"
        "$cli" eval-perception --containers "gen:all:$range" --seeds 3 --jobs 2 > "$dir/$name.md"
        { echo "eval-perception --containers gen:all:$range --seeds 3"; echo "$built_from"; date -u +%F; } > "$dir/$name.run"
        continue ;;
      superquadric-recovery)
        # BENCH (default build/benchmarks/bench_superquadric_fit): the EMS protocol, 120 cases per
        # condition, every sampling, both scorings, both initial spreads
        bench="${BENCH:-$root/build/benchmarks/bench_superquadric_fit}"
        "$bench" --benchmark_filter='BM_Recovery/' --benchmark_format=json > "$dir/$name.json"
        { echo "$(basename "$bench") --benchmark_filter=BM_Recovery/"; echo "$built_from"; date -u +%F; } > "$dir/$name.run"
        continue ;;
      tools-dev | tools-heldout)
        range="$([ "$name" = tools-dev ] && echo 0-33 || echo 100-199)"
        "$cli" eval-perception --tools "gen:all:$range" --seeds 3 --jobs 1 > "$dir/perception-$name.md"
        { echo "eval-perception --tools gen:all:$range --seeds 3"; echo "$built_from"; date -u +%F; } > "$dir/perception-$name.run"
        continue ;;
    esac
    args="$(sweep_arguments "$name")"
    resume=""
    if [ "${RESUME:-0}" = 1 ]; then resume="--resume"; else rm -f "$dir/$name".shard-*.jsonl; fi
    # shellcheck disable=SC2086
    parallel --will-cite -j2 "$cli" trials $args --seeds "$seeds" --shard {}/2 $resume --out "$dir/$name.shard-{}.jsonl" ::: 0 1
    cat "$dir/$name".shard-*.jsonl > "$dir/$name.jsonl" && rm -f "$dir/$name".shard-*.jsonl
    { echo "trials $args --seeds $seeds" | sed "s#$root/##g; s#$A#ASSETS#g"; echo "$built_from${resume:+ (finished by a resumed run)}"; date -u +%F; } > "$dir/$name.run"
  done
fi

page="$root/docs/results.md"
run_line() {  # NAME → the command, commit and day it ran, from its .run file
  if [ -f "$dir/$1.run" ]; then
    mapfile -t run < "$dir/$1.run"
    echo "\`tooluse ${run[0]}\` at ${run[1]}, ${run[2]}."
    echo
  fi
}
{
  echo "# Results"
  echo
  echo "Written by \`bash scripts/results.sh\` from the JSON lines in \`docs/results/\` (one per trial, as"
  echo "\`tooluse trials\` wrote them); each section names the command, the commit it ran on and the day."
  echo "The reasons are the episodes' own. Do not edit this page: run the script."
  for f in "$dir"/*.jsonl; do
    [ -e "$f" ] || continue
    case "$f" in *.shard-*) continue ;; esac  # a sweep still running
    name="$(basename "$f" .jsonl)"
    echo
    echo "## $name"
    echo
    run_line "$name"
    "$cli" report "$f" --reasons --picture "$dir/$name.png" | sed "s#^heat map: $root/docs/#heat map: #; s#^\#\#\# #\#\#\# #"
  done
  for f in "$dir"/perception-*.md; do
    [ -e "$f" ] || continue
    name="$(basename "$f" .md)"
    echo
    echo "## $name"
    echo
    run_line "$name"
    sed '/^Out of bounds:/,$d; /^Judged unlike the truth:/,$d' "$f"  # the tables; the stored file lists every scan out of bounds
  done
  if [ -f "$dir/superquadric-recovery.json" ]; then
    echo
    echo "## superquadric-recovery"
    echo
    mapfile -t run < "$dir/superquadric-recovery.run"
    echo "\`${run[0]}\` at ${run[1]}, ${run[2]}: 120 cases per condition (seeds 1000-1119); success below 0.05,"
    echo "scored at arc length and on the 60 x 120 parametric grid; the initial spread mean-based (the default) or median-based."
    echo
    echo "| condition | cloud sampled | initial spread | success, arc length | success, parametric grid | median fit |"
    echo "|---|---|---|---|---|---|"
    python3 -c '
import json, sys
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    spread = "median" if b["name"].split("/")[4] == "1" else "mean"
    condition, sampling = b["label"].split(", ")
    print("| %s | %s | %s | %.1f %% | %.1f %% | %.2f ms |" % (condition, sampling, spread, b["success_pct"], b["success_grid_pct"], b["median_fit_ms"]))
' "$dir/superquadric-recovery.json"
  fi
  if [ -f "$dir/fuzz.txt" ]; then  # written by scripts/fuzz.sh --record
    echo
    echo "## fuzzing"
    echo
    mapfile -t run < "$dir/fuzz.run"
    echo "\`bash ${run[0]}\` at ${run[1]}, ${run[2]}: every target to 10⁶ executions or the time limit, ASan + UBSan."
    echo
    echo '```'
    cat "$dir/fuzz.txt"
    echo '```'
  fi
} > "$page"
echo "scripts/results.sh: wrote $page"
{
  echo "# Settings"
  echo
  echo "Every option \`--set NAME=VALUE\` (and \`set_episode_option\`) can change, with its default and range,"
  echo "as \`tooluse settings --markdown\` prints it (written by \`bash scripts/results.sh\`)."
  echo
  "$cli" settings --markdown
} > "$root/docs/settings.md"
echo "scripts/results.sh: wrote $root/docs/settings.md"
