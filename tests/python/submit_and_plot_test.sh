#!/usr/bin/env bash
# The Python example (examples/python/submit_and_plot.py) against a real ldemd
# on a loopback port: it must submit the small scenario, follow the stream,
# fetch a result that opens with h5py, and write a PNG.
# Usage: submit_and_plot_test.sh LDEMD PYTHON_STUBS_DIR SOURCE_DIR
set -euo pipefail
ldemd=$1 stubs=$2 source=$3
work=$(mktemp -d)
pid=
cleanup() {
  if [ -n "$pid" ]; then kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

"$ldemd" --listen 127.0.0.1:0 --data-dir "$work/data" --worker-threads 1 --log-level warn \
  >"$work/ldemd.log" 2>&1 &
pid=$!
for _ in $(seq 300); do
  [ -s "$work/data/ldemd.port" ] && break
  kill -0 "$pid" 2>/dev/null || { cat "$work/ldemd.log"; exit 1; }
  sleep 0.1
done
port=$(cat "$work/data/ldemd.port")

PYTHONPATH="$stubs" /usr/bin/python3 "$source/examples/python/submit_and_plot.py" \
  "$source/tests/data/small_valid.textproto" --server "127.0.0.1:$port" --out "$work/out" \
  | tee "$work/example.log"

grep -q "SUCCEEDED" "$work/example.log"
/usr/bin/python3 - "$work/out" <<'PY'
import sys, h5py
out = sys.argv[1]
with open(f"{out}/small_valid.png", "rb") as f:
    assert f.read(8) == b"\x89PNG\r\n\x1a\n", "not a PNG"
with h5py.File(f"{out}/small_valid.h5", "r") as f:
    assert f.attrs["scenario_name"] == "small_valid"
    assert len(f["energy/time"]) > 0 and len(f["probes"]) > 0
print("ok: result and plot written")
PY
