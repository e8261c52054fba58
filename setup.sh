#!/usr/bin/env bash
# One-command set-up for a fresh Debian 12 machine: installs the Debian packages lhdopt needs
# (only those missing), configures and builds, then runs the main job or the tests.
#
#   ./setup.sh run              build, then run the main job on the bundled default study and
#                               write its report (out/default/report.html)
#   ./setup.sh test             build, then run the whole test suite (ctest)
#   ./setup.sh test --sanitize  the same in an ASan+UBSan build (build-asan/)
#   ./setup.sh build            only install and build
#   ./setup.sh fuzz [SECONDS]   build the libFuzzer harnesses with clang (build-fuzz/) and run
#                               each for SECONDS (default 60); fails on a crash, leak, undefined
#                               behaviour or timeout, saving the input (tests/fuzz/run.sh)
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(build-essential cmake pkg-config libnlopt-dev liblapacke-dev libopenblas-dev
          libsundials-dev libfyaml-dev libcmocka-dev python3 libplplot-dev plplot-driver-cairo
          libopenmpi-dev openmpi-bin)
# fuzz: clang with its libFuzzer and sanitizer runtimes, and LLVM's OpenMP (clang cannot use
# gcc's libgomp headers)
FUZZ_PACKAGES=(clang libclang-rt-14-dev libomp-dev)

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  echo "setup: installing ${missing[*]}" >&2
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y "${missing[@]}"
}

mode=${1:-run}
if [ "$mode" = fuzz ]; then
  seconds=${2:-60}
  if ! [[ $seconds =~ ^[1-9][0-9]*$ ]]; then
    echo "usage: ./setup.sh fuzz [SECONDS]" >&2
    exit 2
  fi
  PACKAGES+=("${FUZZ_PACKAGES[@]}")
  install_missing
  CC=clang cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLHD_FUZZ=ON \
    -DBUILD_TESTING=OFF >/dev/null
  cmake --build build-fuzz -j "$(nproc)" --target fuzz_vehicle fuzz_study fuzz_accel_csv
  exec tests/fuzz/run.sh build-fuzz "$seconds"
fi
sanitize=0
[ "${2:-}" = "--sanitize" ] && sanitize=1
build_dir=build
cmake_args=(-DCMAKE_BUILD_TYPE=Release)
if [ $sanitize = 1 ]; then
  build_dir=build-asan
  cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DLHD_SANITIZE=ON)
fi

install_missing
cmake -S . -B "$build_dir" "${cmake_args[@]}" >/dev/null
if [ $sanitize = 1 ]; then
  # fontconfig (under PLplot's cairo drivers) keeps its font caches until the process ends:
  # not lhdopt's leaks
  printf 'leak:libfontconfig.so\n' > "$build_dir/lsan.supp"
  export LSAN_OPTIONS="suppressions=$PWD/$build_dir/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
fi
cmake --build "$build_dir" -j "$(nproc)"

case "$mode" in
  build) ;;
  run)
    # The main job: optimize the default study (seat and cab mounts of the R1700G-class loader),
    # ending with its report, out/default/report.html.
    "$build_dir/lhdopt" optimize studies/default.yaml --out out/default --report
    echo "report: out/default/report.html"
    ;;
  test)
    (cd "$build_dir" && ctest --output-on-failure -j "$(nproc)")
    ;;
  *)
    echo "usage: ./setup.sh run|test|build [--sanitize] | fuzz [SECONDS]" >&2
    exit 2
    ;;
esac
