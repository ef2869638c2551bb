#!/usr/bin/env bash
# Installs whatever skipframe needs that is missing (Debian 12 packages only), then configures and
# builds into build/. Safe to run again: it installs nothing that is present and rebuilds
# incrementally. Run as root, or as a user with sudo.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  # toolchain
  g++ make cmake pkg-config
  # the libraries skipframe is built on
  libtorch-dev libopenblas0-openmp libmujoco-dev libosmesa6-dev libeigen3-dev
  libfmt-dev libspdlog-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  libpng-dev libzstd-dev liblz4-dev libgtest-dev libbenchmark-dev
  # plots and videos
  gnuplot-nox ffmpeg fonts-dejavu-core
  # `sweep --slurm`'s test starts a single-node Slurm (auth/none: munge is installed but not used)
  slurm-wlm munge
)

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  as_root=()
  [ "$(id -u)" -eq 0 ] || as_root=(sudo)
  # munge's post-install script runs as the munge user, which must be able to enter /. A root
  # directory made by `mktemp -d` (some chroots and container builds) is 0700 and makes it fail;
  # on a normal system / is already 0755 and nothing changes.
  if [ -n "$(find / -maxdepth 0 ! -perm -o+x 2>/dev/null)" ]; then
    echo "setup: / is not searchable by other users (mode $(stat -c %a /)); adding o+rx so that munge installs"
    "${as_root[@]}" chmod o+rx /
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${as_root[@]}" apt-get update -qq
  "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# LibTorch's linear layers must run on OpenBLAS, not the reference BLAS (several times slower).
if command -v update-alternatives >/dev/null; then
  openblas=$(update-alternatives --list libblas.so.3-x86_64-linux-gnu 2>/dev/null | grep -m1 openblas || true)
  if [ -n "$openblas" ]; then
    as_root=()
    [ "$(id -u)" -eq 0 ] || as_root=(sudo)
    "${as_root[@]}" update-alternatives --set libblas.so.3-x86_64-linux-gnu "$openblas" >/dev/null
  fi
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"
echo "setup: built build/skipframe"
