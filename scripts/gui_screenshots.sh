#!/usr/bin/env bash
# Starts the real workbench window under a private Xvfb, drives it with the keyboard as a user would, and takes
# screenshots of the whole screen: the procedure editor, the results after an optimization, the comparison of the
# start and optimized procedures, the playback of both at the optimum's liftoff (the start as a ghost, then in
# lanes), the trainer's Fly view mid-takeoff beside the optimum as a ghost and its score card, a 6-DOF takeoff in a crosswind played back as the nose wheel comes up and at liftoff, the free-form bound in the results and the editor and the Pareto front (3 DOF), the landscape of H(X) with the optimizer's path, presenter mode (the window zoomed), the jump
# takeoff's editor, the offer to resume an optimization cut short, and (with a Slurm cluster up,
# scripts/slurm_local.sh start) an optimization's batch waiting in the cluster's queue, and (with CFD=1) a flight
# in the flow with its planes. The Compute button is clicked where it is at 1440 x 900.
#
#   apt-get install xvfb xdotool imagemagick     # the X server, the keyboard, `import`
#   cargo build --release
#   scripts/gui_screenshots.sh [OUT_DIR]           # default: screenshots/
#
# The window state is kept in a fresh temporary folder, so the user's own recent files and layout are neither
# used nor changed.
set -euo pipefail

OUT=${1:-screenshots}
BIN=${BIN:-target/release/gyrolab}
SIZE=${SIZE:-1440x900}
for tool in Xvfb xdotool import; do
    command -v "$tool" > /dev/null || { echo "needs $tool (apt-get install xvfb xdotool imagemagick)" >&2; exit 2; }
done
[ -x "$BIN" ] || { echo "no $BIN: run cargo build --release first" >&2; exit 2; }
mkdir -p "$OUT"

# A free display number.
N=90
while [ -e /tmp/.X11-unix/X$N ] || [ -e /tmp/.X$N-lock ]; do N=$((N + 1)); done
export DISPLAY=:$N
STATE=$(mktemp -d)
export XDG_DATA_HOME=$STATE XDG_STATE_HOME=$STATE
Xvfb "$DISPLAY" -screen 0 "${SIZE}x24" -nolisten tcp > "$STATE/xvfb.log" 2>&1 &
XVFB=$!
APP=
CLUSTER_PRESET=
SIX_DOF_PRESET=
BEYOND_PRESET=
cleanup() {
    [ -n "$APP" ] && kill "$APP" 2> /dev/null || true
    [ -n "$CLUSTER_PRESET" ] && rm -f "$CLUSTER_PRESET"
    [ -n "$SIX_DOF_PRESET" ] && rm -f "$SIX_DOF_PRESET"
    [ -n "$BEYOND_PRESET" ] && rm -f "$BEYOND_PRESET"
    kill "$XVFB" 2> /dev/null || true
    rm -rf "$STATE"
}
trap cleanup EXIT
sleep 1

# Opens the window (on PRESET when one is given), waits for it to draw, and gives it the keyboard.
open_window() {
    "$BIN" "$@" > "$STATE/app.log" 2>&1 &
    APP=$!
    WINDOW=$(xdotool search --sync --name gyrolab | head -1)
    xdotool windowmove "$WINDOW" 0 0 windowsize "$WINDOW" "${SIZE%x*}" "${SIZE#*x}" windowfocus --sync "$WINDOW"
    xdotool mousemove 1000 $((${SIZE#*x} - 10)) # on the run bar: no crosshair on a plot, no menu lit
    sleep 3
}

shot() {
    sleep "${2:-1}"
    import -window root "$OUT/$1.png"
    echo "$OUT/$1.png"
}

# Ctrl+Q closes the window as a user does, which saves its state.
close_window() {
    xdotool key ctrl+q
    wait "$APP" 2> /dev/null || { cat "$STATE/app.log" >&2; exit 1; }
    APP=
}

# The window remembers the last preset: opened without one, it comes back on the jump takeoff.
open_window presets/jump.toml
close_window
[ -s "$STATE/gyrolab/app.ron" ] || { echo "the window state was not saved" >&2; exit 1; }
open_window
shot workbench_jump_editor
xdotool key F6 ctrl+2 # Optimize, and watch the objective on the results
shot workbench_jump_optimizing 1.5
sleep "${OPTIMIZE_WAIT:-8}"
close_window

open_window presets/classic.toml
xdotool key ctrl+1 # the editor (the window reopens on the tab it was closed on)
shot workbench_editor
xdotool key F6 # Optimize; the window plays the optimum back when it ends (about 2 s here)
sleep "${OPTIMIZE_WAIT:-8}"
# The playback held at 10.7 s, the optimum's liftoff: Space pauses, Home rewinds, Shift+Right is 1 s, Right 0.1 s.
xdotool key space Home
for _ in $(seq 10); do xdotool key shift+Right; done
for _ in $(seq 7); do xdotool key Right; done
shot workbench_playback
xdotool key ctrl+2 # the results, with the playback's time as their cursor
shot workbench_results
xdotool key ctrl+3 # Compare
shot workbench_compare
xdotool key ctrl+5 # the landscape of D1 x F1 with the optimizer's path: its Compute button, then 625 flights
sleep 1
xdotool mousemove 569 75 click 1 mousemove 1000 $((${SIZE#*x} - 10))
shot workbench_landscape "${LANDSCAPE_WAIT:-8}"
xdotool key ctrl+4 # presenter mode: the playback zoomed ×1.3 (Ctrl +), the start in its own lane
xdotool key ctrl+plus ctrl+plus ctrl+plus l
shot workbench_presenter
xdotool key ctrl+0
# The Fly view (Ctrl+6), the optimum as the ghost: Enter takes off, and the stick pulled back for 1.07 s asks for
# the disc at 16° to the horizon (the preset's assist: the stick commands the attitude); mid-takeoff at 9 s, and
# the score card once the flight is over (10 s past X).
xdotool key ctrl+6
sleep 1
xdotool key Return keydown Down
sleep 1.07
xdotool keyup Down
sleep 7.9
shot trainer_fly 0
sleep 16
shot trainer_score 0
close_window

# 6 DOF: the classic flown by the pilot model in a 5 m/s crosswind from the right (a study beside the bundled ones,
# removed on exit), played back as the nose wheel comes up (7.9 s) and at liftoff (10.7 s).
SIX_DOF_PRESET=presets/classic_6dof_crosswind.toml
cp presets/classic.toml "$SIX_DOF_PRESET"
printf '\n[dynamics]\nmodel = "6dof"\n\n[conditions]\ncrosswind_mps = 5.0\n' >> "$SIX_DOF_PRESET"
open_window "$SIX_DOF_PRESET"
xdotool key ctrl+1
shot workbench_editor_6dof
xdotool key F5 # Simulate; the playback follows the flight as it is flown
sleep 3
xdotool key ctrl+4
sleep 1
xdotool key space Home
sleep 1
for _ in $(seq 7); do xdotool key --delay 60 shift+Right; done
for _ in $(seq 9); do xdotool key --delay 60 Right; done
shot workbench_playback_6dof_nose_wheel
for _ in $(seq 2); do xdotool key --delay 60 shift+Right; done
for _ in $(seq 8); do xdotool key --delay 60 Right; done
shot workbench_playback_6dof
close_window
rm -f "$SIX_DOF_PRESET"
SIX_DOF_PRESET=

# Past the optimum, in 3 DOF (a study beside the bundled ones, removed on exit): the Results view's Find the
# bound (the free form on 32 knots, some 8 s here), the results with the free form dotted, the editor with its
# curves beside the draft's, then Draw the front against the rotor floor (10 points, some 3 s); the buttons
# clicked where they are at 1440 x 900 (the bound's row moves down once there is a result to use).
BEYOND_PRESET=presets/classic_3dof_beyond.toml
cp presets/classic.toml "$BEYOND_PRESET"
printf '\n[dynamics]\nmodel = "3dof"\n' >> "$BEYOND_PRESET"
open_window "$BEYOND_PRESET"
xdotool key ctrl+2
sleep 1
xdotool mousemove 452 75 click 1 mousemove 1000 $((${SIZE#*x} - 10))
shot workbench_free_form_bound "${BOUND_WAIT:-20}"
xdotool key ctrl+1
shot workbench_editor_bound 2
xdotool key ctrl+2
sleep 1
xdotool mousemove 905 98 click 1 mousemove 1000 $((${SIZE#*x} - 10))
shot workbench_pareto_front "${FRONT_WAIT:-12}"
close_window
rm -f "$BEYOND_PRESET"
BEYOND_PRESET=

# With CFD=1: the classic takeoff flown in the flow (the fidelity's button clicked where it is at 1440 x 900; the
# flight takes some three minutes at the default grid), its results with the flow's planes at 10 s, and those
# planes enlarged by a click.
if [ -n "${CFD:-}" ]; then
    open_window presets/classic.toml
    xdotool key ctrl+1
    xdotool mousemove 127 171 click 1 mousemove 1000 $((${SIZE#*x} - 10))
    xdotool key F5
    sleep "${CFD_WAIT:-300}"
    # The playback held at t = 10 s, mid-takeoff (the paper's Figure 12): the results show the flow there.
    xdotool key ctrl+4
    sleep 1
    xdotool key Home
    for _ in $(seq 10); do xdotool key shift+Right; done
    sleep 1
    xdotool key ctrl+2
    shot workbench_cfd 2
    xdotool mousemove 900 545 click 1 mousemove 1000 $((${SIZE#*x} - 10))
    shot workbench_flow 2
    # The window remembers the fidelity: the planes' window closed (its ×), back to BET for the shots after these.
    xdotool mousemove 958 33 click 1
    sleep 1
    xdotool key ctrl+1
    sleep 1
    xdotool mousemove 80 171 click 1 mousemove 1000 $((${SIZE#*x} - 10))
    sleep 1
    close_window
fi

# An optimization cut short (the window killed mid-run): its journal, as the headless run keeps it, cut after 20
# flights (of its 35), where the window keeps the study's (a folder named for the FNV-1a of the preset's path).
PRESET=$(realpath presets/classic.toml)
KEY=$(python3 -c 'import sys
h = 0xcbf29ce484222325
for b in sys.argv[1].encode():
    h = ((h ^ b) * 0x100000001b3) % 2**64
print(f"{h:016x}")' "$PRESET")
"$BIN" --headless optimize "$PRESET" --out "$STATE/whole" 2> /dev/null
mkdir -p "$STATE/gyrolab/runs/$KEY"
head -21 "$STATE/whole/journal.gyrolab" > "$STATE/gyrolab/runs/$KEY/journal.gyrolab"
open_window "$PRESET"
xdotool key ctrl+1
shot workbench_resume
close_window

# On the cluster: a job that takes every core keeps the optimizer's batch in the queue a while.
if squeue > /dev/null 2>&1; then
    # The study beside the bundled ones (removed on exit), so the window names it as a user's would be.
    CLUSTER_PRESET=presets/classic_on_slurm.toml
    cp presets/classic.toml "$CLUSTER_PRESET"
    printf '\n[cluster]\nexecutor = "slurm"\nshared_dir = "%s"\n' "$STATE/shared" >> "$CLUSTER_PRESET"
    BLOCKER=$(sbatch --parsable --exclusive --output=/dev/null --job-name=blocker --wrap "sleep 6")
    open_window "$CLUSTER_PRESET"
    xdotool key ctrl+1 F6
    shot workbench_cluster 14
    scancel "$BLOCKER" || true
    xdotool key Escape
    sleep 3
    close_window
fi

