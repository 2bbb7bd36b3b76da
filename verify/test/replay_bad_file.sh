#!/bin/sh
# A malformed reproducer: `nusselt-verify replay` names the file and exits with status 3.
set -u
tool="$1"; dir="$2"
mkdir -p "$dir"
printf '{"x": 1}\n' > "$dir/bad.json"
"$tool" replay "$dir/bad.json" 2> "$dir/bad.err" >/dev/null
rc=$?
cat "$dir/bad.err"
grep -q "bad.json" "$dir/bad.err" && test "$rc" -eq 3
