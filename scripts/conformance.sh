#!/usr/bin/env bash
# Runs ../shared/tools/conformance.py on the given gaitcmp binary. It passes when every file passes,
# or when the only failures are documented reference defects (tests/data/conformance-known-defects.txt)
# whose failing samples all belong to the labels named there.
set -uo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/gaitcmp}
shared=${GAITCMP_SHARED_DATA:-$(pwd)/../shared/data}
tool="$shared/../tools/conformance.py"
out=$(python3 "$tool" "$bin" "$shared/c3d" "$shared/reference" -v)
status=$?
echo "$out" | grep -v '^PASS'
[ $status -eq 0 ] && exit 0
python3 - "$out" tests/data/conformance-known-defects.txt <<'PY'
import re, sys
out, defects_path = sys.argv[1], sys.argv[2]
defects = {}
for line in open(defects_path):
    if line.strip() and not line.startswith('#'):
        f, reason = line.rstrip('\n').split('\t', 1)
        labels = re.search(r'duplicate labels ([A-Z0-9 ]+):', reason)
        defects[f] = (reason, set(labels.group(1).split()) if labels else set())
bad = 0
for line in out.splitlines():
    if not line.startswith('FAIL '):
        continue
    f, msg = line[5:].split(': ', 1)
    if f not in defects:
        print(f'conformance: {f} fails and is not a documented reference defect'); bad += 1; continue
    reason, labels = defects[f]
    parts = [p.strip() for p in msg.split('; ')]
    for p in parts:
        m = re.match(r'point (\S+)\[\d+\]', p)
        if p.startswith('...'):
            continue
        if not m or m.group(1) not in labels:
            print(f'conformance: {f}: "{p}" is not explained by the documented defect'); bad += 1
    if not bad:
        print(f'conformance: {f}: accepted as a documented reference defect ({reason})')
sys.exit(1 if bad else 0)
PY
