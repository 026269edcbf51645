#!/usr/bin/env bash
# Line and branch coverage of firmware/ from the suite's run in an instrumented build
# (the `sanitize` preset): build/sanitize/coverage/firmware.txt (per file) and
# firmware.html, and one summary line on stdout.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/sanitize}
out=$build/coverage
mkdir -p "$out"
# firmware/ only, as compiled into the host build; the generated tables are data.
common=(--root . --object-directory "$build" --filter 'firmware/'
        --exclude 'firmware/protocol/.*_tables\.hpp' --exclude-unreachable-branches
        --exclude-throw-branches)
gcovr "${common[@]}" --json "$out/firmware_raw.json" --json-summary "$out/firmware.json"
gcovr --add-tracefile "$out/firmware_raw.json" --txt "$out/firmware.txt" \
      --html-details "$out/firmware.html"
gcovr --add-tracefile "$out/firmware_raw.json" --branches --txt "$out/firmware_branches.txt"
python3 - "$out/firmware.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"firmware/ coverage: lines {s['line_percent']:.1f} % ({s['line_covered']}/{s['line_total']}), "
      f"branches {s['branch_percent']:.1f} % ({s['branch_covered']}/{s['branch_total']})")
PY
