# Shared by scripts/demo, scripts/test and scripts/bench: install what is missing, build.
# Sourced, not run. Debian 12 or 13, as root or with sudo.

IMPASTO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
IMPASTO_BUILD="${IMPASTO_BUILD:-$IMPASTO_ROOT/build}"
IMPASTO_JOBS="${IMPASTO_JOBS:-$(nproc)}"

# Everything impasto builds, tests and runs with, from Debian's archive (the same names on
# Debian 12 and 13): the core's libraries (CMakeLists.txt), the module's headers for Debian's
# Python, python3-venv for the PyPI environments below, Blender, and Xvfb with Mesa for the
# tests in Blender's UI.
IMPASTO_PACKAGES=(
  blender cmake g++ make pkg-config
  libembree-dev libtbb-dev libeigen3-dev libglm-dev liblbfgspp-dev
  libopenimageio-dev openimageio-tools libopenexr-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-venv
  libgtest-dev libbenchmark-dev
  xvfb xauth libgl1-mesa-dri
)

# Debian's CMake, not whichever comes first on PATH (a pip cmake 4.x refuses the old policies
# of some Debian packages' CMake files).
IMPASTO_CMAKE=/usr/bin/cmake
IMPASTO_CTEST=/usr/bin/ctest

# PyPI's bpy (Blender as a Python module, headless), "release python": each release is built
# for one Python. 4.5 is the LTS; 5.3 the newest bpy on this machine's newest Python (see
# `pip index versions bpy` under each Python). Each lives in its own virtual environment under
# the build folder, with pytest (and pybind11, for the module's build).
IMPASTO_BPY_RELEASES=("4.5.18 3.11" "5.3.1 3.13")
IMPASTO_VENVS="$IMPASTO_BUILD/venvs"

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

# impasto_find_python 3.13: prints an interpreter of that Python version (Debian's, one on
# PATH, or one of pyenv's) that can make virtual environments; fails when there is none.
impasto_find_python() {
  local version="$1" candidate
  local candidates=("/usr/bin/python$version" "$(command -v "python$version" || true)")
  if command -v pyenv >/dev/null 2>&1; then
    candidates+=("$(pyenv root)"/versions/"$version".*/bin/"python$version")
  fi
  for candidate in "${candidates[@]}"; do
    [ -x "$candidate" ] || continue
    if "$candidate" -c "import sys, venv, ensurepip; sys.exit(f'{sys.version_info[0]}.{sys.version_info[1]}' != '$version')" 2>/dev/null; then
      echo "$candidate"
      return 0
    fi
  done
  return 1
}

# impasto_setup_bpy: makes (once) a virtual environment for each bpy release whose Python the
# machine has; sets IMPASTO_BPY_PYTHONS to their interpreters. A release without its Python is
# said and skipped.
impasto_setup_bpy() {
  IMPASTO_BPY_PYTHONS=()
  local entry release version python venv
  for entry in "${IMPASTO_BPY_RELEASES[@]}"; do
    read -r release version <<<"$entry"
    venv="$IMPASTO_VENVS/bpy-$release"
    if [ ! -f "$venv/impasto-ready" ]; then
      if ! python="$(impasto_find_python "$version")"; then
        impasto_log "bpy $release needs Python $version, which this machine does not have: skipped"
        continue
      fi
      impasto_log "bpy $release: virtual environment $venv (Python $version: $python)"
      rm -rf "$venv"
      "$python" -m venv "$venv"
      "$venv/bin/python" -m pip install -q --disable-pip-version-check \
        "bpy==$release" pytest pybind11
      "$venv/bin/python" -c "import bpy, os, sys; print('bpy', bpy.app.version_string); sys.stdout.flush(); os._exit(0)"
      touch "$venv/impasto-ready"
    fi
    IMPASTO_BPY_PYTHONS+=("$venv/bin/python")
  done
}

# The Pythons to build the module for: Debian's, and each bpy environment's of another version.
impasto_module_pythons() {
  local pythons=(/usr/bin/python3) seen python version
  seen=" $(/usr/bin/python3 -c 'import sys; print(sys.version_info[:2])') "
  for python in "${IMPASTO_BPY_PYTHONS[@]}"; do
    version="$("$python" -c 'import sys; print(sys.version_info[:2])')"
    case "$seen" in *" $version "*) continue ;; esac
    seen+="$version "
    pythons+=("$python")
  done
  (IFS=';'; echo "${pythons[*]}")
}

# impasto_build [build dir] [extra cmake options...]
impasto_build() {
  local dir="${1:-$IMPASTO_BUILD}"
  shift || true
  impasto_log "building in $dir"
  "$IMPASTO_CMAKE" -S "$IMPASTO_ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  "$IMPASTO_CMAKE" --build "$dir" -j "$IMPASTO_JOBS"
}

# Runs Debian's Blender with the add-on from the build tree, leaving the user's preferences alone.
impasto_blender() {
  BLENDER_USER_SCRIPTS="$IMPASTO_BUILD/blender_scripts" blender --factory-startup --addons impasto "$@"
}

# impasto_bpy PYTHON ARGS...: the same in a bpy environment (scripts/bpy_run.py's arguments).
impasto_bpy() {
  local python="$1"
  shift
  BLENDER_USER_SCRIPTS="$IMPASTO_BUILD/blender_scripts" "$python" "$IMPASTO_ROOT/scripts/bpy_run.py" "$@"
}

# "4.5.18" for a bpy environment's Python.
impasto_bpy_version() {
  "$1" -c "import bpy, os, sys; print(bpy.app.version_string.split()[0]); sys.stdout.flush(); os._exit(0)" 2>/dev/null | tail -1
}
