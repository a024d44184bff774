#!/usr/bin/env bash
# Regenerates the generated parts of docs/results.md and the figures in docs/img from the
# code, with the `antiswing eval` commands that docs/results.md names:
#   - section 2: the evaluation table (hover_push_wind, five settings, seeds 0-19) and the
#     three figures (seed 0): flights of the composed graph deploy/graphs/sim.yaml (lockstep);
#   - section 4: the table of the check variants (config/controller/checks, seeds 0-4);
#   - section 0: the envelope report (config/envelope/eval.yaml, all 200 cases, every
#     shipped setting), the Table 3.1 reproduction (hover_push_wind, seeds 0-9) and the
#     attitude-bandwidth comparison (the same 60 cases, anti_swing and four check variants); the
#     delay corner (config/envelope/corners.yaml, 8 cases, every tuned setting); the searches
#     re-run on today's code (config/controller/checks/rt_*) on the same 60 cases and Table 3.1;
#     the anti_swing searches with corners (config/controller/checks/ct*_anti_swing) likewise;
#     the robust term at the envelope's edges (checks/as_no_robust_term against anti_swing and
#     anti_swing_linear: all 200 cases, the 24 cases of tune_corners.yaml, Table 3.1), with two
#     larger caps (checks/as_rho0_5, as_rho9_65), and the same sweep and the LQR on the
#     tuning envelope measured as the evaluation envelope is (config/envelope/tune_check.yaml);
#   - section 0, "Linear margins" (blocks margins, zyaw): `antiswing margins` of the shipped
#     anti_swing's linear part and of checks/as_searched over the corners of eval.yaml (without
#     and with two control periods of hops), of margins_nominal.yaml and at two cases as points;
#     checks/as_searched on all 200 evaluation cases and on tune_check.yaml;
#   - section 0, "Swing schedule" (block schedule): margins by cable of anti_swing (its swing and
#     lateral gains read at the estimated cable length), of checks/as_margin_table (the lateral
#     rows before the schedule search), of checks/as_swing_schedule (the swing gains only) and of
#     checks/as_fixed_swing (the fixed pair), over eval.yaml and margins_nominal.yaml; the three
#     checks on the 200 evaluation and tuning cases; the schedule search of the shipped rows;
#   - docs/img/recording_*.png (docs/recording.md): `antiswing plot` on an eval flight's MCAP.
# Only the text between the marker comments `<!-- generated:NAME -->` and
# `<!-- /generated:NAME -->` is rewritten; the rest of docs/results.md is prose and tables
# of history (tuning rounds, rate sweep, benchmarks) that this script does not touch.
#
#   deploy/reproduce.sh [--short] [--bin DIR] [--out DIR]
#     --short    2 seeds, 4 s runs (checks: 1 seed, 3 s; envelope: the first 2 cases of
#                config/envelope/eval_short.yaml, the same draws flown shorter), and docs/ is NOT changed: the
#                rewritten results.md and figures go to OUT/docs/; checks that every block
#                was replaced and nothing outside the markers changed. CTest runs this
#                (test `reproduce_short`), so a change that breaks the pipeline fails.
#     --bin DIR  where `antiswing` is (default build/default/bin)
#     --out DIR  run directory (default runs/reproduce)
# Exits non-zero if a command fails or a marker is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

short=0
bin=build/default/bin
out=runs/reproduce
while [[ $# -gt 0 ]]; do
  case "$1" in
    --short) short=1 ;;
    --bin) bin="$2"; shift ;;
    --out) out="$2"; shift ;;
    -h | --help) sed -n '2,33p' "$0"; exit 0 ;;
    *) echo "reproduce: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
tool="$bin/antiswing"
[[ -x "$tool" ]] || { echo "reproduce: $tool not found (build first: ./deploy/setup.sh)" >&2; exit 2; }

eval_args=(--seeds 20)
checks_args=(--seeds 5)
table31_args=(--seeds 10)
# The envelope evals fly $jobs cases at once (--jobs: the same figures for any number).
jobs=$(nproc 2> /dev/null || echo 1)
envelope_args=(--envelope config/envelope/eval.yaml --cases 60 --jobs "$jobs")
# The envelope report itself flies every case of eval.yaml (200); the comparisons fly the first 60.
envelope_all_args=(--envelope config/envelope/eval.yaml --cases 200 --jobs "$jobs")
corners_args=(--envelope config/envelope/corners.yaml --cases 8 --jobs "$jobs")
tune_corners_args=(--envelope config/envelope/tune_corners.yaml --cases 24 --jobs "$jobs")
tune_check_args=(--envelope config/envelope/tune_check.yaml --cases 200 --jobs "$jobs")
margins_args=(--cable-points 4)
margins_nominal_args=(--cable-points 7)
schedule_margins_args=(--cable-points 7)
# The shipped table's lateral rows, searched from the table shipped before them (docs/eval.md,
# "Schedule search"): this run prints the rows anti_swing.yaml carries.
schedule_search_args=(--controller checks/as_margin_table --kp-min 1.9 --jobs "$jobs")
if ((short)); then
  schedule_search_args=(--controller checks/as_margin_table --kp-min 1.9 --cable 0.6 --plants 2 --budget 10)
  margins_args=(--cable-points 1)
  margins_nominal_args=(--cable-points 1)
  schedule_margins_args=(--cable-points 1)
  eval_args=(--seeds 2 --duration 4)
  checks_args=(--seeds 1 --duration 3)
  table31_args=(--seeds 1 --duration 4)
  envelope_args=(--envelope config/envelope/eval_short.yaml --cases 2 --jobs "$jobs")
  envelope_all_args=("${envelope_args[@]}")
  corners_args=(--envelope config/envelope/corners.yaml --cases 1 --jobs "$jobs")
  tune_corners_args=(--envelope config/envelope/tune_corners.yaml --cases 1 --jobs "$jobs")
  tune_check_args=(--envelope config/envelope/tune_check.yaml --cases 1 --jobs "$jobs")
fi
# Every shipped setting, in the order of the section 0 tables.
section0_controllers=(--controller anti_swing --controller anti_swing_linear --controller anti_swing_no_gamma
  --controller anti_swing_thesis_read --controller anti_swing_thesis --controller adaptive_baseline
  --controller pid --controller lqr)
rm -rf "$out"
mkdir -p "$out"

# Section 2 (the commands are the ones docs/results.md shows): flights of the composed graph.
"$tool" --log-level warn eval --scenario config/scenarios/hover_push_wind.yaml --controller anti_swing \
  --controller anti_swing_thesis --controller anti_swing_no_gamma --controller adaptive_baseline \
  --controller pid "${eval_args[@]}" --graph deploy/graphs/sim.yaml --out "$out/eval" > /dev/null
# Section 4.
"$tool" --log-level warn eval --scenario config/scenarios/hover_push_wind.yaml --config-dir config/controller/checks \
  --controller thesis_ff --controller thesis_ff_nominal --controller thesis_ff_nominal_norobust \
  --controller as_rad --controller as_plus --controller as_noswing --controller as_beta3 \
  --controller as_norobust --controller round1_anti_swing --controller round1_adaptive_baseline \
  --controller round1_pid --controller pid_swing_rate_plus --controller pid_swing_rate_minus \
  "${checks_args[@]}" --out "$out/checks" --no-plots > /dev/null
# Section 0: the envelope report and the Table 3.1 reproduction with every shipped setting.
"$tool" --log-level warn eval "${envelope_all_args[@]}" "${section0_controllers[@]}" --out "$out/envelope" > /dev/null
"$tool" --log-level warn eval --scenario config/scenarios/hover_push_wind.yaml "${section0_controllers[@]}" \
  "${table31_args[@]}" --out "$out/table31" --no-plots > /dev/null
# Section 0, "The structures compared" (block bandwidth): the shipped anti_swing (inner attitude loop,
# Gamma_u of either sign) against the structures before it (config/controller/checks): the inner
# loop with Gamma_u > 0, the previous round's thesis_rows setting, and two variants of it with a
# faster attitude row and swing feedback of the damping sign.
"$tool" --log-level warn eval "${envelope_args[@]}" --controller anti_swing --controller checks/as_inner_lag \
  --controller checks/as_rows_r4 --controller checks/as_att6 --controller checks/as_att10 \
  --out "$out/bandwidth" > /dev/null
# Section 0, "The searches re-run" (blocks retuned, retuned31): the four searches re-run on the code of
# the previous round (config/controller/checks/rt_*), against the shipped settings, on the envelope and on Table 3.1.
"$tool" --log-level warn eval "${envelope_args[@]}" --controller anti_swing --controller checks/rt_anti_swing \
  --controller adaptive_baseline --controller checks/rt_adaptive_baseline --controller pid --controller checks/rt_pid \
  --controller lqr --controller checks/rt_lqr --out "$out/retuned" > /dev/null
"$tool" --log-level warn eval --scenario config/scenarios/hover_push_wind.yaml --controller checks/rt_anti_swing \
  --controller checks/rt_adaptive_baseline --controller checks/rt_pid --controller checks/rt_lqr \
  "${table31_args[@]}" --out "$out/retuned31" --no-plots > /dev/null
# Section 0, "The searches with corners" (blocks cornered, cornered31): the anti_swing searches on the
# tuning envelope with delay and swing corners (config/controller/checks/ct*: two from tune_init, one from the
# shipped gains), against the shipped anti_swing and the LQR, on the envelope and on Table 3.1.
cornered_controllers=(--controller anti_swing --controller checks/ct1_anti_swing --controller checks/ct2_anti_swing
  --controller checks/ct3_anti_swing --controller lqr)
"$tool" --log-level warn eval "${envelope_args[@]}" "${cornered_controllers[@]}" --out "$out/cornered" > /dev/null
"$tool" --log-level warn eval --scenario config/scenarios/hover_push_wind.yaml "${cornered_controllers[@]}" \
  "${table31_args[@]}" --out "$out/cornered31" --no-plots > /dev/null
# Section 0, "The robust term at the envelope's edges" (blocks robust, robust_tune, robust31): the shipped
# anti_swing against the same gains with the robust term's amplitude capped at 1e-6 (checks/as_no_robust_term)
# and against anti_swing_linear, on all 200 evaluation cases, on the 24 cases of the tuning envelope with corners,
# and on Table 3.1; with two larger caps (checks/as_rho0_5, checks/as_rho9_65: the cap shipped until
# 2026-12-22 noon; anti_swing's is 0.1).
robust_controllers=(--controller anti_swing --controller checks/as_rho0_5 --controller checks/as_rho9_65
  --controller checks/as_no_robust_term --controller anti_swing_linear)
"$tool" --log-level warn eval "${envelope_all_args[@]}" "${robust_controllers[@]}" --out "$out/robust" > /dev/null
"$tool" --log-level warn eval "${tune_corners_args[@]}" "${robust_controllers[@]}" --out "$out/robust_tune" > /dev/null
"$tool" --log-level warn eval --scenario config/scenarios/hover_push_wind.yaml "${robust_controllers[@]}" \
  "${table31_args[@]}" --out "$out/robust31" --no-plots > /dev/null
# Section 0, "The robust term's amplitude on the tuning side" (block robust_sweep): the same caps and the LQR on
# tune.yaml's first 200 cases flown 20 s after the last disturbance (config/envelope/tune_check.yaml).
"$tool" --log-level warn eval "${tune_check_args[@]}" "${robust_controllers[@]}" --controller lqr \
  --out "$out/robust_sweep" > /dev/null
# Section 0, "The delay corner" (block corners): every tuned setting at the slow, late, light end
# of the evaluation envelope's ranges.
"$tool" --log-level warn eval "${corners_args[@]}" --controller anti_swing --controller anti_swing_linear \
  --controller adaptive_baseline --controller pid --controller lqr --out "$out/corners" > /dev/null

# Section 0, "Linear margins" (block margins): the linear part of anti_swing and of the gains shipped
# until 2026-12-22 (checks/as_searched) over the corners of eval.yaml, of margins_nominal.yaml and at
# two evaluation cases as points; (block zyaw) checks/as_searched on the evaluation and the tuning cases
# (anti_swing's rows on the same cases are those of the blocks envelope and robust_sweep).
margins_run() {  # [-1 | -t] ARGS...: the command as shown, then its output from the law's table
  local from='/^| axis |/,$p'  # -t: from the loop table on; -1: the loop table only
  if [[ "$1" == -1 ]]; then from='/^| loop | corners/,/^$/p'; shift; elif [[ "$1" == -t ]]; then from='/^| loop | corners/,$p'; shift; fi
  echo '```'
  echo "antiswing margins $*"
  echo '```'
  echo
  "$tool" --log-level warn margins "$@" | sed -n "$from"
  echo
}
{
  margins_run --controller anti_swing "${margins_args[@]}"
  margins_run -t --controller anti_swing --hops 2 "${margins_args[@]}"
  margins_run --controller checks/as_searched "${margins_args[@]}"
  margins_run -t --controller checks/as_searched --hops 2 "${margins_args[@]}"
  margins_run -t --controller anti_swing --envelope config/envelope/margins_nominal.yaml "${margins_nominal_args[@]}"
  for c in 7 48; do
    for h in 0 1; do
      margins_run -1 --controller anti_swing --envelope "config/envelope/margins_case$c.yaml" --cable-points 1 --hops "$h"
      margins_run -1 --controller checks/as_searched --envelope "config/envelope/margins_case$c.yaml" --cable-points 1 --hops "$h"
    done
  done
} > "$out/margins.md"
"$tool" --log-level warn eval "${envelope_all_args[@]}" --controller checks/as_searched --out "$out/zyaw_eval" > /dev/null
"$tool" --log-level warn eval "${tune_check_args[@]}" --controller checks/as_searched --out "$out/zyaw_tune" > /dev/null
{
  echo "Evaluation cases (\`antiswing eval --envelope config/envelope/eval.yaml --cases 200 --controller checks/as_searched\`; anti_swing: block envelope):"
  echo
  cat "$out/zyaw_eval/envelope.md"
  echo
  echo "Tuning cases (\`antiswing eval --envelope config/envelope/tune_check.yaml --cases 200 --controller checks/as_searched\`; anti_swing: block robust_sweep):"
  echo
  cat "$out/zyaw_tune/envelope.md"
} > "$out/zyaw.md"

# Section 0, "Swing schedule" (block schedule): the shipped anti_swing, whose swing and lateral gains
# are read at the online cable-length estimate (2.6'''), against checks/as_margin_table (lateral
# rows from the linear margins, shipped until 2026-12-22 afternoon), checks/as_swing_schedule (only
# the swing gains scheduled, shipped until 2026-12-22 noon) and checks/as_fixed_swing (the fixed
# pair, shipped until 2026-12-22 morning), and two candidates that did not ship (2026-12-25:
# checks/as_stiff_attitude, a stiffer inner attitude PD and b_hat x,y 0.5; checks/as_low_b_hat, b_hat
# x,y 0.5 alone): the schedule search that gave the shipped rows, margins
# by cable (the estimate held at each cable) over eval.yaml and margins_nominal.yaml, and the
# checks on the evaluation and the tuning cases (anti_swing's rows there are the blocks envelope
# and robust_sweep).
schedule_controllers=(--controller checks/as_margin_table --controller checks/as_swing_schedule
  --controller checks/as_fixed_swing --controller checks/as_stiff_attitude --controller checks/as_low_b_hat)
"$tool" --log-level warn eval "${envelope_all_args[@]}" "${schedule_controllers[@]}" --out "$out/schedule_eval" > /dev/null
"$tool" --log-level warn eval "${tune_check_args[@]}" "${schedule_controllers[@]}" --out "$out/schedule_tune" > /dev/null
{
  echo '```'
  echo "antiswing schedule-search ${schedule_search_args[*]}"
  echo '```'
  echo
  "$tool" --log-level warn schedule-search "${schedule_search_args[@]}"
  echo
  for e in eval margins_nominal; do
    for c in anti_swing checks/as_margin_table checks/as_swing_schedule checks/as_fixed_swing checks/as_stiff_attitude; do
      margins_run -t --controller "$c" --envelope "config/envelope/$e.yaml" "${schedule_margins_args[@]}"
    done
  done
  echo "Evaluation cases (\`antiswing eval --envelope config/envelope/eval.yaml --cases 200 ${schedule_controllers[*]}\`; anti_swing: block envelope):"
  echo
  cat "$out/schedule_eval/envelope.md"
  echo
  echo "Tuning cases (\`antiswing eval --envelope config/envelope/tune_check.yaml --cases 200 ${schedule_controllers[*]}\`; anti_swing: block robust_sweep):"
  echo
  cat "$out/schedule_tune/envelope.md"
} > "$out/schedule.md"

docs_out=docs
if ((short)); then
  docs_out="$out/docs"
  mkdir -p "$docs_out/img"
fi
results_in=docs/results.md
results_new="$out/results.md.new"

# docs/recording.md: the figures `antiswing plot` draws from a recording alone, here the MCAP of
# one composed-graph flight of hover_push_wind (anti_swing, seed 0).
rec_args=(--seeds 1)
((short)) && rec_args=(--seeds 1 --duration 4)
"$tool" --log-level error eval --scenario config/scenarios/hover_push_wind.yaml --controller anti_swing \
  "${rec_args[@]}" --mcap --no-plots --out "$out/recording" > /dev/null
"$tool" plot "$out/recording/mcap/anti_swing/seed_0.mcap" --out "$out/recording/plots" > /dev/null
for f in position_error attitude_error swing_angles safety_state; do
  cp "$out/recording/plots/$f.png" "$docs_out/img/recording_$f.png"
done

# replace_block NAME FILE: the lines between the NAME markers of $results_new become FILE.
replace_block() {
  local name="$1" file="$2" begin="<!-- generated:$1 -->" end="<!-- /generated:$1 -->"
  if ! grep -qxF "$begin" "$results_new" || ! grep -qxF "$end" "$results_new"; then
    echo "reproduce: docs/results.md has no block $begin ... $end" >&2
    exit 1
  fi
  awk -v begin="$begin" -v end="$end" -v file="$file" '
    $0 == begin { print; while ((getline line < file) > 0) print line; skip = 1; next }
    $0 == end { skip = 0 }
    !skip { print }' "$results_new" > "$results_new.tmp"
  mv "$results_new.tmp" "$results_new"
}

cp "$results_in" "$results_new"
replace_block eval "$out/eval/table.md"
replace_block checks "$out/checks/table.md"
replace_block envelope "$out/envelope/envelope.md"
replace_block table31 "$out/table31/table.md"
replace_block bandwidth "$out/bandwidth/envelope.md"
replace_block corners "$out/corners/envelope.md"
replace_block retuned "$out/retuned/envelope.md"
replace_block retuned31 "$out/retuned31/table.md"
replace_block cornered "$out/cornered/envelope.md"
replace_block cornered31 "$out/cornered31/table.md"
replace_block robust "$out/robust/envelope.md"
replace_block robust_tune "$out/robust_tune/envelope.md"
replace_block robust31 "$out/robust31/table.md"
replace_block robust_sweep "$out/robust_sweep/envelope.md"
replace_block margins "$out/margins.md"
replace_block zyaw "$out/zyaw.md"
replace_block schedule "$out/schedule.md"

# Outside the markers nothing may change.
strip() { awk '/^<!-- generated:/ { skip = 1; next } /^<!-- \/generated:/ { skip = 0; next } !skip' "$1"; }
if ! diff <(strip "$results_in") <(strip "$results_new") > /dev/null; then
  echo "reproduce: text outside the generated blocks changed (bug in this script)" >&2
  exit 1
fi

cp "$results_new" "$docs_out/results.md"
for png in position_error.png attitude_error.png swing_angles.png; do
  if [[ -f "$out/eval/$png" ]]; then
    cp "$out/eval/$png" "$docs_out/img/$png"
  else
    echo "reproduce: $out/eval/$png missing (is gnuplot installed?); figures not updated" >&2
    ((short)) || exit 1
  fi
done
for block in eval checks envelope table31 bandwidth corners retuned retuned31 cornered cornered31 robust robust_tune robust31 robust_sweep margins zyaw schedule; do
  grep -qxF "<!-- generated:$block -->" "$docs_out/results.md" || { echo "reproduce: lost block $block" >&2; exit 1; }
done
grep -q '^| anti_swing |' "$docs_out/results.md" || { echo "reproduce: no anti_swing row in the eval table" >&2; exit 1; }
echo "reproduce: wrote $docs_out/results.md and $docs_out/img/ from $out"
