#!/bin/sh
# A long fuzz campaign in the background, at the lowest priority, on a copy of the
# source (so editing the work tree does not change what runs):
#   sh fuzz/campaign.sh OUT_FOLDER SECONDS
# OUT_FOLDER/corpus grows from fuzz/corpus. Findings (an exception, a crashed rule,
# non-strict JSON, an input slower than 1 s) go to OUT_FOLDER/findings with their
# traceback or time, and the campaign goes on; libFuzzer is restarted on the corpus if
# it stops (its own timeout, 30 s, is for real hangs). OUT_FOLDER/rounds.txt has each
# round's count of executions; `sh fuzz/campaign.sh --count OUT_FOLDER` adds them up.
set -eu
if [ "$1" = "--count" ]; then
  awk '{n += $1} END {print n + 0}' "$2/rounds.txt"; exit 0
fi
out=$(realpath -m "$1"); seconds=${2:-3600}
here=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out/src" "$out/corpus" "$out/findings"
(cd "$here" && git archive HEAD | tar -x -C "$out/src")
cp -r "$here/fuzz/." "$out/src/fuzz/"
cp "$here"/fuzz/corpus/* "$out/corpus/"
cd "$out"
: > rounds.txt
end=$(( $(date +%s) + seconds ))
nohup sh -c '
  round=0
  while [ "$(date +%s)" -lt '"$end"' ]; do
    round=$((round + 1))
    left=$(( '"$end"' - $(date +%s) ))
    PYTHONPATH="'"$out"'/src" VHFUZZ_FINDINGS="'"$out"'/findings" nice -n 19 \
      "'"${PYTHON:-python3}"'" "'"$out"'/src/fuzz/pipeline.py" corpus -max_len=2048 -timeout=30 \
      -rss_limit_mb=3000 -max_total_time="$left" -print_final_stats=1 \
      -artifact_prefix=findings/ > log-$round.txt 2>&1 || true
    grep -a "stat::number_of_executed_units" log-$round.txt | awk "{print \$2}" >> rounds.txt
    grep -aq "stat::number_of_executed_units" log-$round.txt || \
      grep -aE "^#[0-9]+" log-$round.txt | tail -1 | sed "s/^#\([0-9]*\).*/\1/" >> rounds.txt
  done' > campaign.log 2>&1 &
echo $! > pid
