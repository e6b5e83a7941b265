#!/usr/bin/env bash
# Apprentice's one entry point on a fresh Debian 12 machine:
#   ./build.sh run    install packages, build (Release), run the workbench (or the headless demo)
#   ./build.sh test   install packages, build, run every test through ctest, then every test
#                     again under AddressSanitizer + UndefinedBehaviorSanitizer, the workbench's
#                     headless EGL tests included (APPRENTICE_ASAN_GUI=OFF: the non-GUI ones
#                     only), and the learner-thread tests under ThreadSanitizer
#   ./build.sh bench  install packages, build, run the benchmarks (see README "Speed")
#   ./build.sh fuzz [SECONDS]  build the libFuzzer harnesses (fuzz/, clang-14, ASan + UBSan) into
#                     build-fuzz/ and run each for SECONDS (default 60) from its corpus
#                     (docs/robustness.md); `test` runs each for 5 s (FUZZ_CI_SECONDS)
# Each step is skipped when it has nothing to do, so a second run is fast.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  build-essential cmake ninja-build pkg-config ccache
  libeigen3-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev
  libimgui-dev libstb-dev libglfw3-dev libegl-dev libopengl-dev libgl-dev libgl1-mesa-dri libegl-mesa0
  libbox2d-dev libompl-dev libpng-dev libtorch-dev libnanoflann-dev libosmium2-dev libexpat1-dev
  xvfb xauth fonts-dejavu-core
  clang-14 libfuzzer-14-dev libclang-rt-14-dev
)

# every line carries the seconds since the start, so a CI log shows where its time went
say() { printf '[build.sh %5ss] %s\n' "$SECONDS" "$*" >&2; }

install_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    [ "$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null)" = installed ] || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  say "installing ${#missing[@]} Debian packages: ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# ccache keeps compiled objects between builds and between clones: paths under this checkout are
# hashed relative to it (CCACHE_BASEDIR), so a fresh clone of the same sources compiles in minutes
export CCACHE_BASEDIR="$PWD"
# and caches the units compiled with the precompiled headers too (cmake/precompiled_headers.cmake)
export CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
launcher() { command -v ccache >/dev/null 2>&1 && echo -DCMAKE_CXX_COMPILER_LAUNCHER=ccache || true; }

# configure (once) and build a folder: build_dir NAME cmake-args...
build_dir() {
  local dir=$1
  shift
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    say "configuring $dir"
    cmake -S . -B "$dir" -G Ninja $(launcher) "$@" >/dev/null
  fi
  say "building $dir"
  cmake --build "$dir" -- -j"$(nproc)"
}

main_build() { build_dir build -DCMAKE_BUILD_TYPE=Release; }
# Sanitizer builds: -O1 with line tables only. The usual choice for ASan/TSan (full stack traces with
# file:line), and it halves their compile time against -O2 -g (Eigen's templates dominate it).
SANITIZER_FLAGS=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG")

# the fuzz harnesses (fuzz/CMakeLists.txt, its own project) with clang-14, then each run for $1
# seconds over a copy of its seed corpus fuzz/corpus/NAME (new inputs stay in build-fuzz/corpus,
# the seeds in git stay as they are); a crash stops with the input in build-fuzz/crash-NAME-*
run_fuzzers() {
  local seconds=$1
  if [ ! -f build-fuzz/CMakeCache.txt ]; then
    say "configuring build-fuzz (clang-14, libFuzzer, ASan + UBSan)"
    CXX=clang++-14 cmake -S fuzz -B build-fuzz -G Ninja >/dev/null
  fi
  say "building the fuzz harnesses"
  cmake --build build-fuzz --target fuzzers -- -j"$(nproc)"
  local failed=0
  for dir in fuzz/corpus/*/; do
    local name
    name=$(basename "$dir")
    mkdir -p "build-fuzz/corpus/$name"
    say "fuzzing $name for ${seconds}s"
    if ! ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
      "build-fuzz/fuzz_$name" -max_total_time="$seconds" -rss_limit_mb=2048 -max_len=1048576 -timeout=30 \
      -print_final_stats=1 -artifact_prefix="build-fuzz/crash-$name-" "build-fuzz/corpus/$name" "$dir" \
      >"build-fuzz/$name.log" 2>&1; then
      say "fuzz_$name FAILED: build-fuzz/$name.log"
      tail -n 30 "build-fuzz/$name.log" >&2
      failed=1
    else
      grep -E '^stat::number_of_executed_units' "build-fuzz/$name.log" | sed "s/^/[build.sh]   $name /" >&2 || true
    fi
  done
  return $failed
}

cmd=${1:-}
case "$cmd" in
  run)
    install_packages
    main_build
    shift
    if ! build/apprentice --has-gui >/dev/null 2>&1; then
      say "this build has no workbench (APPRENTICE_GUI=OFF); batch commands only: build/apprentice --help"
      exit 1
    fi
    if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
      exec build/apprentice "$@"
    fi
    say "no display: running the headless default script (assets/scripts/default.txt) through EGL"
    build/apprentice --headless --script assets/scripts/default.txt --out out/demo "$@"
    say "screenshots: $(pwd)/out/demo/*.png"
    say "report:      $(pwd)/out/demo/report.json"
    ;;
  test)
    install_packages
    main_build
    say "running the test suite"
    ctest --test-dir build --output-on-failure -j"$(nproc)"
    # The sanitizer tree builds the workbench too, so its headless tests (EGL, llvmpipe), the
    # goldens, the soak and the corpus replay run under the sanitizers (docs/architecture.md, CI);
    # APPRENTICE_ASAN_GUI=OFF leaves them out. `rm -rf build-asan` when switching, as build_dir
    # only configures a new folder.
    build_dir build-asan "${SANITIZER_FLAGS[@]}" -DAPPRENTICE_SANITIZE=ON \
      -DAPPRENTICE_GUI="${APPRENTICE_ASAN_GUI:-ON}" -DAPPRENTICE_BENCHMARKS=OFF
    say "running the tests under AddressSanitizer + UndefinedBehaviorSanitizer (the workbench's too: APPRENTICE_ASAN_GUI=${APPRENTICE_ASAN_GUI:-ON})"
    # left out there: the learning-outcome tests that take longest under ASan (118 s and 35 s on 2
    # cores; the parking styles' MMP runs 4 min in Release). What they check (what a learner learns) the Release run above checks; the code
    # they run, the conformance suite runs under ASan on every task with every learner.
    # lsan.supp: the leaks of the GL loader, Mesa's EGL and llvmpipe (never Apprentice's own)
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
      LSAN_OPTIONS="suppressions=$PWD/lsan.supp:print_suppressions=0" \
      ctest --test-dir build-asan --output-on-failure -j"$(nproc)" \
      -E '^(HighwayLearning\.LearnedDriversReproduceTheirStyle|ParkingLearning\.ReverseStyleReversesWhereNiceDoesNot|ParkingStyles\.MmpLearnsEachStyleTheInitialWeightsDoNotShow|Imitation\.SpaceHandsTheCarToThePersonAndBack)$'
    # this one, under ctest, made LeakSanitizer's tracer fault at exit on a bogus dynamic-TLS range
    # of the main thread ("DTLS 10 at 0x1dcc-0x1800002ece", "Tracer caught signal 11"): it runs
    # without ASan's __tls_get_addr interception, so the leak check does not walk dynamic TLS.
    # That can only add leak reports, never hide one. Most likely the sanitizer runtime's own
    # __tls_get_addr bug up to GCC 13 / LLVM 16 (docs/robustness.md, "Still open")
    ASAN_OPTIONS=detect_leaks=1:intercept_tls_get_addr=0:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
      LSAN_OPTIONS="suppressions=$PWD/lsan.supp:print_suppressions=0" \
      ctest --test-dir build-asan --output-on-failure -R '^Imitation\.SpaceHandsTheCarToThePersonAndBack$'
    if [ ! -f build-tsan/CMakeCache.txt ]; then
      cmake -S . -B build-tsan -G Ninja $(launcher) "${SANITIZER_FLAGS[@]}" -DAPPRENTICE_TSAN=ON \
        -DAPPRENTICE_GUI=OFF -DAPPRENTICE_BENCHMARKS=OFF -DAPPRENTICE_PCH=OFF >/dev/null
    fi
    say "building and running the learner-thread and fleet-worker tests under ThreadSanitizer"
    cmake --build build-tsan --target runner_tests imitation_learner_tests -- -j"$(nproc)"
    TSAN_OPTIONS=halt_on_error=1 build-tsan/tests/runner_tests
    # the fleet's worker thread (its snapshots, WaitIdle); the rest of that binary is single-threaded
    TSAN_OPTIONS=halt_on_error=1 build-tsan/tests/imitation_learner_tests --gtest_filter='FleetWorker.*'
    say "running every fuzz harness over its corpus for ${FUZZ_CI_SECONDS:-5}s"
    run_fuzzers "${FUZZ_CI_SECONDS:-5}"
    say "every test passed"
    ;;
  fuzz)
    install_packages
    run_fuzzers "${2:-60}"
    ;;
  bench)
    # UMFPACK, only measured against the engine's own sparse solves (bench/solvers_bench.cpp)
    PACKAGES+=(libsuitesparse-dev)
    install_packages
    # a tree configured before the package was there looks for it again
    [ -f build/CMakeCache.txt ] && cmake -S . -B build >/dev/null
    main_build
    shift
    exec bench/run.sh "$@"
    ;;
  *)
    sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
    ;;
esac
