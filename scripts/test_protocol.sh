#!/usr/bin/env bash
# The CI miniature of the benchmark protocol: scripts/benchmark.sh --scale tiny from scratch, then
# again to show that a finished run resumes as a no-op (nothing under data/, ood/ or runs/ written
# again, each training's log keeping both runs), then a check that all three tables exist and that Table 1's figures are finite and meet
# its oracles.
# Usage: scripts/test_protocol.sh OUT_DIR TSTN_BINARY
set -euo pipefail
out=$1
tstn=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"
"$here/benchmark.sh" --scale tiny --out "$out" --tstn "$tstn" > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
# The rerun resumes as a no-op: no dataset, checkpoint or log is written again (issue 30: only its
# seconds were printed).
touch "$out.marker"
sleep 1
start=$(date +%s)
"$here/benchmark.sh" --scale tiny --out "$out" --tstn "$tstn" >> "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
echo "resumed run: $(( $(date +%s) - start )) s"
rewritten=$(find "$out/data" "$out/ood" "$out/runs" -type f -newer "$out.marker" ! -name '*.log')
test -z "$rewritten" || { echo "the resumed run wrote again: $rewritten"; exit 1; }
# Each training's console log keeps the first run's output (which does not start with a resume)
# and adds the resumed one: two "trained" lines, one "resumed".
for log in "$out"/runs/*.log; do
  if [ "$(grep -c '^trained ' "$log")" -ne 2 ] || [ "$(grep -c '^tstn: resumed ' "$log")" -ne 1 ] ||
     head -n 1 "$log" | grep -q '^tstn: resumed '; then
    echo "$log does not hold the first run and then the resumed one:"; cat "$log"; exit 1
  fi
done
rm -f "$out.marker"
for table in table1 table2 table3; do
  for ext in md csv json; do
    test -s "$out/tables/$table/table.$ext" || { echo "missing $out/tables/$table/table.$ext"; exit 1; }
  done
done
test -s "$out/tables/curves_val_rmsd.png"
# Every figure of Table 1 is a finite number, and the oracles hold: the truth scores zero on every
# distance, copying the identity keeps its edges exactly, and deformation transfer beats copying the
# pose on Val.
python3 - "$out/tables/table1/table.json" <<'PY' || exit 1
import json, math, sys
def check(holds, message):
    if not holds:
        sys.exit("table1: " + message)
table = json.load(open(sys.argv[1]))
rows = {r["metric"]: r["values"] for r in table["rows"]}
bad = [(m, meth, split, v) for m, values in rows.items() if m != "time" for meth, splits in values.items()
       for split, v in splits.items() if not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0]
check(not bad, f"figures that are not finite non-negative numbers: {bad[:5]}")
for metric in ("HDF", "RMSD", "velocity L2", "velocity direction"):
    for split in table["splits"]:
        check(rows[metric]["truth"][split] == 0, f"the truth's {metric} on {split} is {rows[metric]['truth'][split]}")
for split in table["splits"]:
    # percent; 6e-15 of rounding when written
    check(rows["edge error"]["identity-copy"][split] < 1e-9, "identity-copy changes edge lengths")
check(rows["RMSD"]["dt"]["Val"] < rows["RMSD"]["pose-copy"]["Val"], "dt does not beat pose-copy on Val")
print("table1: every figure finite, the oracles hold")
PY
# The out-of-distribution table: the structured generator and the baselines on unseen random motions.
test -s "$out/tables/table1_ood/table.md" || { echo "missing $out/tables/table1_ood/table.md"; exit 1; }
grep -q "| skinned1 Val |" "$out/tables/table1_ood/table.md" || { echo "table1_ood lacks the skinned column"; exit 1; }
grep -q "| carry1 Val |" "$out/tables/table1_ood/table.md" || { echo "table1_ood lacks the carry-source column"; exit 1; }
grep -q "Table 2: loss ablation" "$out/tables/table2/table.md"
# results.md: every table, both seed-spread tables, every training log, and a heat map that exists.
for text in "Table 1: TSTN" "Table 2: loss ablation" "Table 3: window length" "| HDF (cm) | Val |" \
    "| npt1 | npt2 |" "| skinned1 | skinned2 |" "| carry1 | carry2 |" "Out of distribution" "| T5 | 1 | 2 |" \
    "<!-- end of the generated part -->"; do
  grep -qF "$text" "$out/results.md" || { echo "results.md lacks \"$text\""; exit 1; }
done
test "$(grep -c '^| HDF (cm) | Val |' "$out/results.md")" -eq 4  # the four seed-spread tables
image=$(sed -n 's/^!\[[^]]*\](\(results\/[^)]*_dt\.png\))$/\1/p' "$out/results.md")
test -s "$out/$image" || { echo "results.md shows a heat map that is not there: $image"; exit 1; }
# A regeneration keeps what was written by hand after the marker; an unfinished run is refused.
echo "A reading written by hand." >> "$out/results.md"
"$here/results.sh" --run "$out" > /dev/null
grep -qx "A reading written by hand." "$out/results.md" || { echo "results.sh lost the hand-written reading"; exit 1; }
mkdir -p "$out.unfinished/tables"
if "$here/results.sh" --run "$out.unfinished" 2> "$out.err"; then echo "results.sh accepted a run without tables"; exit 1; fi
grep -q "table1/table.md is missing" "$out.err" || { cat "$out.err"; exit 1; }
rm -rf "$out.unfinished" "$out.err"
echo "protocol miniature: ok"
