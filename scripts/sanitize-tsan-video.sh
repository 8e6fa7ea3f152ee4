#!/usr/bin/env bash
# ThreadSanitizer on the project's own worker thread, FrameSink's encoder thread, and the H.264
# encoder it drives (issue 20), in minutes rather than the hour of a whole-suite TSan build
# (`scripts/sanitize.sh tsan`): frame_sink, h264_encoder, video_options, report's event_log and
# their tests (tests/app/frame_sink_test.cc, h264_encoder_test.cc) are compiled with
# -fsanitize=thread (g++) and linked to the uninstrumented Release libraries of build/ (twin,
# control, perception: built first if missing). Races inside those libraries are not seen; every
# access of the sink's queue, worker and encoder is. Suppressions: scripts/sanitize-tsan.supp.
#
#   scripts/sanitize-tsan-video.sh [gtest arguments...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
release="$root/build"
out="$root/build-tsan-video"
nice_level="${CONCHRC_NICE:-10}"
mkdir -p "$out"

if [[ ! -f "$release/build.ninja" ]]; then
  cmake -S "$root" -B "$release" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
fi
nice -n "$nice_level" cmake --build "$release" --parallel 2 \
  --target conchrc_twin conchrc_control conchrc_perception

packages=(opencv4 libavformat libavcodec libavutil)
read -r -a pkg_cflags <<<"$(pkg-config --cflags "${packages[@]}")"
read -r -a pkg_libs <<<"$(pkg-config --libs "${packages[@]}")"
flags=(-std=c++20 -O1 -g -fsanitize=thread -fno-omit-frame-pointer -I"$root" -I"$root/tests/include"
       "${pkg_cflags[@]}" -DCONCHRC_MODELS_DIR="\"$root/models\""
       -DCONCHRC_TEST_DATA_DIR="\"$root/tests/data\"")
sources=(app/video/frame_sink.cc app/video/h264_encoder.cc app/video/video_options.cc
         app/report/event_log.cc tests/app/frame_sink_test.cc tests/app/h264_encoder_test.cc)
launcher=()
command -v ccache >/dev/null && launcher=(ccache)
objects=()
for source in "${sources[@]}"; do
  object="$out/$(basename "${source%.cc}").o"
  nice -n "$nice_level" "${launcher[@]}" g++ "${flags[@]}" -c "$root/$source" -o "$object"
  objects+=("$object")
done
nice -n "$nice_level" g++ -fsanitize=thread "${objects[@]}" -o "$out/tsan_video_tests" \
  "$release/twin/libconchrc_twin.a" "$release/control/libconchrc_control.a" \
  "$release/perception/libconchrc_perception.a" -lgtest_main -lgtest "${pkg_libs[@]}" -lmujoco \
  -lpthread

export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$root/scripts/sanitize-tsan.supp${TSAN_OPTIONS:+:$TSAN_OPTIONS}"
nice -n "$nice_level" "$out/tsan_video_tests" "$@"
