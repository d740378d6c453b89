#!/usr/bin/env bash
# Installs the Debian packages levyswarm needs (only those missing), then configures and builds
# incrementally. Sourced by deploy/levyswarm and deploy/test; safe to run again and again.
set -euo pipefail

LEVYSWARM_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
LEVYSWARM_BUILD=${LEVYSWARM_BUILD_DIR:-$LEVYSWARM_ROOT/build}
export LEVYSWARM_ROOT LEVYSWARM_BUILD

# What building and running need (deploy/levyswarm).
packages=(
  cmake g++ ninja-build pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen
  libeigen3-dev libbullet-dev libyaml-cpp-dev
  libgtest-dev libcli11-dev libspdlog-dev nlohmann-json3-dev
  libssl-dev openssl
  libasio-dev libwebsocketpp-dev  # the live view's web server (view/)
  python3-matplotlib python3-numpy python3-scipy  # run --picture, the experiments' figures
  pybind11-dev python3-dev  # the levyswarm Python module and Python brains (docs/python.md)
)
# What only the tests use (deploy/test sets LEVYSWARM_TEST_PACKAGES=1).
test_packages=(
  python3-pytest  # the Python module's tests (tests/python)
  python3-statsmodels  # the survival statistics check (tests/unit/experiment/survival_statsmodels_test.py)
  iproute2 nftables docker-compose  # the multi-host tests (tests/system/netns.cmake)
  iptables libnetfilter-queue-dev  # the link emulator's NFQUEUE (tests/support/link_emulator)
  debootstrap  # the compose rigs' local base image (tests/system/docker_rig_test.py)
  nodejs chromium  # the recording and browser tests (tests/js, tests/system/observe.cmake)
  aseba  # hw_bridge tests: asebaplayground's Thymios; node-mavlink (tests/system/mavlink) uses nodejs
  locales  # localedef's en_US source: Debian's Aseba compiler needs that locale (aseba_failsafe_test)
  dbus-daemon python3-dbus  # the playground's true poses over its D-Bus interface (thymio_calibration)
  cyclonedds-dev cyclonedds-tools  # tests only: a second DDS vendor on the bus, idlc in -tools (tests/system/cyclone)
)
if [ "${LEVYSWARM_TEST_PACKAGES:-0}" = 1 ]; then
  packages+=("${test_packages[@]}")
  # A Debian nodejs comes without npm; other builds of nodejs ship it.
  command -v npm >/dev/null 2>&1 || packages+=(npm)
  # The compose rigs' engine (docker_rig_test.py); never over Docker's own docker-ce, which
  # docker.io would replace.
  [ -x /usr/sbin/dockerd ] || [ -x /usr/bin/dockerd ] || command -v dockerd >/dev/null 2>&1 ||
    packages+=(docker.io)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "levyswarm: installing ${#missing[@]} Debian packages: ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  # A build tree configured before these packages came (deploy/levyswarm, then deploy/test)
  # looks for them again: the tests that need them are built, not skipped.
  if [ -f "$LEVYSWARM_BUILD/build.ninja" ]; then
    cmake -S "$LEVYSWARM_ROOT" -B "$LEVYSWARM_BUILD" >/dev/null
  fi
fi

# LEVYSWARM_WERROR=1 (CI) makes every warning of our code an error.
werror=OFF
[ "${LEVYSWARM_WERROR:-0}" = 1 ] && werror=ON
if [ ! -f "$LEVYSWARM_BUILD/build.ninja" ]; then
  echo "levyswarm: configuring in $LEVYSWARM_BUILD" >&2
  cmake -S "$LEVYSWARM_ROOT" -B "$LEVYSWARM_BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release \
        -DLEVYSWARM_WERROR=$werror >/dev/null
elif ! grep -q "^LEVYSWARM_WERROR:BOOL=$werror\$" "$LEVYSWARM_BUILD/CMakeCache.txt"; then
  cmake -S "$LEVYSWARM_ROOT" -B "$LEVYSWARM_BUILD" -DLEVYSWARM_WERROR=$werror >/dev/null
fi
# Progress and errors go to stderr so that a command's stdout stays its own (JSON, samples).
# On a terminal ninja shows its progress on one line; elsewhere (CI logs) only what fails.
quiet=()
[ -t 2 ] || quiet=(--quiet)
# LEVYSWARM_TARGETS (deploy/levyswarm: the executables) limits the build; empty: everything.
read -r -a targets <<<"${LEVYSWARM_TARGETS:-}"
cmake --build "$LEVYSWARM_BUILD" -j "$(nproc)" ${targets[@]:+--target "${targets[@]}"} -- "${quiet[@]}" >&2
