#!/usr/bin/env bash
# Regenerates the airfoil polars in assets/airfoils/ with XFOIL (Debian package `xfoil`, run under `xvfb-run`
# because XFOIL opens an X display even in batch mode).
#
# Each polar is computed at a (Reynolds, Mach) pair that the section really meets: for a chord c at sea level,
# Re = rho a M c / mu, so the main rotor's blades (c = 0.20 m) sweep Re = 4.65e6 M and the propeller's (c = 0.10 m)
# Re = 2.33e6 M. XFOIL's Karman-Tsien correction covers the Mach numbers up to about 0.6.
# Usage: scripts/make_polars.sh   (from the repository root; needs ../shared/data/airfoils/naca-8h12.dat)
set -euo pipefail
cd "$(dirname "$0")/.."
out=assets/airfoils
coords=../shared/data/airfoils/naca-8h12.dat
command -v xfoil >/dev/null || { echo "xfoil not found: apt-get install xfoil xvfb" >&2; exit 1; }

# name load-command "Re:Mach ..."
run_polar() {
  local name=$1 load=$2 re=$3 mach=$4
  local file="$out/${name}_re${re}_m${mach}.pol"
  rm -f "$file"
  # Two sweeps from 0 deg, each from a fresh boundary layer, so the stalled end of one cannot spoil the other.
  # XFOIL can loop for ever on a hard post-stall point: the polar keeps what converged before the time-out.
  timeout 120 xvfb-run -a xfoil >/dev/null 2>&1 <<CMDS || true
$load
PANE
OPER
VISC $re
MACH $mach
ITER 250
PACC
$file

ASEQ 0 22 0.5
INIT
ASEQ -0.5 -22 0.5
PACC

QUIT
CMDS
  [ -s "$file" ] || { echo "XFOIL wrote no polar for $name Re=$re M=$mach" >&2; exit 1; }
  echo "$file: $(grep -c -E '^ +-?[0-9]' "$file") points"
}

only=${1:-all}
[ "$only" = naca0012 ] || for pair in 3.0e5:0.06 6.0e5:0.13 1.0e6:0.21 1.5e6:0.32 2.0e6:0.43 2.5e6:0.54; do
  run_polar naca8h12 "LOAD $coords" "${pair%%:*}" "${pair##*:}"
done
for pair in 2.5e5:0.11 5.0e5:0.21 1.0e6:0.43 1.4e6:0.60; do
  run_polar naca0012 "NACA 0012" "${pair%%:*}" "${pair##*:}"
done
