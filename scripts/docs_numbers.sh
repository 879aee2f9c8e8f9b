#!/usr/bin/env bash
# Reruns the quick tables and figures of README.md and docs/ from the program's own output at the current
# defaults, and writes what they print, with the machine and the date, to target/docs-numbers/REPORT.md (the
# figures go to docs/figures/ as each script says). About a minute on two cores, after the build.
#
#   scripts/docs_numbers.sh            # from the repository root
#
# Not rerun here, for their time (each script's header says how to run it):
#   scripts/grid_convergence.py        the flow's grid study: hours on two cores
#   scripts/plot_multi_fidelity.py     the multi-fidelity optimizations in the flow: some 35 min a takeoff
#   scripts/plot_plans.py              the two multi-fidelity plans compared: over an hour a takeoff
#   scripts/flow_noise.py              the flow's noise on H(X): some 20 flights in the flow
#   scripts/openfoam_compare.py        the flow step against pisoFoam: needs OpenFOAM
#   scripts/scipy_flights.py           the optimizer against scipy's L-BFGS-B: needs scipy
#   scripts/jump_feasibility.py        the 6-DOF jump's feasibility search: some 250 flights, minutes
#   scripts/free_form_convergence.py   the free-form bound on 8-64 knots (docs/free_form.md): some 25 minutes
#   scripts/plot_free_form.py          its figure, from that script's folder
#   scripts/pareto_fronts.py FOLDER    the Pareto fronts and their figure (docs/pareto.md): about a minute
#   cargo bench                        the benchmarks: some 20 minutes
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release
out=target/docs-numbers
mkdir -p "$out"
report="$out/REPORT.md"
{
    echo "# Numbers of README.md and docs/, rerun"
    echo
    echo "- made: $(date -u '+%Y-%m-%d %H:%M UTC'), gyrolab $(target/release/gyrolab --version | cut -d' ' -f2), commit $(git rev-parse --short HEAD)"
    echo "- machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores"
    echo
} > "$report"
run() {
    local title=$1
    shift
    echo "## $title (\`$*\`)" >> "$report"
    echo >> "$report"
    local start=$SECONDS
    local status=done
    "$@" >> "$report" 2>&1 || status="FAILED (exit $?)"
    echo >> "$report"
    echo "($((SECONDS - start)) s, $status)" >> "$report"
    echo >> "$report"
    echo "$status: $title"
}
run "3 DOF: the presets' flights and the trim (docs/results.md)" python3 scripts/plot_flights.py
run "3 DOF: the time-step study (docs/results.md)" python3 scripts/time_step_study.py target/release/gyrolab "$out/time_step"
run "3 DOF: the optimizations' figures (docs/results.md)" python3 scripts/plot_optimization.py
run "3 DOF: the optima under the day's conditions (docs/guide.md)" python3 scripts/conditions_table.py
run "6 DOF: the time-step study (docs/six_dof.md)" python3 scripts/six_dof_time_step.py
run "6 DOF: the ground runs (docs/six_dof.md)" python3 scripts/ground_runs.py
run "6 DOF: the crosswind limits (docs/six_dof.md)" python3 scripts/crosswind_limits.py
run "6 DOF: the thrust line and the modes (docs/six_dof.md)" python3 scripts/thrust_line.py
run "6 DOF: the figures (docs/six_dof.md)" python3 scripts/plot_six_dof.py
echo "wrote $report"
! grep -q "FAILED (exit" "$report"
