#!/bin/sh
# One fixed-length campaign per target, one core, one after the other:
#   fuzz/campaign.sh [SECONDS] [TARGET...]     (default 240 s, every target)
# Each target starts from seeds/<target> and the kept corpus/<target>, writes crashes to
# artifacts/<target>/, and ends by merging what it found into corpus/<target> (libFuzzer's
# -merge=1 keeps only inputs that add coverage). One line of figures per target goes to
# logs/summary.txt: executions, coverage (edges), features, corpus size, crashes.
set -e
cd "$(dirname "$0")"
seconds=${1:-240}
[ $# -gt 0 ] && shift
targets=${*:-"ssl_message vss_message ssl_log agent_datagram viewer_control agreement_toml vision_toml png_image camera_image recording"}
bin=target/x86_64-unknown-linux-gnu/release
mkdir -p logs
for t in $targets; do
    mkdir -p "corpus/$t" "corpus-work/$t" "artifacts/$t" "seeds/$t"
    cp -n seeds/"$t"/* corpus/"$t"/* "corpus-work/$t/" 2>/dev/null || true
    touch "logs/$t.start"
    "$bin/$t" "corpus-work/$t" -max_total_time="$seconds" -rss_limit_mb=2048 \
        -max_len=8192 -timeout=10 -print_final_stats=1 \
        -artifact_prefix="artifacts/$t/" > "logs/$t.log" 2>&1 || true
    "$bin/$t" -merge=1 "corpus/$t" "corpus-work/$t" > "logs/$t.merge.log" 2>&1 || true
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "logs/$t.log" | grep -o '[0-9]*$' || echo 0)
    cov=$(grep -o 'cov: [0-9]* ft: [0-9]*' "logs/$t.log" | tail -1)
    # Crashes found by this run (inputs of crashes fixed before move to regressions/).
    crashes=$(find "artifacts/$t" -type f -newer "logs/$t.start" | wc -l)
    kept=$(ls "corpus/$t" | wc -l)
    echo "$t seconds=$seconds execs=$execs $cov corpus=$kept crashes=$crashes" >> logs/summary.txt
done
