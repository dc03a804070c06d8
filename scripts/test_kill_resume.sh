#!/usr/bin/env bash
# kill -9 in the middle of training, at random points after each start's first logged epoch (a
# checkpoint write among them), then --resume, until the run is done: the log must equal an
# uninterrupted run's to every digit (the seconds aside), the final checkpoint's checksums (weights,
# discriminator, optimisers) must equal its, and every checkpoint left behind must load. Usage:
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
       --validation 4 --threads 1 --seed 3)
"$tstn" "${train[@]}" --out "$work/whole.pt" -q > /dev/null

# Each start is killed once it has logged one more epoch than it started with and written that
# epoch's checkpoint (the log line comes first), after a random 0 to 0.4 s more: in a step, or in the
# next epoch's log and checkpoint write. Timers alone once killed before the first checkpoint, or
# missed a fast run (issue 30).
lines() { if [ -f "$work/cut.pt.jsonl" ]; then wc -l < "$work/cut.pt.jsonl"; else echo 0; fi; }
saved() { [ -f "$work/cut.pt" ] && [ "$work/cut.pt" -nt "$work/start.marker" ]; }
kills=0
resumed=0
for attempt in $(seq 1 40); do
  resume=()
  [ -f "$work/cut.pt" ] && resume=(--resume)
  before=$(lines)
  touch "$work/start.marker"
  sleep 0.01  # so that a checkpoint written after the marker is strictly newer
  "$tstn" "${train[@]}" --out "$work/cut.pt" "${resume[@]}" > "$work/run.out" 2>&1 &
  pid=$!
  waited=0
  while kill -0 "$pid" 2> /dev/null && { [ "$(lines)" -le "$before" ] || ! saved; }; do
    sleep 0.05
    waited=$((waited + 1))
    [ "$waited" -le 6000 ] || { kill -9 "$pid"; echo "kill_resume: no epoch logged in 300 s (seed $seed)" >&2; exit 1; }
  done
  sleep "0.$(printf '%03d' $((RANDOM % 400)))"
  if kill -9 "$pid" 2> /dev/null; then
    wait "$pid" 2> /dev/null || true
    kills=$((kills + 1))
  else
    wait "$pid" || { cat "$work/run.out" >&2; echo "kill_resume: a resumed run failed (seed $seed)" >&2; exit 1; }
  fi
  grep -q 'resumed .* after epoch' "$work/run.out" && resumed=$((resumed + 1))
  grep -q '^trained' "$work/run.out" && break
  # Whatever the kill interrupted, the checkpoint is the last complete one: it loads.
  "$tstn" transfer --model "$work/cut.pt" --identity-beta 0 --motion walk --seconds 0.2 \
    --out "$work/probe" -q > /dev/null 2>&1 || { echo "kill_resume: cut.pt does not load after a kill (seed $seed)" >&2; exit 1; }
done
grep -q '^trained' "$work/run.out" || { echo "kill_resume: not done after 40 starts, $kills kills (seed $seed)" >&2; exit 1; }
[ "$kills" -ge 2 ] || { echo "kill_resume: $kills starts were killed, fewer than 2 (seed $seed)" >&2; exit 1; }
[ "$resumed" -ge 2 ] || { echo "kill_resume: $resumed starts resumed, fewer than 2 (seed $seed)" >&2; exit 1; }
# The weights, the discriminator and the optimisers' state: both checksums of the two checkpoints.
checksums() {
  python3 - "$1" <<'PY'
import sys, zipfile
archive = zipfile.ZipFile(sys.argv[1])
pickle = archive.read(next(n for n in archive.namelist() if n.endswith("/data.pkl")))
meta = pickle[pickle.index(b"format=tstn-checkpoint"):]
print(b" ".join(line for line in meta.split(b"\n") if line.startswith((b"checksum=", b"training_checksum="))).decode())
PY
}
whole_sums=$(checksums "$work/whole.pt")
cut_sums=$(checksums "$work/cut.pt")
[ -n "$whole_sums" ] && [ "$whole_sums" = "$cut_sums" ] ||
  { echo "kill_resume: the checkpoints differ: '$whole_sums' against '$cut_sums' (seed $seed)" >&2; exit 1; }
strip() { sed -E 's/,?"seconds":[^,}]*//' "$1"; }
if ! diff <(strip "$work/whole.pt.jsonl") <(strip "$work/cut.pt.jsonl") > "$work/diff.txt"; then
  cat "$work/diff.txt" >&2
  echo "kill_resume: the resumed run's log differs from the uninterrupted one (seed $seed)" >&2
  exit 1
fi
echo "kill_resume: $kills kills, $resumed resumed starts; the log and the checkpoint's checksums equal the uninterrupted run's ($(wc -l < "$work/whole.pt.jsonl") epochs, seed $seed)"
