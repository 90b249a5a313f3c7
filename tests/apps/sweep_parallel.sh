#!/usr/bin/env bash
# A sweep split into two shards run side by side by GNU parallel, merged, and reported: every
# trial appears once, and the table has the known outcome of each tool.
set -euo pipefail
cli="$1" work="$2"
rm -rf "$work" && mkdir -p "$work" && cd "$work"
parallel --will-cite --halt now,fail=1 -j2 "$cli" trials --task cut --tools chef_knife,spatula_flat --shard {}/2 --out shard{}.jsonl ::: 0 1
cat shard0.jsonl shard1.jsonl > all.jsonl
test "$(wc -l < all.jsonl)" -eq 2
grep -q '"tool":"chef_knife"' shard0.jsonl   # trial 0 belongs to shard 0
grep -q '"tool":"spatula_flat"' shard1.jsonl
"$cli" report all.jsonl | tee report.md
grep -q '| chef_knife | 1/1 | 1/1 |' report.md    # the chef's knife cuts the block
grep -q '| spatula_flat | 0/1 | 0/1 |' report.md  # a spatula has no blade: refused
test -s all.png
echo "sweep under GNU parallel: ok"
