#!/usr/bin/env bash
# Starts (or stops) a single-node Slurm cluster on this machine: munged with a generated key, slurmctld and
# slurmd from ci/slurm/slurm.conf.in. Needs root and Debian's slurm-wlm and munge:
#   apt-get install -y slurm-wlm munge
#   scripts/slurm_local.sh start      # then: GYROLAB_SLURM_TESTS=1 cargo test --release --test slurm
#   scripts/slurm_local.sh stop
set -euo pipefail
cd "$(dirname "$0")/.."
STATE=/var/spool/gyrolab-slurm
CONF=/etc/slurm/slurm.conf

stop() {
    pkill -x slurmd 2>/dev/null || true
    pkill -x slurmctld 2>/dev/null || true
    pkill -x munged 2>/dev/null || true
    sleep 1
}

start() {
    stop
    # munge: a fresh key, owned by the daemon's user.
    mkdir -p /etc/munge /var/lib/munge /var/log/munge /run/munge
    if [ ! -s /etc/munge/munge.key ]; then
        dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key status=none
    fi
    chown -R munge:munge /etc/munge /var/lib/munge /var/log/munge /run/munge
    chmod 0700 /etc/munge && chmod 0400 /etc/munge/munge.key
    runuser -u munge -- /usr/sbin/munged
    munge -n | unmunge >/dev/null

    local host cpus
    host=$(hostname -s)
    cpus=$(nproc)
    mkdir -p "$STATE/ctld" "$STATE/d" /etc/slurm
    sed -e "s|@HOST@|$host|g" -e "s|@CPUS@|$cpus|g" -e "s|@STATE@|$STATE|g" ci/slurm/slurm.conf.in >"$CONF"
    # A clean controller state: no jobs of an earlier cluster.
    rm -rf "${STATE:?}/ctld/"*
    /usr/sbin/slurmctld -c
    /usr/sbin/slurmd
    for _ in $(seq 60); do
        if sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
            sinfo
            return 0
        fi
        sleep 1
    done
    echo "slurm_local.sh: the node did not come up; see $STATE/slurmctld.log and $STATE/slurmd.log" >&2
    sinfo >&2 || true
    tail -20 "$STATE/slurmctld.log" "$STATE/slurmd.log" >&2 || true
    return 1
}

case "${1:-}" in
    start) start ;;
    stop) stop ;;
    *) echo "usage: $0 start|stop" >&2; exit 2 ;;
esac
