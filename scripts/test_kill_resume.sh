#!/usr/bin/env bash
# kill -9 in the middle of training, at random points (a checkpoint write among them), then
# --resume, until the run is done: the log must equal an uninterrupted run's to every digit (the
# seconds aside), and every checkpoint left behind must load. Usage:
#   scripts/test_kill_resume.sh WORK_DIR TSTN [SEED]      (ctest: reliability.kill_resume)
set -euo pipefail
work=$1
tstn=$2
seed=${3:-$RANDOM}
RANDOM=$seed
rm -rf "$work"
mkdir -p "$work"
"$tstn" generate --body procedural:600 --identities 2+1 --frames 8 --out "$work/data" -q > /dev/null
train=(train --data "$work/data" --epochs 12 --steps 8 --width 16 --global-hidden 16 --lstm-hidden 8 --lstm-layers 1
       --validation 4 --threads 1 --seed 3 -q)
"$tstn" "${train[@]}" --out "$work/whole.pt" > /dev/null

kills=0
for attempt in $(seq 1 40); do
  resume=()
  [ -f "$work/cut.pt" ] && resume=(--resume)
  "$tstn" "${train[@]}" --out "$work/cut.pt" "${resume[@]}" > "$work/run.out" 2>&1 &
  pid=$!
  # A random moment 0.8 to 2.8 s on (start-up, a step, or an epoch's log and checkpoint), later at
  # each start, so that a loaded machine, where start-up alone can take that long, still gets on.
  delay=$((800 + RANDOM % 2000 + 100 * attempt))
  sleep "$((delay / 1000)).$(printf '%03d' $((delay % 1000)))"
  if kill -9 "$pid" 2> /dev/null; then
    wait "$pid" 2> /dev/null || true
    kills=$((kills + 1))
  else
    wait "$pid" || { cat "$work/run.out" >&2; echo "kill_resume: a resumed run failed (seed $seed)" >&2; exit 1; }
    grep -q '^trained' "$work/run.out" && break
  fi
  # Whatever the kill interrupted, the checkpoint is the last complete one: it loads.
  if [ -f "$work/cut.pt" ]; then
    "$tstn" transfer --model "$work/cut.pt" --identity-beta 0 --motion walk --seconds 0.2 \
      --out "$work/probe" -q > /dev/null 2>&1 || { echo "kill_resume: cut.pt does not load after a kill (seed $seed)" >&2; exit 1; }
  fi
done
# Still not done after 40 kills (a machine so loaded that few steps fit between them): finish it
# unkilled; the log must still equal the uninterrupted run's.
if ! grep -q '^trained' "$work/run.out"; then
  echo "kill_resume: not done after 40 starts, $kills kills; finishing without a kill (seed $seed)"
  resume=()
  [ -f "$work/cut.pt" ] && resume=(--resume)
  "$tstn" "${train[@]}" --out "$work/cut.pt" "${resume[@]}" > "$work/run.out" 2>&1 ||
    { cat "$work/run.out" >&2; echo "kill_resume: the last resumed run failed (seed $seed)" >&2; exit 1; }
fi
grep -q '^trained' "$work/run.out" || { echo "kill_resume: the run did not finish (seed $seed)" >&2; exit 1; }
[ "$kills" -ge 1 ] || { echo "kill_resume: no start was killed, so nothing was tested (seed $seed)" >&2; exit 1; }
strip() { sed -E 's/,?"seconds":[^,}]*//' "$1"; }
if ! diff <(strip "$work/whole.pt.jsonl") <(strip "$work/cut.pt.jsonl") > "$work/diff.txt"; then
  cat "$work/diff.txt" >&2
  echo "kill_resume: the resumed run's log differs from the uninterrupted one (seed $seed)" >&2
  exit 1
fi
echo "kill_resume: $kills kills, the log equals the uninterrupted run's ($(wc -l < "$work/whole.pt.jsonl") epochs, seed $seed)"
