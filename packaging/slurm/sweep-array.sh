#!/usr/bin/env bash
# A koopman-cli sweep as a Slurm job array: one shard per array task, then one merge job that
# starts when every task succeeded (docs/cluster.md).
#
#   sweep-array.sh [--dry-run] --shards N --parts DIR [--report DIR] [--sbatch "ARGS"]
#                  -- SESSION SWEEP-OPTIONS...
#
# On a login node it submits `sbatch --array=1-N` of itself (each task runs
#   koopman-cli sweep SESSION SWEEP-OPTIONS... --shard $SLURM_ARRAY_TASK_ID/N --out DIR/part-I.json)
# and `sbatch --dependency=afterok:<array job>` of itself for
#   koopman-cli merge DIR/part-*.json [--report DIR]  (results.json, tables, figures).
# --dry-run (or KW_SLURM_DRY_RUN=1) submits nothing: it prints the two sbatch commands, runs
# the N shard commands here one after the other, then the merge. KW_CLI names the koopman-cli
# to run (default: koopman-cli on PATH); --sbatch passes options to both sbatch calls
# (e.g. "--partition=short --time=02:00:00 --cpus-per-task=4").
#SBATCH --job-name=koopman-sweep
#SBATCH --output=koopman-sweep-%A_%a.out
set -euo pipefail

cli=${KW_CLI:-koopman-cli}
dry_run=${KW_SLURM_DRY_RUN:-0}
role=submit shards="" parts="" report="" sbatch_args=""
die() { echo "sweep-array: $*" >&2; exit 2; }

while [[ $# -gt 0 ]]; do
    case "$1" in
        --dry-run) dry_run=1; shift ;;
        --shards) shards=${2:-}; shift 2 ;;
        --parts) parts=${2:-}; shift 2 ;;
        --report) report=${2:-}; shift 2 ;;
        --sbatch) sbatch_args=${2:-}; shift 2 ;;
        --role) role=${2:-}; shift 2 ;;      # set by the script itself for its jobs
        --) shift; break ;;
        *) die "unknown option '$1' (see the comment at the top of $0)" ;;
    esac
done
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || die "--shards N: a count >= 1, got '${shards}'"
[[ -n "$parts" ]] || die "--parts DIR is required (the folder of the shards' PART.json)"
[[ $# -ge 1 ]] || die "give the sweep after --: -- SESSION --bases ... --models ... --degrees ..."
sweep=("$@")

part_of() { echo "$parts/part-$1.json"; }

run_shard() { # the work of one array task
    local index=$1
    mkdir -p "$parts"
    "$cli" sweep "${sweep[@]}" --shard "$index/$shards" --out "$(part_of "$index")" --quiet
}

run_merge() {
    local files=()
    for ((i = 1; i <= shards; i++)); do files+=("$(part_of "$i")"); done
    if [[ -n "$report" ]]; then
        "$cli" merge "${files[@]}" --report "$report"
    else
        "$cli" merge "${files[@]}"
    fi
}

# The options this script gives itself in its jobs (what the user gave, minus --dry-run).
self=(--shards "$shards" --parts "$parts")
[[ -n "$report" ]] && self+=(--report "$report")

case "$role" in
    task)
        [[ -n "${SLURM_ARRAY_TASK_ID:-}" ]] || die "--role task runs inside a job array (SLURM_ARRAY_TASK_ID is not set)"
        run_shard "$SLURM_ARRAY_TASK_ID" ;;
    merge)
        run_merge ;;
    submit)
        # shellcheck disable=SC2206 # the sbatch options are words on purpose
        extra=($sbatch_args)
        array_cmd=(sbatch --parsable --array="1-$shards" "${extra[@]}" "$0" --role task "${self[@]}" -- "${sweep[@]}")
        if [[ "$dry_run" == 1 ]]; then
            echo "dry run: would submit: ${array_cmd[*]}"
            echo "dry run: would submit: sbatch --dependency=afterok:<array job> ${extra[*]} $0 --role merge ${self[*]} -- ${sweep[*]}"
            for ((i = 1; i <= shards; i++)); do
                echo "dry run: shard $i/$shards (SLURM_ARRAY_TASK_ID=$i)"
                SLURM_ARRAY_TASK_ID=$i run_shard "$i"
            done
            echo "dry run: merge"
            run_merge
            exit 0
        fi
        command -v sbatch >/dev/null || die "sbatch not found: run this on a Slurm login node, or use --dry-run"
        array_job=$("${array_cmd[@]}")
        array_job=${array_job%%;*} # --parsable prints "jobid[;cluster]"
        merge_job=$(sbatch --parsable --dependency="afterok:$array_job" "${extra[@]}" \
                        "$0" --role merge "${self[@]}" -- "${sweep[@]}")
        echo "submitted array job $array_job ($shards shards) and merge job ${merge_job%%;*}" ;;
    *)
        die "unknown --role '$role'" ;;
esac
