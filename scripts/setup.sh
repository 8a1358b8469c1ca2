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
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

build() {
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

case "${1:-}" in
  deps) deps ;;
  build) deps; build ;;
  demo)
    # The main job: a formation scenario over DDS, one process per robot, on this machine.
    deps; build
    scripts/netns-run "$BUILD_DIR/services/echelon" run scenarios/circle-column.yaml \
      --out results/circle-column
    tools/plot_run.py results/circle-column
    echo "results and plots in results/circle-column"
    ;;
  test)
    deps; build
    # The transport model's teardown (datagrams still held when the participants go) under
    # AddressSanitizer: the echelon executable alone, built a second time with it. Before the
    # suite, so that ctest's summary closes the output.
    cmake -S . -B "$BUILD_DIR-asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS="-fsanitize=address -fno-omit-frame-pointer" \
      -DECHELON_BUILD_TESTS=OFF -DECHELON_BUILD_BENCH=OFF >/dev/null
    cmake --build "$BUILD_DIR-asan" -j "$JOBS" --target echelon
    # Fast DDS 2.9.1 itself trips the new/delete size check (docs: FASTDDS notes); leaks are
    # not what this looks for.
    ASAN_OPTIONS=new_delete_type_mismatch=0:detect_leaks=0 \
      tests/integration/transport.sh "$BUILD_DIR-asan/services/echelon" "$PWD" \
      "$BUILD_DIR-asan/transport-under-asan" 48
    scripts/netns-run ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS"
    ;;
  *) echo "usage: $0 demo|test|deps|build" >&2; exit 2 ;;
esac
