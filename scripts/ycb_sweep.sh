#!/usr/bin/env bash
# The YCB sweep of docs/skills.md: every YCB tool with every YCB and bundled container, for the
# three tasks, two shards at a time under GNU parallel. Run from the project root after a build.
set -euo pipefail
cli=${CLI:-build/apps/tooluse}
A=${TOOLUSE_ASSETS_DIR:-../shared/assets}/objects
Y=$A/ycb
tools=$Y/030_fork/google_16k/textured.obj,$Y/031_spoon/google_16k/textured.obj,$Y/032_knife/google_16k/textured.obj,$Y/033_spatula/google_16k/textured.obj
containers=$Y/024_bowl/google_16k/textured.obj,$Y/025_mug/google_16k/textured.obj,$Y/029_plate/google_16k/textured.obj,$Y/019_pitcher_base/google_16k/textured.obj,$A/pan_tefal/pan_tefal.obj,kitchen
out=${OUT:-sweep-results}; mkdir -p "$out"
for task in cut scrape scoop; do
  parallel --will-cite -j2 "$cli" trials --task $task --tools "$tools" --containers "$containers" --shard {}/2 --out "$out"/$task-{}.jsonl ::: 0 1
done
cat "$out"/{cut,scrape,scoop}-*.jsonl > "$out"/all.jsonl
"$cli" report "$out"/all.jsonl | tee "$out"/report.md
