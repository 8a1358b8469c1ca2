#!/usr/bin/env bash
# The README's commands. Run as root on Debian 12 from the repository root:
#   scripts/setup.sh demo   install what is missing, build, run the main job (results/)
#   scripts/setup.sh test   install what is missing, build, run every test
#   scripts/setup.sh deps | build   the first steps alone
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${ECHELON_BUILD_DIR:-build}
JOBS=${ECHELON_JOBS:-$(nproc)}

deps() {
  local missing=()
  while read -r pkg; do
    [[ -z "$pkg" || "$pkg" == \#* ]] && continue
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" ||
      missing+=("$pkg")
  done < scripts/packages.txt
  install_packages "${missing[@]}"
}

install_packages() {
  [ $# -eq 0 ] && return 0
  echo "installing $*"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "$@" >/dev/null
}

# What the tests drive from node: the independent MCAP reader (tests/mcap: Foxglove's packages)
# and the monitor's page in Debian's headless Chromium (tests/monitor: puppeteer-core), from npm,
# pinned by their package-lock.json. Debian's nodejs and npm unless a node with npm is there.
test_deps() {
  local need=()
  command -v node > /dev/null && command -v npm > /dev/null || need+=(nodejs npm)
  command -v chromium > /dev/null || need+=(chromium)
  # The ROS 2 bridge's test reads it with Cyclone DDS (tests/ros2); the container tests start
  # Debian's Docker engine and drive it with docker-compose, from an image debootstrap makes.
  # The format check (tests/structure/check_format.sh) runs clang-format.
  for pkg in cyclonedds-dev cyclonedds-tools docker.io docker-compose debootstrap clang-format; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || need+=("$pkg")
  done
  install_packages "${need[@]}"
  for dir in tests/mcap tests/monitor; do
    npm ci --prefix "$dir" --no-audit --no-fund --loglevel error
  done
}

build() {
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DECHELON_WERROR=ON >/dev/null
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

case "${1:-}" in
  deps) deps ;;
  build) deps; build ;;
  demo)
    # The main job: a formation scenario over DDS, one process per robot, on this machine. The
    # paper's controllers with the approach from the random starts planned (the paper's own
    # pursuit, scenarios/circle-column.yaml, lets outlines touch in about a third of the seeds:
    # docs/results.md).
    deps; build
    scripts/netns-run "$BUILD_DIR/services/echelon" run scenarios/circle-column-planned.yaml \
      --out results/circle-column-planned
    tools/plot_run.py results/circle-column-planned
    echo "results and plots in results/circle-column-planned"
    ;;
  test)
    deps; test_deps; build
    # The container image of this build (docs/deployment.md; its base is kept between runs).
    deploy/image/build.sh "$BUILD_DIR/services/echelon" "$BUILD_DIR/image"
    # The sanitizer build (docs/testing.md): clang with AddressSanitizer, UndefinedBehavior-
    # Sanitizer and libFuzzer's coverage, the fuzz targets linked with libFuzzer. Fast DDS
    # 2.9.1 itself trips the new/delete size check (docs/testing.md); leaks are not what this
    # looks for.
    CC=clang CXX=clang++ cmake -S . -B "$BUILD_DIR-san" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
      -DECHELON_FUZZ=ON -DECHELON_BUILD_BENCH=OFF >/dev/null
    cmake --build "$BUILD_DIR-san" -j "$JOBS"
    export ASAN_OPTIONS=new_delete_type_mismatch=0:detect_leaks=0
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    # The transport model's teardown (datagrams still held when the participants go).
    tests/integration/transport.sh "$BUILD_DIR-san/services/echelon" "$PWD" \
      "$BUILD_DIR-san/transport-under-asan" 48
    # Each fuzz target for a bounded time from the committed seeds.
    ECHELON_FUZZ_SEED=${ECHELON_FUZZ_SEED:-1} \
      scripts/fuzz.sh "$BUILD_DIR-san" "${ECHELON_FUZZ_SECONDS:-30}" "$BUILD_DIR-san/fuzz"
    # The suite under the sanitizers, one test at a time (two sanitized fleets at once starved
    # each other past the lockstep agents' 2.5 s wait for a peer's first pose: a robot taken
    # for gone, and a run no longer the in-process one), then the Release suite (its summary
    # closes the output).
    scripts/netns-run ctest --test-dir "$BUILD_DIR-san" --output-on-failure -j 1 \
      -LE "${ECHELON_SAN_EXCLUDE:-wall_clock|report|containers|statistics}"
    unset ASAN_OPTIONS UBSAN_OPTIONS
    scripts/netns-run ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS"
    ;;
  *) echo "usage: $0 demo|test|deps|build" >&2; exit 2 ;;
esac
