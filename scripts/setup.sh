#!/usr/bin/env bash
# tooluse setup: installs the Debian packages the project needs (only the missing ones), then
# configures, builds and runs either the demo or the test suite.
#
#   scripts/setup.sh demo [--out DIR]   build in Release and run the bundled demo
#   scripts/setup.sh test [--no-sanitize] build, run ctest, then the ASan+UBSan stage (with 10 s of
#                                         libFuzzer on every reader)
#   scripts/setup.sh deps               only install the packages
#
# Environment: TOOLUSE_BUILD_DIR (default build/: the demo's build), TOOLUSE_TEST_BUILD_DIR
# (default build-test/, and build-test-asan/ beside it), TOOLUSE_TEST_CXX (default clang++),
# TOOLUSE_DEMO_CXX (default clang++ where installed), TOOLUSE_ASSETS_DIR (default ../shared/assets),
# TOOLUSE_JOBS (default 2).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TOOLUSE_BUILD_DIR:-$root/build}"
test_build="${TOOLUSE_TEST_BUILD_DIR:-$root/build-test}"
jobs="${TOOLUSE_JOBS:-2}"

packages=(
  build-essential cmake ninja-build pkg-config lld
  clang libclang-rt-14-dev libfuzzer-14-dev   # the test build's compiler, its sanitizer runtimes and libFuzzer
  libeigen3-dev libceres-dev liburdfdom-dev liburdfdom-headers-dev
  libpcl-dev libbullet-dev libbullet-extras-dev
  catch2 libbenchmark-dev libcli11-dev nlohmann-json3-dev libstb-dev libcairo2-dev libassimp-dev libnanoflann-dev parallel
  liborocos-kdl-dev libalglib-dev libmujoco-dev   # peers measured by tests and benchmarks only
)

install_deps() {
  local missing=()
  for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed"; then
      missing+=("$p")
    fi
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "tooluse: installing ${#missing[@]} missing Debian packages: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

configure() {  # configure DIR BUILD_TYPE [extra cmake args...]
  local dir="$1" type="$2"; shift 2
  # Ninja builds every target of a build in parallel (make ran the demo's programs one by one);
  # a folder configured with another generator is configured anew.
  if [ -f "$dir/CMakeCache.txt" ] && ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$dir/CMakeCache.txt"; then rm -rf "$dir"; fi
  cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE="$type" \
    ${TOOLUSE_ASSETS_DIR:+-DTOOLUSE_ASSETS_DIR="$TOOLUSE_ASSETS_DIR"} "$@" >/dev/null
}

run_tests() {  # run_tests DIR LABEL
  local dir="$1" label="$2"
  echo "tooluse: [$label] running the test suite"
  (cd "$dir" && ctest -j"$jobs" --output-on-failure --timeout 900)
}

cmd="${1:-demo}"; shift || true
case "$cmd" in
  deps)
    install_deps ;;
  demo)
    # The numbered examples in order (fit, controller, tool and container features, then scrape,
    # scoop and cut on the simulated PR2, and a pour written outside the library), then the demo's tables; everything lands in --out.
    out="tooluse-demo"
    while [ $# -gt 0 ]; do
      case "$1" in --out) out="$2"; shift 2 ;; *) echo "usage: scripts/setup.sh demo [--out DIR]" >&2; exit 2 ;; esac
    done
    install_deps
    # clang++ when it is there (the package list brings it): it compiles these translation units
    # in about 40 % of g++'s time; TOOLUSE_DEMO_CXX picks another.
    demo_cxx="${TOOLUSE_DEMO_CXX:-$(command -v clang++ || echo c++)}"
    demo_cc="${demo_cxx/clang++/clang}"; demo_cc="${demo_cc/g++/gcc}"; demo_cc="${demo_cc/%c++/cc}"
    configure "$build" Release -DCMAKE_CXX_COMPILER="$demo_cxx" -DCMAKE_C_COMPILER="$demo_cc" \
      -DTOOLUSE_BUILD_TESTS=OFF -DTOOLUSE_BUILD_BENCHMARKS=OFF
    examples=(01_fit_superquadric 02_reach_with_the_controller 03_tool_features 04_container_features 05_scrape 06_scoop 07_cut 08_pour)
    cmake --build "$build" -j"$jobs" --target tooluse_demo "${examples[@]}"
    mkdir -p "$out"
    out="$(cd "$out" && pwd)"
    status=0
    for e in "${examples[@]}"; do
      echo; echo "== examples/$e.cpp"
      (cd "$out" && "$build/examples/$e") || { echo "tooluse: $e exited with $?"; status=1; }
    done
    echo; echo "== the demo's tables"
    "$build/apps/tooluse_demo" --out "$out" || status=1
    echo; echo "tooluse: pictures and results are in $out (05_scrape/, 06_scoop/, 07_cut_*/, 08_pour/: a picture at the end of"
    echo "         every phase and goal_distance.png; fit_*.png, tool_*.png, container_*.png: fits and features)"
    exit $status ;;
  test)
    sanitize=1
    for a in "$@"; do [ "$a" = "--no-sanitize" ] && sanitize=0; done
    install_deps
    start=$(date +%s)
    # clang++ compiles this project's template-heavy translation units in 40 % of g++ 12's time
    # (a whole test build: 18 min against 47 on two cores). Users' projects keep their own
    # compiler: consumer_find_package builds one with the system's c++ (g++ on Debian).
    cxx="${TOOLUSE_TEST_CXX:-clang++}"
    cc="${cxx/clang++/clang}"; cc="${cc/g++/gcc}"
    compilers=(-DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_COMPILER="$cc")
    # The test build leaves out the benchmark binaries (they time, they do not test): build them
    # with `cmake --build build --target bench_control ...` or configure with benchmarks on.
    configure "$test_build" Release "${compilers[@]}" -DTOOLUSE_BUILD_TESTS=ON -DTOOLUSE_BUILD_BENCHMARKS=OFF
    cmake --build "$test_build" -j"$jobs"
    run_tests "$test_build" "release, $cxx"
    if [ "$sanitize" -eq 1 ]; then
      # -O2: Eigen at -O0 is tens of times slower. -g1: line tables are all a sanitizer report
      # needs, and full debug info doubles the compile and link time of these translation units.
      # The fuzz targets (tests/fuzz) build here too and fuzz every reader for 10 s each.
      fuzz=OFF
      [[ "$cxx" == *clang++* ]] && fuzz=ON
      configure "$test_build-asan" RelWithDebInfo "${compilers[@]}" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
        -DTOOLUSE_BUILD_TESTS=ON -DTOOLUSE_SANITIZE=ON -DTOOLUSE_FUZZ=$fuzz \
        -DTOOLUSE_BUILD_BENCHMARKS=OFF -DTOOLUSE_BUILD_EXAMPLES=OFF -DTOOLUSE_BUILD_APPS=OFF  # no program: CI's time is bounded
      cmake --build "$test_build-asan" -j"$jobs"
      ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
        LSAN_OPTIONS="suppressions=$root/tests/lsan.supp" run_tests "$test_build-asan" "asan+ubsan, $cxx"
    fi
    echo "tooluse: build and tests took $(( $(date +%s) - start )) s" ;;
  *)
    echo "usage: scripts/setup.sh demo|test|deps [options]" >&2; exit 2 ;;
esac
