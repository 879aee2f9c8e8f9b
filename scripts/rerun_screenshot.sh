#!/usr/bin/env bash
# Takes a PNG screenshot of the real (native) Rerun viewer showing an .rrd file, on a Linux machine with no GPU
# and no display (Mesa's lavapipe software Vulkan: `apt-get install mesa-vulkan-drivers`; the viewer from
# `pip install rerun-sdk==0.36.3`). Used for screenshots/rerun_optimization.png:
#
#   gyrolab --headless optimize presets/classic.toml --out o --rrd o/opt.rrd
#   scripts/rerun_screenshot.sh o/opt.rrd screenshots/rerun_optimization.png
#
# Usage: rerun_screenshot.sh <recording.rrd> <out.png>
#
# Env knobs:
#   MODE=headless (default) : rerun --headless (offscreen egui_kittest harness, no X needed),
#                             wait $WAIT s (lets playback run to the end), then request the
#                             screenshot over gRPC via rerun.experimental.ViewerClient.save_screenshot.
#   MODE=xvfb               : start a private Xvfb, run `rerun --screenshot-to` (built-in:
#                             screenshots right after loading, then quits). Output is 2x
#                             (pixels_per_point=2), and playback is still near t=0.
#   WAIT=30                 : seconds to wait before the screenshot (headless mode)
#   SIZE=1600x1000          : viewer size in logical points
#   PORT=<free port>        : gRPC port for the viewer (never 9876)
set -euo pipefail

RRD=${1:?usage: $0 <recording.rrd> <out.png>}
OUT=${2:?usage: $0 <recording.rrd> <out.png>}
MODE=${MODE:-headless}
WAIT=${WAIT:-30}
SIZE=${SIZE:-1600x1000}
PY=${PYTHON:-python3}

[ -f "$RRD" ] || { echo "no such file: $RRD" >&2; exit 2; }
RRD=$(readlink -f "$RRD")
OUT=$(readlink -m "$OUT")
mkdir -p "$(dirname "$OUT")"
rm -f "$OUT"

# The native viewer binary (bypass the python `rerun` wrapper so we can kill exactly our process).
RERUN_BIN=$("$PY" -c 'import os, rerun; print(os.path.join(os.path.dirname(os.path.dirname(rerun.__file__)), "rerun_cli", "rerun"))')
[ -x "$RERUN_BIN" ] || { echo "native rerun binary not found: $RERUN_BIN" >&2; exit 2; }

PORT=${PORT:-$("$PY" -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')}
LOG=$(mktemp /tmp/rerun_shot.XXXXXX.log)

export WGPU_BACKEND=vulkan           # GL backend fails on llvmpipe (no R32Float render target)
export RUST_LOG=${RUST_LOG:-warn}    # suppress the INFO notification toasts in the UI
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$(mktemp -d /tmp/xdg.XXXXXX)}
chmod 700 "$XDG_RUNTIME_DIR"

VIEWER_PID=""; XVFB_PID=""
cleanup() {
  [ -n "$VIEWER_PID" ] && kill "$VIEWER_PID" 2>/dev/null && wait "$VIEWER_PID" 2>/dev/null || true
  [ -n "$XVFB_PID" ] && kill "$XVFB_PID" 2>/dev/null && wait "$XVFB_PID" 2>/dev/null || true
}
trap cleanup EXIT

case "$MODE" in
headless)
  env -u DISPLAY -u WAYLAND_DISPLAY "$RERUN_BIN" --headless --renderer vulkan --port "$PORT" \
      --window-size "$SIZE" "$RRD" >"$LOG" 2>&1 &
  VIEWER_PID=$!
  echo "viewer pid $VIEWER_PID port $PORT, waiting ${WAIT}s (log: $LOG)"
  sleep "$WAIT"
  kill -0 "$VIEWER_PID" 2>/dev/null || { echo "viewer died:" >&2; tail -30 "$LOG" >&2; exit 1; }
  "$PY" - "$PORT" "$OUT" <<'EOF'
import sys, time
from rerun.experimental import ViewerClient
port, out = sys.argv[1], sys.argv[2]
last = None
for _ in range(30):
    try:
        ViewerClient(f"rerun+http://127.0.0.1:{port}/proxy").save_screenshot(out)
        break
    except Exception as e:  # server not up yet
        last = e; time.sleep(2)
else:
    sys.exit(f"save_screenshot failed: {last}")
EOF
  for _ in $(seq 1 30); do [ -s "$OUT" ] && break; sleep 1; done
  ;;
xvfb)
  DISP=""
  for n in $(seq 120 160); do
    [ -e "/tmp/.X11-unix/X$n" ] || [ -e "/tmp/.X$n-lock" ] || { DISP=$n; break; }
  done
  [ -n "$DISP" ] || { echo "no free X display number" >&2; exit 1; }
  W=${SIZE%x*}; H=${SIZE#*x}
  Xvfb ":$DISP" -screen 0 "${W}x${H}x24" -ac +extension GLX +extension RANDR -nolisten tcp >/dev/null 2>&1 &
  XVFB_PID=$!
  for _ in $(seq 1 20); do [ -e "/tmp/.X11-unix/X$DISP" ] && break; sleep 0.5; done
  echo "Xvfb :$DISP pid $XVFB_PID, viewer port $PORT (log: $LOG)"
  # The viewer saves the screenshot, then panics on quit ("Failed to take store hub") -> ignore rc.
  DISPLAY=":$DISP" timeout 300 "$RERUN_BIN" --renderer vulkan --port "$PORT" --window-size "$SIZE" \
      --screenshot-to "$OUT" "$RRD" >"$LOG" 2>&1 &
  VIEWER_PID=$!
  wait "$VIEWER_PID" || true
  VIEWER_PID=""
  ;;
*) echo "unknown MODE=$MODE" >&2; exit 2 ;;
esac

[ -s "$OUT" ] || { echo "no screenshot produced:" >&2; tail -30 "$LOG" >&2; exit 1; }
"$PY" - "$OUT" <<'EOF'
import sys
from PIL import Image
im = Image.open(sys.argv[1]).convert("RGB")
ext = im.getextrema()
print(f"{sys.argv[1]}: {im.size[0]}x{im.size[1]}, extrema {ext}")
if all(hi - lo < 10 for lo, hi in ext):
    sys.exit("screenshot looks blank")
EOF
rm -f "$LOG"
