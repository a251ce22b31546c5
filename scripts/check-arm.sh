#!/usr/bin/env bash
# The Arm targets of the vector bond passes (NEON, SVE, SVE2), built and tested on an x86-64
# Debian 12 host: the core and its unit tests cross-compiled for aarch64
# (cmake/aarch64-linux-gnu.cmake), then the tests that hold every runnable instruction set
# against the scalar reference run under qemu-aarch64 on several emulated CPUs, so that each
# Arm target runs, SVE at several vector lengths. Emulation says nothing about speed.
#
#   scripts/check-arm.sh [build-dir]     (default build-arm; run from the repository root)
#
# As root it installs what it needs from Debian's archive first (the arm64 architecture for
# the arm64 libraries). Any test failure, or a CPU on which the expected targets are not the
# runnable ones, fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-arm}
sysroot=/usr/aarch64-linux-gnu

packages=(
  cmake make pkg-config g++-aarch64-linux-gnu qemu-user
  libeigen3-dev nlohmann-json3-dev libcli11-dev
  libhwy-dev:arm64 libtomlplusplus-dev:arm64 libgtest-dev:arm64
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2> /dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  if ((EUID != 0)); then
    echo "check-arm: missing packages (install as root): ${missing[*]}" >&2
    exit 1
  fi
  dpkg --print-foreign-architectures | grep -qx arm64 || dpkg --add-architecture arm64
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
fi

cmake -S . -B "$build" -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake \
  -DCMAKE_BUILD_TYPE=Release -DPROPICE_BUILD_RENDER=OFF -DPROPICE_BUILD_GUI=OFF
nice -n 10 cmake --build "$build" -j"$(nproc)" --target propice_tests
tests="$build/tests/propice_tests"

# Every test that loops over runnableSimdTargets(), and the dispatch's own test: on each CPU
# below they compare every target it runs with the scalar reference.
simd="PmbFast.VectorRowPassesEqualGenericOne:LatticeStencil.KernelEqualsReferenceAndRowsToRoundOff"
simd="$simd:Crushing.EveryKernelPathYieldsAsTheReference:Softening.EveryKernelPathSoftensAsTheReference"
simd="$simd:Scene.SimdKeyIsCheckedAndResolved"
# The other tests of the same kernels, the scene reader and the model, once on the default
# -cpu max (SVE2 at 512 bits). The rest of the suite (dynamics, contact, runs, studies)
# reaches the passes only through whole runs, which take tens of minutes under emulation; it
# runs natively in the other CI steps.
others="PmbFast.*:LatticeStencil.*:Pmb.*:Scene.*:Model.*"
others="$others:-$simd"

# qemu CPU, the SVE vector length it gives in bits (0: no SVE), the targets expected.
cpus=(
  "cortex-a72|0|neon, scalar"
  "a64fx|512|sve, neon, scalar"
  "max,sve-default-vector-length=16|128|sve2, sve, neon, scalar"
  "max,sve-default-vector-length=32|256|sve2, sve, neon, scalar"
  "max,sve-default-vector-length=48|384|sve2, sve, neon, scalar"
  "max,sve-default-vector-length=64|512|sve2, sve, neon, scalar"
  "max,sve-default-vector-length=256|2048|sve2, sve, neon, scalar"
)
log="$build/check-arm"
mkdir -p "$log"
run() {  # cpu, gtest filter, log file
  # The C and C++ runtime (libc, libstdc++, libgomp) from the cross toolchain's sysroot, the one
  # the tests were linked against; Highway and toml++ from the arm64 multiarch directories. The
  # arm64 libc6 there may be a newer build than the sysroot's dynamic loader, and the two mixed
  # hang in pthread_create (the tests' first OpenMP region). A run that hangs fails after
  # 10 min (each takes under a minute).
  OMP_WAIT_POLICY=PASSIVE OMP_NUM_THREADS=2 QEMU_LD_PREFIX="$sysroot" \
    QEMU_SET_ENV="LD_LIBRARY_PATH=$sysroot/lib" \
    nice -n 10 timeout 600 qemu-aarch64 -cpu "$1" "$tests" --gtest_filter="$2" > "$3" 2>&1
}
passed() { grep -o '\[  PASSED  \] [0-9]* tests' "$1" || echo 'no test passed'; }
failed=0
for entry in "${cpus[@]}"; do
  IFS='|' read -r cpu bits expected <<< "$entry"
  out="$log/${cpu//[,=]/_}.txt"
  start=$SECONDS
  if ! run "$cpu" "$simd" "$out"; then
    echo "check-arm: FAILED on -cpu $cpu (SVE $bits bits): $out" >&2
    grep -E "Failure|FAILED|error" "$out" | head -20 >&2 || true
    failed=1
  fi
  runnable=$(sed -n 's/^runnable SIMD targets: \(.*\)$/\1/p' "$out" | head -1)
  lanes=$(sed -n 's/^\([a-z0-9]*\) (\([0-9]*\) double lanes) row pass.*$/\1 \2/p' "$out" |
    paste -sd, | sed 's/,/, /g')
  echo "check-arm: -cpu $cpu: SVE ${bits} bits; ran: ${runnable:-?}; doubles per vector:" \
    "${lanes:-none}; $(passed "$out"); $((SECONDS - start)) s"
  if [[ $runnable != "$expected" ]]; then
    echo "check-arm: -cpu $cpu runs \"$runnable\", expected \"$expected\"" >&2
    failed=1
  fi
done

out="$log/others.txt"
start=$SECONDS
if ! run max "$others" "$out"; then
  echo "check-arm: FAILED, the other kernel and scene tests on -cpu max: $out" >&2
  grep -E "Failure|FAILED" "$out" | head -20 >&2 || true
  failed=1
fi
echo "check-arm: -cpu max, the other kernel and scene tests: $(passed "$out"); $((SECONDS - start)) s"
exit "$failed"
