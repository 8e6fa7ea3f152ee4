#!/usr/bin/env bash
# Kept for the commands recorded in docs/reliability.md: the `video` part of
# scripts/sanitize-tsan-parts.sh (FrameSink's encoder thread and the H.264 encoder under TSan).
#
#   scripts/sanitize-tsan-video.sh [gtest arguments...]
exec bash "$(dirname "${BASH_SOURCE[0]}")/sanitize-tsan-parts.sh" video "$@"
