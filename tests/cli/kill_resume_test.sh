#!/usr/bin/env bash
# Runs killed with SIGKILL at random moments, and resumed (and killed again), end with the
# same loads.csv as a run never stopped, byte for byte; after every kill each row of
# loads.csv is whole. Also Ctrl-C (SIGINT) writes a checkpoint that resumes the same way, and
# a killed run with frames and a VTU series resumes them with the same numbers and entries.
# THREADS (default 1) stepping threads for every run: a resume keeps the checkpoint's count, so
# at 2 the forces of the resumed part must also be summed in the same order as the straight run's.
# Usage: kill_resume_test.sh PROPICE SCENE OUTDIR [TRIALS] [THREADS]
set -euo pipefail
propice=$1 scene=$2 out=$3 trials=${4:-5} threads=${5:-1} layout=${6:-best}
rm -rf "$out" && mkdir -p "$out"
# The threads and the bond layout fixed, as a user who wants the same bits run after run fixes
# them: the two layouts sum the bonds in different orders, and a machine probe taken while
# other tests loaded the cores is replaced by the first run that finds them quiet, whose rates
# may choose the other layout for the fresh runs compared here (a resume keeps its checkpoint's).
run=(--threads "$threads" --layout "$layout" --quiet)
# A machine-probe cache of this test's own, filled before the uninterrupted run is timed:
# every run reads the same figures, takes the same bond layout, and pays no probe.
export XDG_CACHE_HOME=$out/cache
"$propice" inspect "$scene" > /dev/null

whole_rows() {  # every line of loads.csv ends in a newline and has the header's columns
  python3 - "$1" <<'PY'
import sys
data = open(sys.argv[1], "rb").read()
assert data.endswith(b"\n"), "torn last line"
lines = data.decode().split("\n")[:-1]
columns = lines[0].count(",")
bad = [i for i, l in enumerate(lines) if l.count(",") != columns]
assert not bad, f"rows {bad} are not whole"
for l in lines[1:]:
    [float(x) for x in l.split(",")]
print(f"  {len(lines) - 1} whole rows")
PY
}

start=$(date +%s.%N)
"$propice" run "$scene" --out "$out/straight" "${run[@]}"
wall=$(python3 -c "import sys; print(float(sys.argv[2]) - float(sys.argv[1]))" "$start" "$(date +%s.%N)")
echo "uninterrupted run: $wall s"

# A random moment in (LOW, HIGH) of the uninterrupted run's wall time: moment LOW HIGH.
moment() {  # moment LOW HIGH [SCALE]
  python3 -c "import random, sys; print(round(random.uniform(float(sys.argv[1]), float(sys.argv[2]))
    * float(sys.argv[3]) * float(sys.argv[4]), 3))" "$1" "$2" "$wall" "${3:-1}"
}

# kill_after SIGNAL SECONDS FILE COMMAND...: runs COMMAND and signals it SECONDS after FILE
# exists (a run's first checkpoint: before it, nothing has been stepped; "-": at once).
kill_after() {
  local signal=$1 delay=$2 file=$3 pid code=0
  shift 3
  "$@" &
  pid=$!
  if [[ $file != - ]]; then
    while [[ ! -e $file ]] && kill -0 "$pid" 2> /dev/null; do sleep 0.01; done
  fi
  sleep "$delay"
  kill -s "$signal" "$pid" 2> /dev/null || true
  wait "$pid" || code=$?
  echo "  $signal after $delay s: exit $code"
  [[ $code != 137 ]] || kills=$((kills + 1))
  last_code=$code
}

# A run timed against the uninterrupted one may finish before its kill on a loaded machine
# (runs here vary by 2x): the trial's first kill is tried again, sooner, until it lands.
kill_run_mid_way() {
  local dir=$1 scale=1 attempt
  for attempt in 1 2 3 4 5; do
    rm -rf "$dir"
    kill_after KILL "$(moment 0.1 0.9 "$scale")" "$dir/checkpoint" "$propice" run "$scene" \
      --out "$dir" --checkpoint-every 0.05 "${run[@]}"
    [[ $last_code != 137 ]] || return 0
    scale=$(python3 -c "print($scale / 2)")
  done
}

kills=0
for trial in $(seq 1 "$trials"); do
  dir=$out/killed_$trial
  echo "trial $trial"
  kill_run_mid_way "$dir"
  test -e "$dir/checkpoint"
  whole_rows "$dir/loads.csv"
  # A resume has less left to run.
  kill_after KILL "$(moment 0.05 0.4)" - "$propice" resume "$dir"
  whole_rows "$dir/loads.csv"
  "$propice" resume "$dir"
  whole_rows "$dir/loads.csv"
  cmp "$out/straight/loads.csv" "$dir/loads.csv"
  grep -q '"complete": true' "$dir/summary.json"
done

echo "Ctrl-C"
dir=$out/interrupted
# A run that ends before the signal (the machine less loaded than when the uninterrupted run
# was timed) is tried again at an earlier moment.
delay=$(moment 0.1 0.9)
for _ in 1 2 3 4; do
  rm -rf "$dir"
  kill_after INT "$delay" - "$propice" run "$scene" --out "$dir" "${run[@]}"
  grep -q '"complete": false' "$dir/summary.json" && break
  delay=$(moment 0.1 0.4)
done
grep -q '"complete": false' "$dir/summary.json"
whole_rows "$dir/loads.csv"
"$propice" resume "$dir"
cmp "$out/straight/loads.csv" "$dir/loads.csv"

echo "frames and VTU series"
outputs=(--frames --frame-every 1e-3 --size 160x120 --vtu)
"$propice" run "$scene" --out "$out/straight_outputs" "${run[@]}" "${outputs[@]}"
cmp "$out/straight/loads.csv" "$out/straight_outputs/loads.csv"
dir=$out/killed_outputs
kill_after KILL "$(moment 0.2 0.6)" "$dir/checkpoint" "$propice" run "$scene" --out "$dir" \
  --checkpoint-every 0.2 "${run[@]}" "${outputs[@]}"
whole_rows "$dir/loads.csv"
"$propice" resume "$dir"
cmp "$out/straight/loads.csv" "$dir/loads.csv"
# The same frame numbers and series entries (the files hold rates, which differ run to run).
diff <(cd "$out/straight_outputs" && ls frames vtu) <(cd "$dir" && ls frames vtu)
cmp "$out/straight_outputs/vtu/particles.pvd" "$dir/vtu/particles.pvd"

# A damaged checkpoint is refused with exit 2.
printf 'X' | dd of="$dir/checkpoint" bs=1 seek=100 conv=notrunc 2> /dev/null
code=0
"$propice" resume "$dir" 2> "$out/damaged.err" || code=$?
cat "$out/damaged.err"
[[ $code == 2 ]] && grep -q "checksum" "$out/damaged.err"
echo "$kills runs killed with SIGKILL mid-run; every resume byte-identical to the uninterrupted run"
[[ $kills -ge $trials ]]
