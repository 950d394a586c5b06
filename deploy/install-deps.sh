#!/usr/bin/env bash
# Installs, from Debian 12's packages, whatever the build, the tests and the tools need and
# the machine does not have yet. Idempotent: a second run installs nothing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libfcl-dev libccd-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libncurses-dev
  libgtest-dev libbenchmark-dev
  python3 python3-matplotlib python3-yaml
  tmux iproute2 procps systemd nftables tcpdump
  clang libclang-rt-14-dev
  openssl libssl-dev
  openssh-client dropbear-bin
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: everything is installed"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}; run this script as root (or with sudo)" >&2
  exit 2
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
