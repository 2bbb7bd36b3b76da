#!/usr/bin/env bash
# scripts/test.sh — the test command: set up, build everything with tests, run the test suite.
#
#   scripts/test.sh [--preset release|debug|asan | --asan] [--no-python] [-- extra ctest arguments...]
#
# 1. installs missing Debian 12 packages (scripts/deps.sh tests; as root, else it says what to run),
# 2. configures the preset (default release; build/<preset>) with tests, verify/ and (except under
#    asan, whose preset turns it off) bench/, and builds all targets,
# 3. runs `ctest --preset <preset> -j<jobs> --output-on-failure` plus any arguments after `--`
#    (e.g. `scripts/test.sh --asan -- -R robust`),
# 4. (release and debug presets, unless --no-python) builds the Python package python/ into the
#    virtual environment build/python-venv (created on first use with nanobind, scikit-build-core,
#    numpy and pytest from PyPI; its CMake build in build/python, compiled through ccache when
#    installed, with the C++ helper the tests compare against) and runs its pytest suite.
# NUSSELT_JOBS sets build and test parallelism (default: the number of cores).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${NUSSELT_JOBS:-$(nproc 2>/dev/null || echo 2)}"
preset=release
ctest_args=()
python_step=1

usage() {
  echo "usage: $0 [--preset release|debug|asan | --asan] [--no-python] [-- ctest arguments...]" >&2
  exit 2
}

while [[ $# -gt 0 ]]; do
  case "$1" in
    --preset)
      [[ $# -ge 2 ]] || usage
      preset="$2"
      shift 2
      ;;
    --preset=*)
      preset="${1#--preset=}"
      shift
      ;;
    --asan)
      preset=asan
      shift
      ;;
    --no-python)
      python_step=0
      shift
      ;;
    --)
      shift
      ctest_args=("$@")
      break
      ;;
    -h | --help) usage ;;
    *)
      echo "test.sh: unknown argument '$1'" >&2
      usage
      ;;
  esac
done

case "$preset" in
  release | debug) features=(-DNUSSELT_BUILD_TESTS=ON -DNUSSELT_BUILD_VERIFY=ON -DNUSSELT_BUILD_BENCH=ON) ;;
  asan) features=(-DNUSSELT_BUILD_TESTS=ON -DNUSSELT_BUILD_VERIFY=ON -DNUSSELT_BUILD_BENCH=OFF) ;;
  *)
    echo "test.sh: unknown preset '$preset' (release, debug or asan)" >&2
    exit 2
    ;;
esac

echo "==> deps (tests profile)"
bash "$root/scripts/deps.sh" tests

echo "==> configure (preset $preset)"
(cd "$root" && cmake --preset "$preset" "${features[@]}" >/dev/null)

echo "==> build (preset $preset, all targets, -j$jobs)"
(cd "$root" && cmake --build --preset "$preset" --parallel "$jobs")

echo "==> test (ctest --preset $preset -j$jobs)"
cd "$root"
ctest --preset "$preset" -j"$jobs" --output-on-failure "${ctest_args[@]}"

# The Python package (python/README.md). Not under the sanitizers: an extension module would need
# their runtimes preloaded into the interpreter.
[[ $python_step -eq 1 && $preset != asan ]] || exit 0
venv="$root/build/python-venv"
echo "==> python (package python/ into $venv, pytest)"
if [[ ! -x "$venv/bin/python" ]]; then
  python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import nanobind, scikit_build_core, numpy, pytest" 2>/dev/null; then
  "$venv/bin/pip" install -q --upgrade pip
  "$venv/bin/pip" install -q "nanobind>=2.0" "scikit-build-core>=0.10" "numpy>=1.22" "pytest>=7"
fi
# A fixed build folder keeps the build incremental; ccache (with CCACHE_BASEDIR, relative paths)
# makes a fresh clone's first build cheap too.
if command -v ccache >/dev/null 2>&1; then
  export CMAKE_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}"
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
fi
CMAKE_BUILD_PARALLEL_LEVEL="$jobs" "$venv/bin/pip" install -q --no-build-isolation --no-deps \
  --force-reinstall "$root/python" -C build-dir="$root/build/python" \
  -C cmake.define.NUSSELT_PYTHON_TEST_HELPER=ON
NUSSELT_CLIP_AREAS="$root/build/python/clip_areas" "$venv/bin/python" -m pytest -p no:cacheprovider -q \
  --rootdir "$root/python" "$root/python/tests"
