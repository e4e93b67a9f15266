#!/bin/bash
# WaveMachine-v0's agent and baselines with the steady-state score: d/10 seeds 1000-1029,
# d/20 and d/30 seeds 1000-1009, each in two halves on one thread.
cd /work/main
M=benchmarks/results/models/ppo_wm_tuned_WaveMachine-v0/best_model.zip
ev() { NUMBA_NUM_THREADS=1 python -m agents.evaluate --model $M --no-video "$@"; }
( ev --episodes 15 --seed 1000 --out /tmp/s30/ss/d10_1000 > /tmp/s30/ss_d10_1000.log 2>&1
  ev --episodes 5 --seed 1000 --env-kwargs '{"dx": 0.015}' --out /tmp/s30/ss/d20_1000 > /tmp/s30/ss_d20_1000.log 2>&1
  ev --episodes 5 --seed 1000 --env-kwargs '{"dx": 0.01}' --out /tmp/s30/ss/d30_1000 > /tmp/s30/ss_d30_1000.log 2>&1 ) &
( ev --episodes 15 --seed 1015 --out /tmp/s30/ss/d10_1015 > /tmp/s30/ss_d10_1015.log 2>&1
  ev --episodes 5 --seed 1005 --env-kwargs '{"dx": 0.015}' --out /tmp/s30/ss/d20_1005 > /tmp/s30/ss_d20_1005.log 2>&1
  ev --episodes 5 --seed 1005 --env-kwargs '{"dx": 0.01}' --out /tmp/s30/ss/d30_1005 > /tmp/s30/ss_d30_1005.log 2>&1 ) &
wait
