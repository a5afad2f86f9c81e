#!/usr/bin/env bash
# Installs what Mien needs on Debian 12: the apt packages below and the npm package that the
# default character is converted from; with --ci also what .ci/run's robustness checks and Slurm cluster test need. A second run finds everything present and does nothing.
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PACKAGES=(
  cmake g++ make pkg-config ca-certificates
  libembree-dev libosd-dev libopenimageio-dev openimageio-tools libopencolorio-dev
  libopenexr-dev libimath-dev libtinygltf-dev nlohmann-json3-dev libespeak-ng-dev espeak-ng-data
  libcgal-dev libtbb-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
  golang-github-mozillazg-go-pinyin-dev zlib1g-dev
  python3-jieba rime-data-terra-pinyin rime-data-luna-pinyin libopencc-dev
  libfreetype-dev fonts-wqy-microhei ffmpeg
)
# .ci/run's robustness checks (`install-deps.sh --ci`): clang with its sanitizer and libFuzzer
# runtimes for the ASan+UBSan build and the fuzz targets.
CI_PACKAGES=(clang libclang-rt-14-dev)
# The farm test (tests/farm) starts a single-node Slurm cluster; without these it skips.
CI_PACKAGES+=(slurm-wlm munge)
if [ "${1:-}" = "--ci" ]; then APT_PACKAGES+=("${CI_PACKAGES[@]}"); fi
# Pinned so that the default character, and so every reference image, stays the same.
FACE_MESH_PACKAGE="@mediapipe/face_mesh"
FACE_MESH_VERSION="$(cat cmake/face_mesh.version)"
NPM_PREFIX=".deps/npm"

missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
command -v npm >/dev/null 2>&1 || missing+=(npm)

as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  as_root apt-get update -qq
  DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The mainland phrase readings of the word lexicon (anim/text, docs/text.md), pinned so that the
# polyphone weights trained against them stay valid.
PINYIN_DATA_PACKAGE="@pinyin-pro/data"
PINYIN_DATA_VERSION="1.3.1"
npm_version() {  # the installed version of npm package $1, or nothing
  [ -f "$NPM_PREFIX/node_modules/$1/package.json" ] &&
    sed -n 's/.*"version": *"\([^"]*\)".*/\1/p' "$NPM_PREFIX/node_modules/$1/package.json"
  true
}
# Both in one npm install: a --no-save install of one package prunes the other.
if [ "$(npm_version "$FACE_MESH_PACKAGE")" != "$FACE_MESH_VERSION" ] ||
   [ "$(npm_version "$PINYIN_DATA_PACKAGE")" != "$PINYIN_DATA_VERSION" ]; then
  echo "install-deps: installing $FACE_MESH_PACKAGE@$FACE_MESH_VERSION and $PINYIN_DATA_PACKAGE@$PINYIN_DATA_VERSION from npm" >&2
  mkdir -p "$NPM_PREFIX"
  if ! npm install --loglevel=error --no-audit --no-fund --no-save --prefix "$NPM_PREFIX" \
    "$FACE_MESH_PACKAGE@$FACE_MESH_VERSION" "$PINYIN_DATA_PACKAGE@$PINYIN_DATA_VERSION" >/dev/null; then
    echo "install-deps: npm could not install $FACE_MESH_PACKAGE@$FACE_MESH_VERSION and $PINYIN_DATA_PACKAGE@$PINYIN_DATA_VERSION (see npm's message above)" >&2
    exit 1
  fi
fi
