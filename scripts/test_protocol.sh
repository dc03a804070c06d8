#!/usr/bin/env bash
# The CI miniature of the benchmark protocol: scripts/benchmark.sh --scale tiny from scratch, then
# again to show that a finished run resumes as a no-op, then a check that all three tables exist.
# Usage: scripts/test_protocol.sh OUT_DIR TSTN_BINARY
set -euo pipefail
out=$1
tstn=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"
"$here/benchmark.sh" --scale tiny --out "$out" --tstn "$tstn" > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
start=$(date +%s)
"$here/benchmark.sh" --scale tiny --out "$out" --tstn "$tstn" >> "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
echo "resumed run: $(( $(date +%s) - start )) s"
for table in table1 table2 table3; do
  for ext in md csv json; do
    test -s "$out/tables/$table/table.$ext" || { echo "missing $out/tables/$table/table.$ext"; exit 1; }
  done
done
test -s "$out/tables/curves_val_rmsd.png"
# The out-of-distribution table: the structured generator and the baselines on unseen random motions.
test -s "$out/tables/table1_ood/table.md" || { echo "missing $out/tables/table1_ood/table.md"; exit 1; }
grep -q "| skinned1 Val |" "$out/tables/table1_ood/table.md" || { echo "table1_ood lacks the skinned column"; exit 1; }
grep -q "Table 2: loss ablation" "$out/tables/table2/table.md"
# results.md: every table, both seed-spread tables, every training log, and a heat map that exists.
for text in "Table 1: TSTN" "Table 2: loss ablation" "Table 3: window length" "| HDF (cm) | Val |" \
    "| npt1 | npt2 |" "| skinned1 | skinned2 |" "Out of distribution" "| T5 | 1 | 2 |" \
    "<!-- end of the generated part -->"; do
  grep -qF "$text" "$out/results.md" || { echo "results.md lacks \"$text\""; exit 1; }
done
test "$(grep -c '^| HDF (cm) | Val |' "$out/results.md")" -eq 3  # the three seed-spread tables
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
