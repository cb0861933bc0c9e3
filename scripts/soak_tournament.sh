#!/bin/sh
# Soak (docs/robustness.md): thousands of games in one tournament process, one core,
# its resident memory sampled every 10 s from /proc.
#   scripts/soak_tournament.sh [GAMES] [DURATION_S] [EXTRA TOURNAMENT FLAGS...]
# Prints "elapsed_s rss_kB" lines, then the standings.
set -e
games=${1:-2000}
duration=${2:-20}
[ $# -gt 0 ] && shift
[ $# -gt 0 ] && shift
bin=${BIN:-target/release/robosoccer}
out=$(mktemp)
RAYON_NUM_THREADS=1 "$bin" tournament --home cmunited --away chaser --games "$games" \
    --duration "$duration" --jobs 1 "$@" > "$out" 2>/dev/null &
pid=$!
start=$(date +%s)
while kill -0 "$pid" 2>/dev/null; do
    rss=$(awk '/VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
    [ -n "$rss" ] && echo "$(( $(date +%s) - start )) $rss"
    sleep 10
done
wait "$pid"
cat "$out"
rm -f "$out"
