#!/usr/bin/env bash
# Installs, from Debian 12's packages, what a group of the project's commands needs and the
# machine does not have yet; for the test group also the Node.js client libraries the interop
# tests check the recordings with (tests/interop/package-lock.json, from the npm registry, into
# tests/interop/node_modules; never part of the product). Idempotent: a second run installs
# nothing, and needs no root.
#
#   deploy/install-deps.sh [--check] [GROUP...]     (default group: build)
#
# Groups (docs/dependencies.md says what each package is for):
#   build     compile the libraries and programs (deploy/build.sh, a plain cmake build)
#   run       the main job's extras (deploy/run-paper.sh's comparison line)
#   test      the test suite (deploy/run-tests.sh): GoogleTest, the sanitizer and fuzzing build,
#             the namespaces, firewall rules, ssh servers and terminals the tests use
#   plot      the figures (tools/research/plot/erc_plot.py, the results' scripts)
#   bench     the benchmarks (tools/bench/)
#   security  a secure swarm's certificates (deploy/security/make-certs.sh)
#   hosts     running a swarm on several hosts (network namespaces, ssh, nftables cut-offs)
#   all       every group
# --check: only say what is missing (exit 1 if anything is), install nothing.
set -euo pipefail

declare -A group=(
  [build]="build-essential cmake pkg-config
           libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
           libeigen3-dev libfcl-dev libccd-dev
           libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libncurses-dev libssl-dev libzstd-dev zlib1g-dev libwebsocketpp-dev libasio-dev"
  [run]="python3"
  [test]="libgtest-dev python3 python3-matplotlib python3-yaml
          tmux iproute2 procps systemd nftables openssl openssh-client openssh-server dropbear-bin
          clang libclang-rt-14-dev nodejs"
  [plot]="python3 python3-matplotlib python3-yaml"
  [bench]="libbenchmark-dev python3 python3-matplotlib tcpdump tmux iproute2 procps"
  [security]="openssl"
  [hosts]="iproute2 nftables openssh-client"
)

check_only=0
wanted=()
for a in "$@"; do
  case $a in
    --check) check_only=1 ;;
    -h | --help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    all) wanted+=("${!group[@]}") ;;
    *)
      [ -n "${group[$a]+x}" ] || { echo "install-deps: unknown group '$a': expected one of ${!group[*]} or all" >&2; exit 2; }
      wanted+=("$a") ;;
  esac
done
[ ${#wanted[@]} -gt 0 ] || wanted=(build)

packages=()
for g in "${wanted[@]}"; do
  for p in ${group[$g]}; do packages+=("$p"); done
done

missing=()
for p in $(printf '%s\n' "${packages[@]}" | sort -u); do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

what=$(printf '%s\n' "${wanted[@]}" | sort -u | paste -sd, -)

# The interop tests' npm packages, exactly as the lock file pins them, when the test group is
# wanted: installed again only when the lock file changed since the last install.
interop=$(cd "$(dirname "$0")/../tests/interop" && pwd)
interop_stamp=$interop/node_modules/.erc-installed-lock
npm_wanted=0
for g in "${wanted[@]}"; do [ "$g" = test ] && npm_wanted=1; done
npm_missing() {
  [ $npm_wanted -eq 1 ] || return 1
  ! { [ -f "$interop_stamp" ] && cmp -s "$interop_stamp" "$interop/package-lock.json"; }
}
npm_install() {
  npm_missing || return 0
  command -v npm > /dev/null || { echo "install-deps: npm is missing (it comes with the nodejs package)" >&2; exit 2; }
  echo "install-deps: installing the interop tests' npm packages (tests/interop/package-lock.json)"
  (cd "$interop" && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
  cp "$interop/package-lock.json" "$interop_stamp"
}

if [ ${#missing[@]} -eq 0 ]; then
  if [ $check_only -eq 1 ] && npm_missing; then
    echo "install-deps: missing for $what: the interop tests' npm packages (tests/interop)"
    exit 1
  fi
  npm_install
  echo "install-deps: everything for $what is installed"
  exit 0
fi
if [ $check_only -eq 1 ]; then
  echo "install-deps: missing for $what: ${missing[*]}$(npm_missing && echo ', the interop tests'"'"' npm packages (tests/interop)')"
  exit 1
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing for $what: ${missing[*]}; run this script as root (or with sudo)," \
       "or install them: apt-get install ${missing[*]}" >&2
  exit 2
fi

echo "install-deps: installing for $what: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
npm_install
