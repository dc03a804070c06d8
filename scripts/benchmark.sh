#!/usr/bin/env bash
# The benchmark protocol of docs/benchmark.md, end to end: generate the dataset, train every
# configuration, evaluate, and write the tables. Resumable: a run cut short continues where it
# stopped (datasets and tables are written atomically and skipped when present; training resumes
# from its checkpoint, exactly).
#
#   scripts/benchmark.sh [--scale cpu|tiny] [--out DIR] [--tstn PATH] [--data SHARED_DATA] [--jobs N]
#
# cpu: the MakeHuman body decimated to 2,000 vertices, the CMU clips, 18/9 identities, soft-tissue
# dynamics, every configuration 30 epochs x 100 steps, model selection on training subject 7 (held
# out of training). Two trainings run at once on one thread each (--jobs): 10 to 15 minutes each
# for the recipe, 24 for the paper's configuration and 39 with L_ext, on 2 cores, about 2 hours
# in all, then 18 minutes of evaluation. Each training's output goes to runs/NAME.log.
# tiny: the same pipeline in a minute on the procedural body, for CI (tests/CMakeLists.txt).
#
# Every configuration but "paper" and "skinned" uses the recipe (docs/results.md, "How the recipe was chosen"):
# global codes, an MLP decoder, a displacement output, warm-up, cosine decay and clipping, L_rec plus
# L_vel at weight 30. "paper" is the paper's configuration (SPAdaIN decoder, absolute output, every
# loss) at the same budget, so that each change is measured against it. "skinned" is the structured
# generator of issue 27 (--output skinned: joint rotations pose the identity's rest through the
# body's skinning, plus a bounded residual), single-frame and temporal; "carry" is it with
# --carry-source (the shipped models' recipe: the source's estimated rest carries its own motion).
#
# The training motions are the CMU clips of the training subjects and 40 random motions
# (random:1 to random:40); Val is CMU subjects 6 and 131. A second dataset, ood, holds random
# motions no training set uses (random:1001 to random:1009), every third performed by the Val
# identities (the same shapes: the same seed): Table 1 is evaluated on its Val split too.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
scale=cpu
out=benchmark-run
tstn=$root/build/plugin/tstn
shared=$root/../shared/data
jobs=2
while [ $# -gt 0 ]; do
  case "$1" in
    --scale) scale=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --tstn) tstn=$2; shift 2 ;;
    --data) shared=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    *) echo "benchmark.sh: unknown argument $1 (see the header of $0)" >&2; exit 2 ;;
  esac
done
mkdir -p "$out/runs" "$out/tables"
data=$out/data
# One line per invocation, so the results name every commit and machine that worked on this run.
machine="$(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo)"
machine+=", $(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -n 1)"
machine+=", $(. /etc/os-release && echo "$PRETTY_NAME")"
machine+=", libtorch $(dpkg-query -W -f='${Version}' libtorch-dev 2>/dev/null || echo unknown)"
commit="$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
commit+="$(git -C "$root" diff --quiet HEAD 2>/dev/null || echo ' (modified)')"
echo "$(date -u +%Y-%m-%dT%H:%MZ) scale $scale, commit $commit, $machine" >> "$out/provenance.txt"

case "$scale" in
  cpu)
    if [ ! -d "$shared/makehuman" ] || [ ! -d "$shared/mocap/cmu-cc" ]; then
      echo "benchmark.sh: the cpu protocol needs $shared/makehuman, $shared/mocap/cmu and $shared/mocap/cmu-cc (pass --data)" >&2
      exit 1
    fi
    # Every shared clip, whole, split by CMU subject (docs/benchmark.md), five performers per clip.
    generate=(--body "makehuman:$shared/makehuman" --decimate 2000 --motions "$shared/mocap/cmu" "$shared/mocap/cmu-cc"
              $(seq -f 'random:%g' 1 40) --frames 0 --skip 1 --validation-subjects 6,131 --performers 5)
    generate_ood=(--body "makehuman:$shared/makehuman" --decimate 2000 --motions $(seq -f 'random:%g' 1001 1009) --frames 0)
    schedule=(--epochs 30 --steps 100 --validation 48 --selection-subjects 7)
    pairs=12
    ;;
  tiny)
    generate=(--body procedural:600 --identities 2+2 --frames 8 --motions walk squat random:1)
    generate_ood=(--body procedural:600 --identities 2+2 --frames 8 --motions random:1001 random:1002)
    schedule=(--epochs 1 --steps 2 --validation 2)
    pairs=1
    ;;
  *) echo "benchmark.sh: --scale is cpu or tiny, got $scale" >&2; exit 2 ;;
esac
case "$jobs" in
  ''|*[!0-9]*|0) echo "benchmark.sh: --jobs takes a positive integer, got '$jobs'" >&2; exit 2 ;;
esac
threads=$(( $(nproc) / jobs ))
[ "$threads" -ge 1 ] || threads=1
# The paper's generator and losses (tstn train's defaults) at width 128, and the recipe.
paper=(--width 128 --global-hidden 256 --lstm-hidden 128 --lstm-layers 2)
recipe=(--rest-identity --width 128 --global-codes --decoder mlp --output displacement --schedule cosine
        --warmup 200 --clip 1)
motion=(--temporal global --w-vel 30)
temporal=(--window 4 --batch 2 "${motion[@]}")
# tstn train's loss weights are the paper's (1 each); the recipe turns L_int, L_ext and L_adv off.
rec=(--w-int 0 --w-ext 0 --w-adv 0)
# The structured generator: L_rec alone, the recipe's schedule, no global codes.
skinned=(--rest-identity --width 128 --decoder mlp --output skinned --schedule cosine --warmup 200 --clip 1 "${rec[@]}")

[ -f "$data/manifest.json" ] || "$tstn" generate "${generate[@]}" --out "$data" -q
ood=$out/ood
[ -f "$ood/manifest.json" ] || "$tstn" generate "${generate_ood[@]}" --out "$ood" -q

# name: its options. "tstn_s1" is also the first row of Table 2 and T = 4 of Table 3. Each window
# length takes about 8 frames a step (the batch times T), as the single-frame batch of 8 does.
configs=(
  "tstn_s1:${recipe[*]} ${rec[*]} ${temporal[*]} --seed 1"
  "tstn_s2:${recipe[*]} ${rec[*]} ${temporal[*]} --seed 2"
  "npt_s1:${recipe[*]} ${rec[*]} --window 1 --temporal none --batch 8 --seed 1"
  "npt_s2:${recipe[*]} ${rec[*]} --window 1 --temporal none --batch 8 --seed 2"
  "paper_s1:${paper[*]} --window 4 --seed 1"
  "adv_int_ext:${recipe[*]} ${temporal[*]} --seed 1"
  "adv_int:${recipe[*]} ${temporal[*]} --seed 1 --w-ext 0"
  "adv:${recipe[*]} ${temporal[*]} --seed 1 --w-ext 0 --w-int 0"
  "T1:${recipe[*]} ${rec[*]} --window 1 --batch 8 --temporal global --seed 1"
  "T2:${recipe[*]} ${rec[*]} --window 2 --batch 4 ${motion[*]} --seed 1"
  "T3:${recipe[*]} ${rec[*]} --window 3 --batch 3 ${motion[*]} --seed 1"
  "T5:${recipe[*]} ${rec[*]} --window 5 --batch 2 ${motion[*]} --seed 1"
  "skinned_s1:${skinned[*]} --window 1 --temporal none --batch 8 --seed 1"
  "skinned_s2:${skinned[*]} --window 1 --temporal none --batch 8 --seed 2"
  "skinned_t4:${skinned[*]} --window 4 --temporal pointwise --lstm-hidden 128 --lstm-layers 1 --batch 2 --w-vel 30 --seed 1"
  "carry_s1:${skinned[*]} --carry-source --window 1 --temporal none --batch 8 --seed 1"
  "carry_s2:${skinned[*]} --carry-source --window 1 --temporal none --batch 8 --seed 2"
)
# Up to --jobs trainings at once; each resumes from its checkpoint when one exists. A failed one
# fails the script once every other has finished.
pids=()
names=()
for config in "${configs[@]}"; do
  name=${config%%:*}
  read -r -a extra <<< "${config#*:}"
  checkpoint=$out/runs/$name.pt
  resume=()
  [ -f "$checkpoint" ] && resume=(--resume)
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do sleep 2; done
  echo "== train $name (${extra[*]}), log in $out/runs/$name.log"
  "$tstn" train --data "$data" --out "$checkpoint" "${schedule[@]}" --threads "$threads" "${extra[@]}" \
    "${resume[@]}" >> "$out/runs/$name.log" 2>&1 &  # appended: a resumed run keeps the earlier output
  pids+=("$!")
  names+=("$name")
done
failed=()
for i in "${!pids[@]}"; do
  wait "${pids[$i]}" || failed+=("${names[$i]}")
done
if [ ${#failed[@]} -gt 0 ]; then
  for name in "${failed[@]}"; do
    echo "benchmark.sh: training $name failed; its log, $out/runs/$name.log, ends with:" >&2
    tail -n 5 "$out/runs/$name.log" >&2
  done
  echo "benchmark.sh: rerun the same command to resume" >&2
  exit 1
fi

m() { echo "$1=tstn:$out/runs/$2.pt"; }
# A table folder appears only once its evaluation has succeeded, so a rerun redoes a failed one.
# TSTN_DATA names the dataset (default: the protocol's).
evaluate() {
  local table=$1
  shift
  [ -f "$out/tables/$table/table.md" ] && return 0
  rm -rf "$out/tables/$table.partial"
  "$tstn" evaluate --data "${TSTN_DATA:-$data}" --pairs "$pairs" --out "$out/tables/$table.partial" --threads 2 "$@" \
    > "$out/tables/$table.log"
  rm -rf "$out/tables/$table"
  mv "$out/tables/$table.partial" "$out/tables/$table"
}
networks=("$(m TSTN_s1 tstn_s1)" "$(m TSTN_s2 tstn_s2)" npt1=npt:"$out/runs/npt_s1.pt" npt2=npt:"$out/runs/npt_s2.pt"
          "$(m paper paper_s1)" "$(m skinned1 skinned_s1)" "$(m skinned2 skinned_s2)" "$(m skinned_T4 skinned_t4)"
          "$(m carry1 carry_s1)" "$(m carry2 carry_s2)")
evaluate table1 --title "Table 1: TSTN, the single-frame network and the optimisation baselines" "${networks[@]}" dt cpst truth
TSTN_DATA=$ood evaluate table1_ood --title "Table 1 on random motions no training set uses (Val identities)" --splits val \
  --heat-maps 0 --no-contacts "${networks[@]}" dt truth
evaluate table1_smooth --title "Table 1 at --smooth 2 (the networks, Val)" --splits val --heat-maps 0 --smooth 2 "${networks[@]}"
evaluate table2 --title "Table 2: loss ablation (T = 4)" --heat-maps 0 "$(m L_rec+L_vel tstn_s1)" "$(m +L_adv adv)" "$(m +L_int adv_int)" "$(m +L_ext adv_int_ext)"
evaluate table3 --title "Table 3: window length T (L_rec, and L_vel from T = 2)" --heat-maps 0 "$(m T=1 T1)" "$(m T=2 T2)" "$(m T=3 T3)" "$(m T=4 tstn_s1)" "$(m T=5 T5)"
# Training curves of every configuration.
logs=()
for config in "${configs[@]}"; do name=${config%%:*}; logs+=("$name=$out/runs/$name.pt.jsonl"); done
"$tstn" plot "${logs[@]}" --metric val_rmsd --title "validation RMSD per epoch" --out "$out/tables/curves_val_rmsd.png" -q
"$tstn" plot "${logs[@]}" --metric loss_g --log-y --title "generator loss per epoch" --out "$out/tables/curves_loss_g.png" -q
"$root/scripts/results.sh" --run "$out"
echo "benchmark ($scale): tables in $out/tables/table{1,2,3}/table.md, results in $out/results.md, commit $commit"
