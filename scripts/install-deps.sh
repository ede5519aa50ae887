#!/usr/bin/env bash
# Installs every Debian package that the build, the tests and the demo need.
# Idempotent, and quick when everything is there: apt runs only for what is missing.
set -euo pipefail

packages=(
  # build
  cmake g++ make pkg-config clang libclang-rt-14-dev
  lv2-dev liblilv-dev libsndfile1-dev libfftw3-dev liblo-dev libjack-jackd2-dev
  libglm-dev libglfw3-dev libegl-dev libgl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri libepoxy-dev libasound2-dev
  nlohmann-json3-dev libtomlplusplus-dev libcli11-dev libtinygltf-dev libstb-dev catch2
  # tests and the example
  lilv-utils sordi serdi jalv jackd2 liblo-tools xvfb ffmpeg ardour
  fluidsynth fluid-soundfont-gm timgm6mb-soundfont openttd-openmsx
  python3 python3-mido python3-numpy python3-soundfile python3-mir-eval
)

installed="$(dpkg-query -W -f='${Package} ${Status}\n' 2>/dev/null | awk '$4 == "installed" {print $1}')"
missing=()
for p in "${packages[@]}"; do
  grep -qxF "$p" <<<"$installed" || missing+=("$p")
done
# Node.js runs the Khronos glTF validator in the tests; any node on PATH will do.
command -v node >/dev/null && command -v npm >/dev/null || missing+=(nodejs npm)

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The Khronos glTF validator, from the npm registry, into the repository's node_modules/.
root="$(cd "$(dirname "$0")/.." && pwd)"
if [ ! -f "$root/node_modules/gltf-validator/package.json" ]; then
  echo "install-deps: installing gltf-validator (npm)" >&2
  npm install --no-save --no-audit --no-fund --silent --prefix "$root" gltf-validator >/dev/null
fi
