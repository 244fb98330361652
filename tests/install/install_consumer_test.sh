#!/usr/bin/env bash
# Installs the built MotionWave to a scratch prefix, builds the outside consumer (tests/install/consumer) with
# find_package(MotionWave COMPONENTS motion laban), runs it on a real BVH, and checks that its link line names
# neither SQLite, FLANN nor Ceres.
# Usage: install_consumer_test.sh BUILD_DIR SCRATCH_DIR SOURCE_DIR CXX_COMPILER "EXTRA_FLAGS"
set -euo pipefail
build=$1 scratch=$2 source=$3 cxx=$4 flags=${5:-}
rm -rf "$scratch"
mkdir -p "$scratch"
cmake --install "$build" --prefix "$scratch/prefix" > "$scratch/install.log"
test -f "$scratch/prefix/lib/cmake/MotionWave/MotionWaveConfig.cmake"
test -f "$scratch/prefix/include/motionwave/motion/bvh.h"
if find "$scratch/prefix/include" -path '*/impl/*' | grep -q .; then
  echo "internal headers were installed:" >&2
  find "$scratch/prefix/include" -path '*/impl/*' >&2
  exit 1
fi
cmake -S "$source/tests/install/consumer" -B "$scratch/consumer" -DCMAKE_PREFIX_PATH="$scratch/prefix" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" \
  -DCMAKE_BUILD_TYPE=Debug > "$scratch/configure.log"
cmake --build "$scratch/consumer" > "$scratch/build.log"
link=$(find "$scratch/consumer" -name link.txt -path '*read_bvh*' | head -1)
echo "link line: $(cat "$link")"
if grep -Eiq 'sqlite|flann|ceres|lz4|ssl|crypto' "$link"; then
  echo "the consumer's link line names a dependency of db/, index/ or compose/" >&2
  exit 1
fi
"$scratch/consumer/read_bvh" "$source/data/bvh/cmu05/005_02.bvh"
