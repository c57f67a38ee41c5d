# Shared by scripts/demo, scripts/test and scripts/bench: install what is missing, build.
# Sourced, not run. Debian (bookworm) as root, or with sudo.

IMPASTO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
IMPASTO_BUILD="${IMPASTO_BUILD:-$IMPASTO_ROOT/build}"
IMPASTO_JOBS="${IMPASTO_JOBS:-$(nproc)}"

# Everything impasto builds, tests and runs with, from Debian's archive.
IMPASTO_PACKAGES=(
  blender cmake g++ make pkg-config
  libembree-dev libtbb-dev libeigen3-dev libglm-dev liblbfgspp-dev
  libopenimageio-dev openimageio-tools libopenexr-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
  libgtest-dev libbenchmark-dev
  xvfb xauth libgl1-mesa-dri
)

impasto_log() { printf '\n== %s\n' "$*"; }

impasto_install_packages() {
  local missing=()
  for package in "${IMPASTO_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
      missing+=("$package")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    impasto_log "all Debian packages present"
    return 0
  fi
  impasto_log "installing: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# impasto_build [build dir] [extra cmake options...]
impasto_build() {
  local dir="${1:-$IMPASTO_BUILD}"
  shift || true
  impasto_log "building in $dir"
  cmake -S "$IMPASTO_ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  cmake --build "$dir" -j "$IMPASTO_JOBS"
}

# Runs Blender with the add-on from the build tree, leaving the user's preferences alone.
impasto_blender() {
  BLENDER_USER_SCRIPTS="$IMPASTO_BUILD/blender_scripts" blender --factory-startup --addons impasto "$@"
}
