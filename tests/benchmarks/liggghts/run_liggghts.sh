#!/usr/bin/env bash
# Run the LIGGGHTS side of the die-compaction throughput benchmark.
#
# usage: run_liggghts.sh BED.data [STEPS [NPROC]]
#   STEPS  timed compression steps (default 2000)
#   NPROC  MPI ranks (default 1; 1 = plain serial run, no mpirun)
# environment (optional):
#   WARMUP=300        untimed steps before the timed stage
#   THERMO_EVERY=1000 thermo output interval
#   LIGGGHTS=liggghts binary;  MPIRUN=mpirun launcher
#   KEEP_DIR=/path    run in (and keep) this directory instead of a temp dir
#
# Prints one machine-readable line on stdout:
#   liggghts particles=N steps=S procs=P seconds=X particle_steps_per_s=Y \
#            neighbor_pairs=K pair_updates_per_s=Z contacts_pp=C contact_updates_per_s=W neigh_builds=B
# (neighbor_pairs: LIGGGHTS "Total # of neighbors" at the end of the timed
#  stage; contacts_pp: particle-particle contacts counted by compute contact/atom
#  right after the timed stage; neigh_builds: neighbour-list rebuilds during
#  the timed stage.)  Everything else goes to stderr / the log.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [ $# -lt 1 ]; then
    sed -n '2,20p' "$0" >&2
    exit 2
fi
bed="$(readlink -f "$1")"
steps="${2:-2000}"
nproc="${3:-1}"
warmup="${WARMUP:-300}"
thermo_every="${THERMO_EVERY:-1000}"
lmp="${LIGGGHTS:-liggghts}"
mpirun_bin="${MPIRUN:-mpirun}"

[ -r "$bed" ] || { echo "run_liggghts.sh: cannot read $bed" >&2; exit 1; }

# punch start height = max(z + d/2) over the bed; box top with 2 mm headroom
read -r natoms ztop < <(awk '
    / atoms *$/ && !n { n = $1 }
    /^ *Atoms/ { inatoms = 1; next }
    inatoms && /^[ \t]*[A-Za-z]/ { inatoms = 0 }
    inatoms && NF >= 7 { t = $7 + 0.5 * $3; if (cnt == 0 || t > zmax) zmax = t; cnt++ }
    END { printf "%d %.12g\n", n, zmax }' "$bed")
zhi="$(awk -v z="$ztop" 'BEGIN { printf "%.12g", z + 0.002 }')"

if [ -n "${KEEP_DIR:-}" ]; then
    work="$KEEP_DIR"; mkdir -p "$work"
else
    work="$(mktemp -d /tmp/liggghts_bench.XXXXXX)"
    trap 'rm -rf "$work"' EXIT
fi

args=(-in "$here/in.compress" -log "$work/log.liggghts" -screen "$work/screen.txt" -nocite
      -var bed "$bed" -var steps "$steps" -var warmup "$warmup"
      -var ztop "$ztop" -var zhi "$zhi" -var stl "$here/punch.stl"
      -var thermo_every "$thermo_every")

cd "$work"
echo "run_liggghts.sh: N=$natoms ztop=$ztop m, warmup=$warmup, timed=$steps, nproc=$nproc, dir=$work" >&2
status=0
if [ "$nproc" -eq 1 ]; then
    "$lmp" "${args[@]}" >/dev/null 2>"$work/stderr.txt" || status=$?
else
    command -v "$mpirun_bin" >/dev/null || { echo "run_liggghts.sh: $mpirun_bin not found" >&2; exit 1; }
    "$mpirun_bin" --allow-run-as-root -np "$nproc" "$lmp" "${args[@]}" >/dev/null 2>"$work/stderr.txt" || status=$?
fi
if [ "$status" -ne 0 ] || ! grep -q '^BENCH_CONTACTS' "$work/log.liggghts"; then
    echo "run_liggghts.sh: liggghts failed (exit $status); tail of log:" >&2
    tail -n 30 "$work/log.liggghts" >&2 || true
    cat "$work/stderr.txt" >&2 || true
    exit 1
fi

# the "Loop time" line and "Total # of neighbors" of the timed stage
awk -v steps="$steps" '
    /^BENCH_STAGE timed/ { timed = 1; next }
    /^BENCH_STAGE done/  { timed = 0 }
    timed && /^Loop time of/ {
        # Loop time of X on P procs for S steps with N atoms
        secs = $4; procs = $6; nst = $9; nat = $12 }
    timed && /^Total # of neighbors/ { neigh = $NF }
    timed && /^Neighbor list builds/ { builds = $NF }
    /^BENCH_CONTACTS/ { split($2, a, "="); pp = a[2] }
    END {
        if (secs == "") { print "run_liggghts.sh: no timed Loop time line" > "/dev/stderr"; exit 1 }
        ps = nat * nst / secs
        printf "liggghts particles=%d steps=%d procs=%d seconds=%.6g particle_steps_per_s=%.6g", nat, nst, procs, secs, ps
        if (neigh != "") printf " neighbor_pairs=%d pair_updates_per_s=%.6g", neigh, neigh * nst / secs
        if (pp != "")    printf " contacts_pp=%d contact_updates_per_s=%.6g", pp, pp * nst / secs
        if (builds != "") printf " neigh_builds=%d", builds
        printf "\n"
    }' "$work/log.liggghts"
