#!/bin/bash
# Records and extracts every simulated gesture dataset (used by `make train`); docs/RECOGNITION.md has the timings.
#   scripts/setup/make_datasets.sh [NAME ...]     default: two four ten two_reactions five_reactions
# NAME is a gesture set (its gestures performed by the demonstrator, seen by the learner) or <set>_reactions (the
# set's reactions performed by the learner, seen by the demonstrator): the names of the models trained on them.
# Environment: SEED (1), TRIALS (20), OUT (results/datasets), BAGS (results/bags), KEEP_BAGS (0), RTF (2),
#              SEGMENTATION (motion), FORCE (0: a dataset folder that already has labels.csv is kept),
#              SEEDS ("": one recording at SEED; "101 102 103": one recording of TRIALS per seed, i.e. per lighting
#              and colour randomisation, all extracted into one dataset <set>[_reactions]_seeds<first>-<last>),
#              PRINT_DIRS (1: only print each spec's dataset folder, the one naming rule train.sh relies on),
#              FIRST_START (8: simulated s of the first execution) and FROM (5: simulated s of the first image
#              extracted): both fixed, two recordings of the same seed give the same dataset (docs/RECOGNITION.md).
# Each dataset: roslaunch record_gestures.launch -> bag, extract_dataset -> OUT/<set>[_reactions]_seed<SEED>/,
# dtw_baseline (leave-one-out) -> dtw_baseline.txt in the folder; the bag is deleted unless KEEP_BAGS=1.
# One recording at a time, on a master of its own (a free port), so it can run beside other ROS work.
set -eo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$GL_ROOT"
SEED=${SEED:-1}; TRIALS=${TRIALS:-20}; OUT=${OUT:-results/datasets}; BAGS=${BAGS:-results/bags}
KEEP_BAGS=${KEEP_BAGS:-0}; RTF=${RTF:-2}; SEGMENTATION=${SEGMENTATION:-motion}; FORCE=${FORCE:-0}
FIRST_START=${FIRST_START:-8}; FROM=${FROM:-5}
SPECS=("$@"); [ ${#SPECS[@]} -eq 0 ] && SPECS=(two four ten two_reactions five_reactions)
read -r -a seeds <<< "${SEEDS:-$SEED}"
suffix="seed${seeds[0]}"; [ ${#seeds[@]} -gt 1 ] && suffix="seeds${seeds[0]}-${seeds[-1]}"
[ "${PRINT_DIRS:-0}" = 1 ] || mkdir -p "$OUT" "$BAGS"
BIN="$GL_WS/devel/lib/gesture_learning"
[ -x "$BIN/extract_dataset" ] || { echo "[datasets] $BIN/extract_dataset missing: run make build" >&2; exit 1; }

port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://127.0.0.1:$port"
t_all=$(date +%s)
for spec in "${SPECS[@]}"; do
  set_name=${spec%_reactions}; perform=gestures; [ "$set_name" != "$spec" ] && perform=reactions
  case "$perform" in
    gestures) performer=demonstrator; observer=learner; name="${set_name}_${suffix}";;
    reactions) performer=learner; observer=demonstrator; name="${set_name}_reactions_${suffix}";;
  esac
  [ -f "config/gesture_sets/$set_name.yaml" ] || { echo "[datasets] no gesture set config/gesture_sets/$set_name.yaml" >&2; exit 2; }
  dir="$OUT/$name"
  [ "${PRINT_DIRS:-0}" = 1 ] && { realpath -m "$dir"; continue; }
  if [ -f "$dir/labels.csv" ] && [ "$FORCE" != 1 ]; then
    echo "[datasets] $name: $dir exists, kept (FORCE=1 to redo)"; continue
  fi
  t0=$(date +%s)
  bags=(); bag_args=()
  for seed in "${seeds[@]}"; do
    bag="$BAGS/${name}_s${seed}.bag"
    echo "[datasets] $name: recording $set_name $perform, $TRIALS trials, seed $seed (RTF $RTF) -> $bag"
    roslaunch -p "$port" gesture_learning record_gestures.launch gesture_set:="$set_name" perform:="$perform" \
      trials:="$TRIALS" seed:="$seed" randomise:=true real_time_factor:="$RTF" first_start:="$FIRST_START" \
      bag:="$(realpath -m "$bag")" 2>&1 | grep --line-buffered -E "performer: \[|performer: done|WARN|ERROR|FATAL" || true
    [ -f "$bag" ] || { echo "[datasets] $name: recording wrote no bag ($bag)" >&2; exit 1; }
    bags+=("$bag"); bag_args+=(--bag "$bag")
  done
  t1=$(date +%s)
  echo "[datasets] $name: recorded $(du -ch "${bags[@]}" | tail -1 | cut -f1) in $((t1 - t0)) s; extracting ($SEGMENTATION segmentation)"
  rm -rf "$dir"
  "$BIN/extract_dataset" "${bag_args[@]}" --out "$dir" --segmentation "$SEGMENTATION" \
    --camera "/$observer/camera/image_raw" --performer "$performer" --from "$FROM"
  t2=$(date +%s)
  # A loaded machine makes the recorder (another process) fall behind and drop messages: say so, loudly.
  missing=$(sed -n 's/^images_missing: *//p' "$dir/extraction.yaml")
  [ "${missing:-0}" = 0 ] || echo "[datasets] WARNING $name: $missing images missing from the recording (the recorder fell behind: machine loaded?)"
  "$BIN/dtw_baseline" "$dir" --quiet | tee "$dir/dtw_baseline.txt"
  t3=$(date +%s)
  echo "[datasets] $name: record $((t1 - t0)) s, extract $((t2 - t1)) s, dtw $((t3 - t2)) s; $(du -sh "$dir" | cut -f1) in $dir"
  [ "$KEEP_BAGS" = 1 ] || rm -f "${bags[@]}"
done
[ "${PRINT_DIRS:-0}" = 1 ] || echo "[datasets] all done in $(( $(date +%s) - t_all )) s"
