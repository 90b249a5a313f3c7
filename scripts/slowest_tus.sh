#!/usr/bin/env bash
# The slowest translation units of a build and what they spend it on, from clang's -ftime-trace.
#
#   scripts/slowest_tus.sh [BUILD_DIR] [-- cmake options...]
#
# Configures BUILD_DIR (default build-trace/) with clang++ -ftime-trace, builds it (TOOLUSE_JOBS,
# default 2; TOOLUSE_TRACE_TARGETS: only these targets), then prints every translation unit over
# 10 s: its time, the front end's and the back end's share, and the headers and template
# instantiations that cost it most.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dir="${1:-$root/build-trace}"; shift || true
[ "${1:-}" = "--" ] && shift
cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_FLAGS="-ftime-trace -ftime-trace-granularity=1000" -DTOOLUSE_BUILD_TESTS=ON -DTOOLUSE_BUILD_BENCHMARKS=OFF "$@" \
  >"$dir.configure.log" 2>&1 || { cat "$dir.configure.log"; exit 1; }
# shellcheck disable=SC2086  # a list of targets
cmake --build "$dir" -j"${TOOLUSE_JOBS:-2}" ${TOOLUSE_TRACE_TARGETS:+--target $TOOLUSE_TRACE_TARGETS} >/dev/null
python3 - "$dir" <<'PY'
import collections, json, pathlib, sys
rows = []
for trace in pathlib.Path(sys.argv[1]).rglob("*.json"):
    try:
        events = json.loads(trace.read_text())["traceEvents"]
    except (ValueError, KeyError):
        continue
    totals = {e["name"]: e["dur"] / 1e6 for e in events if e.get("name", "").startswith("Total ")}
    if "Total ExecuteCompiler" not in totals:
        continue
    sources, instances = collections.Counter(), collections.Counter()
    for e in events:
        if e.get("name") == "Source" and "/tooluse/" in e["args"]["detail"]:
            sources[e["args"]["detail"].split("/include/")[-1]] += e["dur"] / 1e6
        elif e.get("name") in ("InstantiateFunction", "InstantiateClass"):
            instances[e["args"]["detail"].split("<")[0]] += e["dur"] / 1e6
    rows.append((totals["Total ExecuteCompiler"], totals.get("Total Frontend", 0), totals.get("Total Backend", 0),
                 str(trace.relative_to(sys.argv[1])).removesuffix(".json"), sources, instances))
rows.sort(reverse=True)
print(f"{len(rows)} translation units, {sum(r[0] for r in rows):.0f} s of compiling in all")
for total, front, back, name, sources, instances in rows:
    if total < 10:
        break
    print(f"{total:6.1f} s  (front end {front:5.1f}, back end {back:5.1f})  {name}")
    print("          headers:   " + ", ".join(f"{n} {t:.0f} s" for n, t in sources.most_common(3)))
    print("          templates: " + ", ".join(f"{n} {t:.0f} s" for n, t in instances.most_common(3)))
PY
