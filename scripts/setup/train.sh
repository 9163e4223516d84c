#!/bin/bash
# make train: every shipped model from nothing, with a progress line per step:
#   1. the NAO subject detector (HOG + SVM) from simulator renders      -> models/nao_detector.yaml
#   2. gesture and reaction datasets: record in the simulator, extract  -> results/datasets/<set>_seed<N>/
#   3. detectors (HyperNEAT + novelty search) and classifier (Rprop)    -> models/<set>/{detectors,classifier}.yaml
#   4. evaluation (stratified 5-fold over seeds, with baselines)        -> models/<set>/evaluation{.json,_figures/}
# TRAIN_SETS (default "two two_reactions five five_reactions four ten"), TRAIN_SEED (1), GL_WORKERS (2),
# TRAIN_EVAL_SEEDS (1), TRAIN_FORCE (1: record the datasets again; 0: keep existing ones), TRAIN_MULTI_SEED_SETS
# ("two two_reactions": recorded under several randomisations), TRAIN_MULTI_SEEDS ("101 ... 112") and
# TRAIN_MULTI_SEED_TRIALS (5 per seed) tune it.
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

# Both recognisers of the two-gesture experiment see ten lighting/colour randomisations there (seeds 1-10): they
# are trained on twelve others, a few trials per class each, instead of 20 trials under one. Trained on four, the
# demonstrator misread one reaction in most interactions under two of the ten (seeds 2 and 7).
multi_seed_sets=${TRAIN_MULTI_SEED_SETS:-"two two_reactions"}
multi_seeds=${TRAIN_MULTI_SEEDS:-"101 102 103 104 105 106 107 108 109 110 111 112"}
multi_seed_trials=${TRAIN_MULTI_SEED_TRIALS:-5}
is_multi_seed() { [[ " $multi_seed_sets " == *" $1 "* ]]; }
datasets() {  # make_datasets.sh for one set with its seeds and trials; VAR=value arguments after the set
  local seeds="$seed" trials=${TRIALS:-20}
  is_multi_seed "$1" && { seeds="$multi_seeds"; trials="$multi_seed_trials"; }
  env "${@:2}" SEEDS="$seeds" TRIALS="$trials" bash "$GL_ROOT/scripts/setup/make_datasets.sh" "$1"
}
step "2/4 datasets: $sets"
for set in $sets; do datasets "$set" FORCE="${TRAIN_FORCE:-1}"; done

for set in $sets; do
  data=$(datasets "$set" PRINT_DIRS=1)  # the folder make_datasets.sh wrote
  out="$GL_ROOT/models/$set"
  step "3/4 $set: evolving detectors and training the classifier on $data"
  rosrun gesture_learning evolve_detectors --data "$data" --out "$out" --seed "$seed" --workers "$workers" \
    2>&1 | grep -v "loop detected"
  step "4/4 $set: evaluating (kfold:5, $eval_seeds seeds, baselines)"
  # Its own figures folder: the fold banks' pictures must not replace those of the shipped bank in $out/figures.
  rosrun gesture_learning evaluate_dataset --data "$data" --protocol kfold:5 --seeds "$eval_seeds" \
    --workers "$workers" --json "$out/evaluation.json" --figures "$out/evaluation_figures" 2>&1 | grep -v "loop detected"
  rm -rf "$out/checkpoints"
done
step "done: models in $GL_ROOT/models"
