#!/usr/bin/env bash
# ThreadSanitizer on the parts of the project that start threads, handle signals or fork (issue
# 20), in minutes rather than the hours of a whole-suite TSan build on 2 cores
# (`scripts/sanitize.sh tsan`): the sources of one part and their tests are compiled with
# -fsanitize=thread (g++) and linked to the uninstrumented Release libraries of build/ (built
# first if missing). Races inside those libraries are not seen; every access of the part's own
# code is. Suppressions: scripts/sanitize-tsan.supp.
#
#   scripts/sanitize-tsan-parts.sh PART [gtest arguments...]
#     video:   FrameSink's encoder thread (the project's own worker) and the H.264 encoder it
#              drives: tsan_video_tests (tests/app/frame_sink_test.cc, h264_encoder_test.cc).
#     signals: the stop handlers (app/signals.cc), batches' forked children (app/batch.cc), the
#              run folders they write and merge (app/report), outputs written from forked
#              writers (perception/output_file.cc): tsan_signal_tests (tests/app/
#              reliability_test.cc, batch_test.cc, output_file_test.cc) with the signal and batch
#              children (signal_child.cc, batch_child.cc) instrumented too. The tests that run
#              `conchrc` itself (Conchrc*) are left out by default: they would run an
#              uninstrumented one (gtest arguments replace that filter).
#     egl:     the EGL context (twin/egl_context.cc: one context per thread, handed between
#              threads) and the offscreen renderer on it (twin/offscreen_renderer.cc), with their
#              tests that make and use contexts on other threads: tsan_egl_tests
#              (tests/twin/egl_context_test.cc, offscreen_renderer_test.cc). Mesa's llvmpipe
#              (its own render threads) stays uninstrumented.
#
# Environment: CONCHRC_NICE (nice level, default 10). Build folder: build-tsan-<part>.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=scripts/sanitizer-reports.sh
source "$root/scripts/sanitizer-reports.sh"
part="${1:-}"
shift || true
release="$root/build"
out="$root/build-tsan-$part"
nice_level="${CONCHRC_NICE:-10}"

libraries=()   # Release libraries of build/ (targets), in link order
packages=()    # pkg-config packages
link=()        # more link flags
defines=()
children=()    # name=source: instrumented child executables the tests run
extra_targets=()  # more targets of build/ the part needs
case "$part" in
  video)
    # the MP4 encoders stay in build/'s module (app/video/codec_module.h), opened uninstrumented
    sources=(app/video/frame_sink.cc app/video/h264_encoder.cc app/video/video_options.cc
             app/video/codec_module.cc app/report/event_log.cc)
    tests=(tests/app/frame_sink_test.cc tests/app/h264_encoder_test.cc)
    libraries=(twin/conchrc_twin control/conchrc_control perception/conchrc_perception)
    extra_targets=(conchrc_codecs)
    packages=(opencv4 libavformat libavcodec libavutil)
    link=(-lmujoco -ldl)
    defines=(-DCONCHRC_CODEC_MODULE="\"$release/app/libconchrc_codecs.so\"")
    ;;
  signals)
    sources=(app/signals.cc app/batch.cc app/merge_command.cc perception/output_file.cc)
    for source in "$root"/app/report/*.cc; do sources+=("app/report/$(basename "$source")"); done
    tests=(tests/app/reliability_test.cc tests/app/batch_test.cc tests/app/output_file_test.cc)
    children=(signal_child=tests/app/signal_child.cc batch_child=tests/app/batch_child.cc)
    libraries=(perception/conchrc_perception)
    link=(-lmujoco)
    defines=(-DCONCHRC_SIGNAL_CHILD="\"$out/tsan_signal_child\""
             -DCONCHRC_BATCH_CHILD="\"$out/tsan_batch_child\""
             -DCONCHRC_EXECUTABLE="\"$release/app/conchrc\"")
    if (($# == 0)); then set -- --gtest_filter='-Conchrc*'; fi
    ;;
  egl)
    sources=(twin/egl_context.cc twin/offscreen_renderer.cc)
    tests=(tests/twin/egl_context_test.cc tests/twin/offscreen_renderer_test.cc)
    libraries=(twin/conchrc_twin control/conchrc_control perception/conchrc_perception)
    packages=(opencv4 egl libpng yaml-cpp urdfdom)
    link=(-lmujoco)
    ;;
  *)
    echo "sanitize-tsan-parts.sh: unknown part '$part' (expected video, signals or egl)" >&2
    exit 2
    ;;
esac
mkdir -p "$out"

if [[ ! -f "$release/build.ninja" ]]; then
  cmake -S "$root" -B "$release" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
fi
release_targets=("${libraries[@]##*/}" "${extra_targets[@]}")
nice -n "$nice_level" cmake --build "$release" --parallel 2 --target "${release_targets[@]}"

pkg_cflags=()
pkg_libs=()
if ((${#packages[@]} > 0)); then
  read -r -a pkg_cflags <<<"$(pkg-config --cflags "${packages[@]}")"
  read -r -a pkg_libs <<<"$(pkg-config --libs "${packages[@]}")"
fi
flags=(-std=c++20 -O1 -g -fsanitize=thread -fno-omit-frame-pointer -I"$root" -I"$root/tests/include"
       "${pkg_cflags[@]}" -DCONCHRC_MODELS_DIR="\"$root/models\""
       -DCONCHRC_TEST_DATA_DIR="\"$root/tests/data\"" -DCONCHRC_VERSION="\"tsan\"" "${defines[@]}")
launcher=()
command -v ccache >/dev/null && launcher=(ccache)
compile() {  # source -> object path on stdout
  local object
  object="$out/$(echo "${1%.cc}" | tr '/' '_').o"
  nice -n "$nice_level" "${launcher[@]}" g++ "${flags[@]}" -c "$root/$1" -o "$object"
  echo "$object"
}
objects=()
for source in "${sources[@]}"; do objects+=("$(compile "$source")"); done
test_objects=()
for source in "${tests[@]}"; do test_objects+=("$(compile "$source")"); done
archives=()
for library in "${libraries[@]}"; do archives+=("$release/$(dirname "$library")/lib${library##*/}.a"); done
libs=("${archives[@]}" "${pkg_libs[@]}" "${link[@]}" -lpthread)
for child in "${children[@]}"; do
  nice -n "$nice_level" g++ -fsanitize=thread "$(compile "${child#*=}")" "${objects[@]}" \
    -o "$out/tsan_${child%%=*}" "${libs[@]}"
done
nice -n "$nice_level" g++ -fsanitize=thread "${test_objects[@]}" "${objects[@]}" \
  -o "$out/tsan_${part}_tests" -lgtest_main -lgtest "${libs[@]}"

# Reports go to files (log_path), so that a child's report is seen whatever its test expects of
# its exit code; the script fails if any is there.
reports="$out/reports"
sanitizer_reports_reset "$reports"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$root/scripts/sanitize-tsan.supp:log_path=$reports/tsan${TSAN_OPTIONS:+:$TSAN_OPTIONS}"
status=0
nice -n "$nice_level" "$out/tsan_${part}_tests" "$@" || status=$?
exit "$(sanitizer_reports_status "$reports" sanitize-tsan-parts.sh "$status")"
