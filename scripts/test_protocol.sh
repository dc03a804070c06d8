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
grep -q "Table 2: loss ablation" "$out/tables/table2/table.md"
echo "protocol miniature: ok"
