#!/bin/sh
# A long fuzz campaign in the background, on a copy of the source (so editing the work
# tree does not change what runs):
#   sh fuzz/campaign.sh OUT_FOLDER SECONDS [JOBS]
# OUT_FOLDER/corpus grows from fuzz/corpus. Findings (an exception, a crashed rule,
# non-strict JSON, an input slower than 1 s) go to OUT_FOLDER/findings with their
# traceback or time, and the campaign goes on; libFuzzer is restarted on the corpus if
# it stops (its own timeout, 30 s, is for real hangs). Job 1 runs at `nice -n 10` (it
# gets CPU, but other work on the machine goes first); further jobs (JOBS > 1) run at
# `nice -n 19`, i.e. on idle CPU only, and share the corpus (libFuzzer reloads it).
# NICE=N sets job 1's level instead (as root, a negative N lets the campaign go first).
# Each round of job J logs to OUT_FOLDER/log-J-ROUND.txt;
# `sh fuzz/campaign.sh --count OUT_FOLDER` adds up the executions of every round,
# finished (libFuzzer's final count) or running (its last status line).
set -eu
if [ "$1" = "--count" ]; then
  total=0
  for log in "$2"/log-*.txt; do
    [ -e "$log" ] || continue
    n=$(grep -a "stat::number_of_executed_units" "$log" | awk '{print $2}' | tail -1)
    [ -n "$n" ] || n=$(grep -aE "^#[0-9]+" "$log" | tail -1 | sed "s/^#\([0-9]*\).*/\1/")
    total=$((total + ${n:-0}))
  done
  echo "$total"; exit 0
fi
# the interpreter's folder goes first on PATH: libFuzzer's -merge re-runs pipeline.py by its
# shebang (`env python3`), which must find the interpreter that has atheris
pydir=$(dirname "$(command -v "${PYTHON:-python3}")")
out=$(realpath -m "$1"); seconds=${2:-3600}; jobs=${3:-1}
here=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out/src" "$out/corpus" "$out/findings"
(cd "$here" && git archive HEAD | tar -x -C "$out/src")
cp -r "$here/fuzz/." "$out/src/fuzz/"
cp "$here"/fuzz/corpus/* "$out/corpus/"
# SEED_FROM=FOLDER: start from an earlier campaign's corpus as well
if [ -n "${SEED_FROM:-}" ]; then cp "$SEED_FROM"/* "$out/corpus/"; fi
cd "$out"
end=$(( $(date +%s) + seconds ))
job=1
while [ "$job" -le "$jobs" ]; do
  level=${NICE:-10}; [ "$job" -gt 1 ] && level=19
  nohup sh -c '
    round=0
    while [ "$(date +%s)" -lt '"$end"' ]; do
      round=$((round + 1))
      left=$(( '"$end"' - $(date +%s) ))
      log=log-'"$job"'-$round.txt
      PATH="'"$pydir"'":$PATH PYTHONPATH="'"$out"'/src" VHFUZZ_FINDINGS="'"$out"'/findings" nice -n '"$level"' \
        "'"$pydir"'/python3" "'"$out"'/src/fuzz/pipeline.py" corpus -max_len=4096 -timeout=30 \
        -rss_limit_mb=3000 -max_total_time="$left" -print_final_stats=1 \
        -artifact_prefix=findings/ > $log 2>&1 || true
    done' > campaign-$job.log 2>&1 &
  echo $! > pid-$job
  job=$((job + 1))
done
