#!/usr/bin/env bash
# Installs the Debian 12 packages that rockjoint's build, tests and samples need, and any
# others given as arguments (scripts/fuzz.sh adds clang's).
# Run as root on a fresh machine. --no-install-recommends keeps libvtk9-dev's
# recommends (among them python3-paraview, which would remove libvtk9-dev) out.
set -euo pipefail
packages=(
  build-essential cmake make pkg-config git ca-certificates
  libeigen3-dev libassimp-dev libosmesa6-dev libvtk9-dev
  libboost-program-options-dev libgtest-dev libgmock-dev
  libcgal-dev libgmp-dev libmpfr-dev zlib1g-dev nlohmann-json3-dev
  "$@"
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present" >&2
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
