#!/usr/bin/env bash
# Runs the same PMB problem in propice and in LAMMPS (Debian's lmp, PERI package) in one go
# and prints both wall times per step and their ratio (LAMMPS "Loop time" / steps against
# propice's stepping loop; set-up excluded in both).
#   bench/compare_lammps.sh [disk|peri_pmb] [THREADS] [STEPS]
# propice runs on THREADS OpenMP threads, LAMMPS on `mpirun -np THREADS lmp`.
set -euo pipefail
problem=${1:-disk}
threads=${2:-2}
steps=${3:-}
here=$(cd "$(dirname "$0")/.." && pwd)
propice=${PROPICE:-$here/build/app/propice}
if ! command -v lmp > /dev/null; then
  echo "compare_lammps: installing lammps (apt-get)" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq lammps lammps-examples openmpi-bin > /dev/null
fi
[[ -x $propice ]] || { echo "compare_lammps: build propice first ($propice)" >&2; exit 2; }
args=(bench --problem "$problem" --threads "$threads" --lammps --work-dir "${TMPDIR:-/tmp}/propice-lammps-$problem")
[[ -n $steps ]] && args+=(--steps "$steps")
out=$("$propice" "${args[@]}")
echo "$out"
line=$(grep '^bench:' <<< "$out")
get() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<< "$line"; }
echo
printf 'machine: %s, %s cores\n' "$(lscpu | sed -n 's/^Model name: *//p' | head -1)" "$(nproc)"
printf '%-10s %14s\n' tool "ms/step"
printf '%-10s %14s\n' propice "$(get ms_per_step)"
printf '%-10s %14s\n' LAMMPS "$(get lammps_ms_per_step)"
printf 'ratio LAMMPS/propice: %s\n' "$(get ratio)"
