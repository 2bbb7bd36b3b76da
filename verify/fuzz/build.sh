#!/bin/bash -eu
# verify/fuzz/build.sh — builds the libFuzzer harnesses the way OSS-Fuzz expects: the compiler
# and flags come from $CC, $CXX, $CFLAGS, $CXXFLAGS (which carry the sanitizer and
# -fsanitize=fuzzer-no-link), the fuzzing engine from $LIB_FUZZING_ENGINE, and the fuzzers and
# their seed corpora (<name>_seed_corpus.zip) go to $OUT. Harnesses (every target of the CMake
# target nusselt_fuzzers, verify/fuzz/CMakeLists.txt; corpus verify/fuzz/corpus/<name minus _fuzzer>):
#   predicates_fuzzer  robust/ predicates against GMP rationals
#   clipper_fuzzer     hemisphere/ boolean operations, ClipToHemisphere, CoverageBsp
#   obj_fuzzer         scene/ LoadObj (OBJ + MTL), then ExactScene / Irradiance on small scenes
#   xml_fuzzer         scene/ LoadMitsuba (Mitsuba XML + one OBJ), then the same on small scenes
# The build configures the whole tree, so it needs localpass/'s dependencies too (tinyobjloader,
# pugixml, CLI11, nlohmann_json, libpng).
# Runnable outside OSS-Fuzz too:
#   CXX=clang++ CXXFLAGS="-fsanitize=address,undefined,fuzzer-no-link -g -O1" \
#   LIB_FUZZING_ENGINE=-fsanitize=fuzzer OUT=/tmp/fuzz-out verify/fuzz/build.sh
SRC="${SRC:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
OUT="${OUT:?set OUT}"
WORK="${WORK:-$OUT/work}"
mkdir -p "$OUT" "$WORK"
cmake -S "$SRC" -B "$WORK/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER="${CXX:-clang++}" -DCMAKE_CXX_FLAGS="${CXXFLAGS:-}" \
  -DNUSSELT_FUZZ=ON -DNUSSELT_FUZZ_ENGINE="${LIB_FUZZING_ENGINE:--fsanitize=fuzzer}" \
  -DNUSSELT_BUILD_TESTS=OFF -DNUSSELT_BUILD_VERIFY=OFF -DNUSSELT_BUILD_BENCH=OFF -DNUSSELT_WERROR=OFF
cmake --build "$WORK/build" --target nusselt_fuzzers
for f in "$WORK"/build/verify/fuzz/*_fuzzer; do
  name="$(basename "$f")"
  cp "$f" "$OUT/"
  corpus="$SRC/verify/fuzz/corpus/${name%_fuzzer}"
  if [ -d "$corpus" ]; then
    (cd "$corpus" && zip -q -r "$OUT/${name}_seed_corpus.zip" .)
  fi
done
