#!/bin/bash
# make train: every shipped model from nothing, with a progress line per step:
#   1. the NAO subject detector (HOG + SVM) from simulator renders      -> models/nao_detector.yaml
#   2. gesture and reaction datasets: record in the simulator, extract  -> results/datasets/<set>_seed<N>/
#   3. detectors (HyperNEAT + novelty search) and classifier (Rprop)    -> models/<set>/{detectors,classifier}.yaml
#   4. evaluation (stratified 5-fold over seeds, with baselines)        -> models/<set>/evaluation.json
# TRAIN_SETS (default "two two_reactions five five_reactions four ten"), TRAIN_SEED (1), GL_WORKERS (2),
# TRAIN_EVAL_SEEDS (1), TRAIN_FORCE (1: record the datasets again; 0: keep existing ones) tune it.
set -eo pipefail
source "$(dirname "$0")/env.sh"
set -u
seed=${TRAIN_SEED:-1}
workers=${GL_WORKERS:-2}
sets=${TRAIN_SETS:-"two two_reactions five five_reactions four ten"}
eval_seeds=${TRAIN_EVAL_SEEDS:-1}
t0=$(date +%s)
step() { echo "[train] $(date +%T) (+$(( $(date +%s) - t0 )) s) $*"; }

step "1/4 NAO subject detector from simulator renders"
rosrun gesture_learning train_nao_detector --out "$GL_ROOT/models/nao_detector.yaml" 2>&1 | grep -v "loop detected"

step "2/4 datasets: $sets"
specs=()
for set in $sets; do specs+=("$(echo "$set" | sed 's/_reactions$/:reactions/')"); done  # two_reactions -> two:reactions
SEED="$seed" FORCE="${TRAIN_FORCE:-1}" bash "$GL_ROOT/scripts/setup/make_datasets.sh" "${specs[@]}"

for set in $sets; do
  data="$GL_ROOT/results/datasets/${set}_seed${seed}"
  out="$GL_ROOT/models/$set"
  step "3/4 $set: evolving detectors and training the classifier on $data"
  rosrun gesture_learning evolve_detectors --data "$data" --out "$out" --seed "$seed" --workers "$workers" \
    2>&1 | grep -v "loop detected"
  step "4/4 $set: evaluating (kfold:5, $eval_seeds seeds, baselines)"
  rosrun gesture_learning evaluate_dataset --data "$data" --protocol kfold:5 --seeds "$eval_seeds" \
    --workers "$workers" --json "$out/evaluation.json" 2>&1 | grep -v "loop detected"
  rm -rf "$out/checkpoints"
done
step "done: models in $GL_ROOT/models"
