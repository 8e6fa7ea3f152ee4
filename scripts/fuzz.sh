#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (clang++, -DCONCHRC_FUZZ=ON, build folder build-fuzz) and
# runs each for a bounded time, one after another (issue 20). Not part of CI.
#
#   scripts/fuzz.sh [seconds per target] [target ...]
#     seconds: default 60; targets: default all (text_graph yaml_graph graph_replay cell
#     scenario har_trial har_model merge bridge_config robot_commands robot_states ros_wire)
#
# Each target starts from its seeds in fuzz/corpus/<target> (read only) and keeps what it
# learns in build-fuzz/corpus/<target>, so runs add up. A finding (crash, ASan/UBSan report,
# leak, an exception not derived from std::invalid_argument, a run over 25 s, more than
# 2048 MB) is written to build-fuzz/findings/<target>-*; the log is build-fuzz/logs/<target>.log.
# Prints per target the executions, coverage (cov, ft) and corpus size; exits 1 on a finding.
#
# Needs clang 16 (Debian 12's clang-16: scripts/install-fuzz-deps.sh). Environment: CONCHRC_NICE (default 10),
# CONCHRC_FUZZ_JOBS (build parallelism, default 2), CONCHRC_FUZZ_ARGS (more libFuzzer flags).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
shift || true
all_targets=(text_graph yaml_graph graph_replay cell scenario har_trial har_model merge
  bridge_config robot_commands robot_states ros_wire)
# the bridge's targets are ROS-free (they compile their bridge/ sources themselves); the build
# still configures the bridge with ROS where roscpp is installed, as scripts/sanitize.sh does
if pkg-config --exists roscpp; then with_ros=ON; else with_ros=OFF; fi
if (($# > 0)); then targets=("$@"); else targets=("${all_targets[@]}"); fi
build_dir="$root/build-fuzz"
nice_level="${CONCHRC_NICE:-10}"
jobs="${CONCHRC_FUZZ_JOBS:-2}"
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || ((seconds < 1)); then
  echo "fuzz.sh: seconds per target must be a whole number >= 1, got '$seconds'" >&2
  exit 2
fi
for target in "${targets[@]}"; do
  if [[ ! -d "$root/fuzz/corpus/$target" ]]; then
    echo "fuzz.sh: unknown target '$target' (expected one of: ${all_targets[*]})" >&2
    exit 2
  fi
done

bash "$root/scripts/install-fuzz-deps.sh"
# the same configuration as scripts/sanitize.sh asan, which builds the test suite in this folder
# (the bridge with ROS whenever roscpp is there, as there)
cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++-16 -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCONCHRC_FUZZ=ON \
  -DCONCHRC_BUILD_BENCHMARKS=OFF "-DCONCHRC_WITH_ROS=$with_ros" -DCONCHRC_PRECOMPILED_HEADERS=OFF \
  >/dev/null
nice -n "$nice_level" cmake --build "$build_dir" --parallel "$jobs" \
  --target "${targets[@]/#/fuzz_}"

mkdir -p "$build_dir/logs" "$build_dir/findings"
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
found=0
printf '%-11s %10s %8s %8s %8s %9s  %s\n' target execs exec/s cov ft corpus result
for target in "${targets[@]}"; do
  corpus="$build_dir/corpus/$target"
  log="$build_dir/logs/$target.log"
  mkdir -p "$corpus"
  status=0
  # shellcheck disable=SC2086  # CONCHRC_FUZZ_ARGS is a list of flags
  nice -n "$nice_level" "$build_dir/fuzz/fuzz_$target" -max_total_time="$seconds" \
    -rss_limit_mb=2048 -timeout=25 -print_final_stats=1 \
    -artifact_prefix="$build_dir/findings/$target-" ${CONCHRC_FUZZ_ARGS:-} \
    "$corpus" "$root/fuzz/corpus/$target" >"$log" 2>&1 || status=$?
  # the last status line: "#N DONE cov: C ft: F corp: K/SIZE lim: L exec/s: E rss: R"
  line="$(grep -E '^#[0-9]+' "$log" | tail -n 1 || true)"
  execs="$(sed -nE 's/^#([0-9]+).*/\1/p' <<<"$line")"
  cov="$(sed -nE 's/.* cov: ([0-9]+).*/\1/p' <<<"$line")"
  ft="$(sed -nE 's/.* ft: ([0-9]+).*/\1/p' <<<"$line")"
  corp="$(sed -nE 's/.* corp: ([0-9]+\/[0-9]+[a-zA-Z]*).*/\1/p' <<<"$line")"
  rate="$(sed -nE 's/.* exec\/s: ([0-9]+).*/\1/p' <<<"$line")"
  result=ok
  if ((status != 0)); then
    result="FINDING (exit $status): $(grep -m1 -E 'ERROR: |SUMMARY: |terminate called|deadly signal' "$log" || echo "see $log")"
    found=1
  fi
  printf '%-11s %10s %8s %8s %8s %9s  %s\n' "$target" "${execs:-?}" "${rate:-?}" "${cov:-?}" \
    "${ft:-?}" "${corp:-?}" "$result"
done
exit "$found"
