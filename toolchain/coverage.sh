#!/usr/bin/env bash
# Line coverage of firmware/ from the suite's run in an instrumented build (the `sanitize`
# preset): build/sanitize/coverage/firmware.txt (per file, the lines missed) and
# firmware.html, and one summary line on stdout. Lines only: in that build gcov also counts
# the sanitizers' own checks as branches (each with a report path a clean run never takes),
# so a branch figure from it would say nothing of the firmware's decisions.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/sanitize}
out=$build/coverage
mkdir -p "$out"
# firmware/ only, as compiled into the host build; the generated tables are data. A campaign
# steps the firmware on several threads at once, and gcov's plain counters race there: a
# branch's count can come out negative ("taken -1"), a line gcovr cannot parse. Such lines
# are skipped and said on stderr (the lines' coverage, what this figure counts, keeps its
# covered or not); atomic counters (-fprofile-update=atomic) would be exact but make GCC 12
# reject msgpack's header in the instrumented build (-Wmismatched-new-delete).
gcovr --root . --object-directory "$build" --filter 'firmware/' --gcov-ignore-parse-errors \
      --exclude 'firmware/protocol/.*_tables\.hpp' \
      --json "$out/firmware_raw.json" --json-summary "$out/firmware.json"
gcovr --add-tracefile "$out/firmware_raw.json" --txt "$out/firmware.txt" \
      --html-details "$out/firmware.html"
python3 - "$out/firmware.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"firmware/ line coverage: {s['line_percent']:.1f} % ({s['line_covered']} of "
      f"{s['line_total']} lines)")
PY
