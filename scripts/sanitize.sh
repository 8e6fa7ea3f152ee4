#!/usr/bin/env bash
# Builds the whole test suite with sanitizers and runs ctest under them (issue 20, "prove it
# stays fixed"). Not part of CI: on 2 cores the instrumented build and run take far longer than
# CI's 20 minutes. Results are recorded in docs/reliability.md.
#
#   scripts/sanitize.sh [asan|tsan] [ctest arguments...]
#     asan (default): AddressSanitizer + UndefinedBehaviorSanitizer (clang 16, every UB check
#           fatal), in build-fuzz: the libFuzzer build of scripts/fuzz.sh is already an ASan +
#           UBSan build of every library, so the suite is built beside the fuzz targets and the
#           libraries compile once for both.
#     tsan: ThreadSanitizer (g++), build folder build-tsan; by default only the tests that use
#           threads or child processes (ctest arguments replace that selection).
#
# Every report, of a test binary or of a child it starts (conchrc, app_batch_child, serve-ros),
# is written to <build folder>/sanitizer-reports/<kind>.<pid> (the sanitizers' log_path): a
# child's report ends only the child, with an exit code that a test expecting a failure might
# accept, so the script fails if any report is there after the tests, and prints it.
#
# Environment: CONCHRC_SANITIZE_JOBS (build and ctest parallelism, default 2), CONCHRC_NICE (nice
# level, default 10), CONCHRC_SANITIZE_TARGETS (build only these targets, e.g. "conchrc
# video_tests", and run only the tests of the test binaries among them).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=scripts/sanitizer-reports.sh
source "$root/scripts/sanitizer-reports.sh"
kind="${1:-asan}"
shift || true
jobs="${CONCHRC_SANITIZE_JOBS:-2}"
nice_level="${CONCHRC_NICE:-10}"
test_env=()
# The bridge (and its tests, which start a rosmaster of their own) whenever Debian's roscpp is
# there; scripts/fuzz.sh decides the same for the same folder, so neither reconfigures the other.
if pkg-config --exists roscpp; then with_ros=ON; else with_ros=OFF; fi

case "$kind" in
  asan) build_dir="$root/build-fuzz" ;;
  tsan) build_dir="$root/build-tsan" ;;
esac
reports="${build_dir:-}/sanitizer-reports"

case "$kind" in
  asan)
    bash "$root/scripts/install-fuzz-deps.sh"
    # the same configuration as scripts/fuzz.sh (one folder, one set of flags)
    configure=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-16
               -DCONCHRC_FUZZ=ON -DCONCHRC_BUILD_BENCHMARKS=OFF "-DCONCHRC_WITH_ROS=$with_ros")
    # halt_on_error: the first report fails the test. Leaks are detected (LeakSanitizer, on by
    # default on Linux); suppressions cover third-party code only, each justified in the file.
    export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:detect_stack_use_after_return=1:log_path=$reports/asan${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
    export LSAN_OPTIONS="suppressions=$root/scripts/sanitize-lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
    export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$reports/ubsan${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
    export ASAN_SYMBOLIZER_PATH="${ASAN_SYMBOLIZER_PATH:-/usr/bin/llvm-symbolizer}"
    # Mesa's software driver stays loaded to the end: libEGL unloads it at eglTerminate while
    # heap blocks are still reachable only from its globals, and LeakSanitizer then reports
    # them as leaks of an "<unknown module>" that no suppression can name (56-byte blocks
    # calloc'd by llvmpipe, seen in VideoWriterTest). Resident, the blocks stay reachable.
    # (For the tests only, not the compiler.)
    mesa_driver=/usr/lib/x86_64-linux-gnu/dri/swrast_dri.so
    if [[ -f "$mesa_driver" ]]; then
      test_env+=("LD_PRELOAD=$mesa_driver${LD_PRELOAD:+:$LD_PRELOAD}")
    fi
    ;;
  tsan)
    bash "$root/scripts/install-deps.sh"
    configure=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=g++
               -DCONCHRC_ENABLE_TSAN=ON -DCONCHRC_BUILD_BENCHMARKS=OFF "-DCONCHRC_WITH_ROS=$with_ros")
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$root/scripts/sanitize-tsan.supp:log_path=$reports/tsan${TSAN_OPTIONS:+:$TSAN_OPTIONS}"
    if (($# == 0)); then
      # The tests that start threads or child processes: the video encoder thread, the
      # bridge's forecast worker, batches (--jobs children), signals, the viewer's and the EGL
      # context's threads, output files written from threads, the bridge's roscpp spinners.
      set -- -R 'H264|FrameSink|ForecastWorker|Batch|Jobs|Signal|Interrupt|Reliability|ViewCommand|EglContext|OffscreenRenderer|OutputFile|Bridge|ServeRos|RosNode|RosHardware'
    fi
    ;;
  *)
    echo "sanitize.sh: unknown sanitizer '$kind' (expected asan or tsan)" >&2
    exit 2
    ;;
esac

# without precompiled headers: each source compiles from its own includes, and ccache caches
# it without the PCH settings of DEVELOPERS.md
cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_CXX_COMPILER_LAUNCHER=ccache "${configure[@]}" \
  -DCONCHRC_PRECOMPILED_HEADERS=OFF >/dev/null
targets=()
only=()
if [[ -n "${CONCHRC_SANITIZE_TARGETS:-}" ]]; then
  read -r -a names <<<"$CONCHRC_SANITIZE_TARGETS"
  targets=(--target "${names[@]}")
  # each test is labelled with its binary (tests/CMakeLists.txt): only these binaries' tests
  only=(-L "^($(IFS='|'; echo "${names[*]}"))\$")
fi
nice -n "$nice_level" cmake --build "$build_dir" --parallel "$jobs" "${targets[@]}"
sanitizer_reports_reset "$reports"
status=0
env "${test_env[@]}" nice -n "$nice_level" ctest --test-dir "$build_dir" --output-on-failure \
  --parallel "$jobs" --timeout 3600 "${only[@]}" "$@" || status=$?
exit "$(sanitizer_reports_status "$reports" sanitize.sh "$status")"
