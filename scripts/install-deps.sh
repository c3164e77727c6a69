#!/usr/bin/env bash
# Installs the Debian 12 packages auvplan builds and tests against, only if missing.
# Idempotent: a machine that has them all runs no apt-get at all.
#   --fuzz   also clang and libFuzzer (libclang-rt-14-dev), for `make fuzz` only
set -euo pipefail

packages=(
  g++ cmake ninja-build make pkg-config
  nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev librapidcheck-dev libbenchmark-dev
  coinor-libcbc-dev coinor-libclp-dev
  libgeographiclib-dev libnetcdf-dev
  libcpp-httplib-dev libsqlite3-dev libssl-dev
  python3 curl
)
for arg in "$@"; do
  case "$arg" in
    --fuzz) packages+=(clang libclang-rt-14-dev) ;;
    *) echo "install-deps: unknown option $arg (known: --fuzz)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
