#!/usr/bin/env bash
# Install the Debian packages BCM builds and runs with (idempotent; root or sudo).
set -euo pipefail
pkgs=(g++ cmake ninja-build ccache make xz-utils pkg-config libopenmpi-dev openmpi-bin libeigen3-dev
      libcgal-dev libgmp-dev libmpfr-dev googletest libyaml-dev libpng-dev libjpeg-dev python3
      python3-matplotlib)
missing=()
for p in "${pkgs[@]}"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p"); done
[ ${#missing[@]} -eq 0 ] && exit 0
sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo
echo "setup-debian: installing ${missing[*]}" >&2
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
