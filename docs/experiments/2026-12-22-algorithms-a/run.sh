#!/usr/bin/env bash
# Issue #35: the algorithm comparison on scenario A's 9-morphology panel, 1 000 evaluations per run,
# no seed behaviours, no early stop. Each run resumes from its checkpoint if its directory exists.
# Usage: bash run35.sh ALG SEED   (ALG: mtme | random | cma-single | cma-all | mt-cma-me)
set -u
cd "$(dirname "$0")"   # run from the folder that holds wsm_cmp (a copy of the wsm binary) and scenario_a.toml
alg=$1; seed=$2; out=runs/a_${alg}_s${seed}
# the baselines have no seed behaviours and run on 077cb65 (wsm_cmp); the default runs on 4cd692f,
# whose stance seeds differ from 077cb65's (main 7378769 has the same code); scenario_a.toml is
# main's from 7378769 on (the seed tuned on A)
bin=./wsm_cmp; if [ "$alg" = "mt-cma-me" ]; then bin=./wsm_4cd692f; fi
P=(--set 'population.heights=[1.5,1.725,1.95]' --set 'population.bmis=[16.0,25.0,34.0]'
   --set 'campaign.record=[]' --set simulation.stop_when_infeasible=false)
if [ "$alg" != "mt-cma-me" ]; then P+=(--set 'search.seeds=[]'); fi
if [ -f "$out/checkpoint.json" ] || [ -f "$out/.checkpoint.json" ]; then
  exec nice -n 19 $bin campaign --resume "$out" --evaluations 1000 --threads 1 --quiet
else
  exec nice -n 19 $bin campaign scenario_a.toml "${P[@]}" --algorithm "$alg" \
    --evaluations 1000 --seed "$seed" --threads 1 --quiet --out "$out"
fi
