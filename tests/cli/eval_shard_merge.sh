#!/usr/bin/env bash
# eval_shard_merge.sh SACCADE WORKDIR AGENT GAMES SHARDS CAP [EXTRA...]: the same evaluation two
# ways — one run with --jobs 2 (games spread over two workers) and SHARDS runs with --jobs 1 joined
# by eval-merge — must give the same per-game lines, summary and JSON (results do not depend on how
# games are spread; timings aside). Leaves WORKDIR/shard_AGENT/{ref.json,s1.json,...} for the eval-merge error tests.
set -eu
saccade="$1"; work="$2"; agent="$3"; games="$4"; shards="$5"; cap="$6"; shift 6
dir="$work/shard_$agent"; rm -rf "$dir"; mkdir -p "$dir"
run() { timeout 900 "$saccade" eval --game rooftop --agent "$agent" --games "$games" --seed 3 --cap-m "$cap" "$@"; }
fail() { echo "FAIL: $*"; exit 1; }
run --jobs 2 --json "$dir/ref.json" "$@" >"$dir/ref.out" || fail "eval --jobs 2"
parts=()
for k in $(seq "$shards"); do
  run --shard "$k/$shards" --json "$dir/s$k.json" "$@" >"$dir/s$k.out" || fail "eval --shard $k/$shards"
  parts=("$dir/s$k.json" "${parts[@]}")  # reversed: the merge must not depend on file order
done
"$saccade" eval-merge "${parts[@]}" --json "$dir/merged.json" >"$dir/merged.out" || fail "eval-merge"
games_of() { grep -E '^seed ' "$@"; }
summary_of() { grep -E '^(games|deaths)' "$1"; }
[ "$(games_of "$dir/ref.out" | wc -l)" = "$games" ] || fail "expected $games games"
diff <(games_of "$dir/ref.out") <(for k in $(seq "$shards"); do games_of "$dir/s$k.out"; done) \
  || fail "the shards' games differ from the --jobs 2 run"
diff <(summary_of "$dir/ref.out") <(summary_of "$dir/merged.out") || fail "merged summary differs"
# agent_cpu_ms_mean is the run's own timing, not a result: eval-merge does not carry it.
diff <(jq 'del(.agent_cpu_ms_mean)' "$dir/ref.json") <(jq . "$dir/merged.json") || fail "the merged JSON differs from the unsharded run's"
echo "ok: $games games of $agent agree between --jobs 2 and $shards shards + eval-merge"
cat "$dir/ref.out"
