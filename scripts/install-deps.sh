#!/usr/bin/env bash
# Installs the Debian 12 packages the project builds, tests and runs with.
# Idempotent: when every package is already installed it touches nothing and needs no network.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libmujoco-dev libmujoco-samples libqhull-dev  # mujoco's CMake config names qhull's include dir
  libeigen3-dev libopencv-dev liburdfdom-dev liburdfdom-tools
  libegl-dev libegl-mesa0 libgl1-mesa-dri libgl-dev
  libzbar-dev libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
  graphviz
  xvfb  # xvfb-run: Debian's mujoco-record uses GLFW and needs an X server (render benchmark)
  libexpat1-dev  # app_tests parse timeline.svg with expat
  libglfw3-dev  # conchrc view: the live viewer's window
  x11-apps  # xwd: the viewer test's screenshot of its window under Xvfb
  xdotool  # the viewer test's real X key and mouse events
  libavformat-dev libavcodec-dev libavutil-dev  # --video's H.264 at an x264 preset
  libpng-dev  # the twin's PNG textures without OpenCV's imgcodecs (issue 19: memory)
  # ROS 1 bridge (issue 14, CONCHRC_WITH_ROS): roscpp, the standard messages, the master, rosbag,
  # cv_bridge, and gencpp/genmsg to generate baxter_core_msgs and brics_actuator (not packaged)
  libroscpp-dev libstd-msgs-dev libsensor-msgs-dev libgeometry-msgs-dev libnav-msgs-dev
  libros-rosgraph-msgs-dev librosbag-dev python3-rosmaster python3-gencpp python3-genmsg
  python3-empy libcv-bridge-dev
  python3-rosbag  # tests/bridge read the bags --record-bag writes with ROS's own reader
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install packages" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
