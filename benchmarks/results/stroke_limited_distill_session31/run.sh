#!/bin/sh
# Session 31: the newest versions of the stroke-limited task and WaveAbsorb
# (StrokeLimitedAbsorb-v1 and WaveAbsorb-v2: reset_rate "velocity"), the model-predictive
# controller whose observer starts from the reset rates, and networks distilled from it, at
# d/10, d/20 and d/30 on seeds 1000-1029; one thread per job, two jobs side by side (the two
# queues below ran at once, on the two cores). From the repository root.
export NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1
R=benchmarks/results/stroke_limited_distill_session31
W=benchmarks/results/wave_absorb_v2_session31
M=runs/distill_s31/model.zip
B=benchmarks/results/stroke_limited_distill/stroke_limited_linear.csv
WM=runs/distill_wa_s31/model.zip
WB=benchmarks/results/wave_absorb_v1_session28/stroke_limited_linear.csv
t() { python benchmarks/stroke_limited.py table --backend sph --model $M --policies mpc --bounds-from $B "$@"; }
w() { python benchmarks/stroke_limited.py table --env sph_gym/WaveAbsorb-v2 --model $WM --policies mpc --bounds-from $WB "$@"; }

# the linear backend, the controller on v0 and on v1 (outputs in linear_v0/, linear_v1/)
python benchmarks/stroke_limited.py table --backend linear --episodes 30 --seed 1000 --policies mpc --bounds-from $B --out $R/linear_v1
python benchmarks/stroke_limited.py table --env sph_gym/StrokeLimitedAbsorb-v0 --backend linear --episodes 30 --seed 1000 --policies mpc --bounds-from $B --out $R/linear_v0

# queue 1
python -m agents.distill --out runs/distill_s31 --threads 1 > runs/distill_s31.log 2>&1
t --d-over-dx 10 --episodes 30 --seed 1000 --out $R/d10 > $R/d10.log 2>&1
t --d-over-dx 30 --episodes 10 --seed 1000 --out $R/d30_seeds_1000 > $R/d30_seeds_1000.log 2>&1
t --d-over-dx 30 --episodes 10 --seed 1020 --out $R/d30_seeds_1020 > $R/d30_seeds_1020.log 2>&1
w --backend sph --d-over-dx 20 --episodes 15 --seed 1000 --out $W/d20_seeds_1000 > $W/d20_seeds_1000.log 2>&1
w --backend sph --d-over-dx 30 --episodes 15 --seed 1000 --out $W/d30_seeds_1000 > $W/d30_seeds_1000.log 2>&1

# queue 2 (beside queue 1)
python -m agents.distill --env sph_gym/WaveAbsorb-v2 --teacher mpc --out runs/distill_wa_s31 --threads 1 > runs/distill_wa_s31.log 2>&1
t --d-over-dx 20 --episodes 15 --seed 1000 --out $R/d20_seeds_1000 > $R/d20_seeds_1000.log 2>&1
t --d-over-dx 20 --episodes 15 --seed 1015 --out $R/d20_seeds_1015 > $R/d20_seeds_1015.log 2>&1
t --d-over-dx 30 --episodes 10 --seed 1010 --out $R/d30_seeds_1010 > $R/d30_seeds_1010.log 2>&1
w --backend linear sph --episodes 30 --seed 1000 --out $W/d10 > $W/d10.log 2>&1
w --backend sph --d-over-dx 20 --episodes 15 --seed 1015 --out $W/d20_seeds_1015 > $W/d20_seeds_1015.log 2>&1
w --backend sph --d-over-dx 30 --episodes 15 --seed 1015 --out $W/d30_seeds_1015 > $W/d30_seeds_1015.log 2>&1

# WaveMachine-v0's noise share (benchmarks/results/wave_machine_noise.md)
python benchmarks/wave_machine_noise.py

# the parts joined and summarised (the joined CSVs beside this file)
python benchmarks/stroke_limited.py summary $R/d10/stroke_limited_sph_10.csv
python benchmarks/stroke_limited.py summary --join $R/d20_seeds_1000/stroke_limited_sph_20.csv $R/d20_seeds_1015/stroke_limited_sph_20.csv --write $R/stroke_limited_sph_20_seeds_1000-1029.csv
python benchmarks/stroke_limited.py summary --join $R/d30_seeds_1000/stroke_limited_sph_30.csv $R/d30_seeds_1010/stroke_limited_sph_30.csv $R/d30_seeds_1020/stroke_limited_sph_30.csv --write $R/stroke_limited_sph_30_seeds_1000-1029.csv
python benchmarks/stroke_limited.py summary $W/d10/stroke_limited_linear.csv $W/d10/stroke_limited_sph_10.csv
python benchmarks/stroke_limited.py summary --join $W/d20_seeds_1000/stroke_limited_sph_20.csv $W/d20_seeds_1015/stroke_limited_sph_20.csv --write $W/stroke_limited_sph_20_seeds_1000-1029.csv
python benchmarks/stroke_limited.py summary --join $W/d30_seeds_1000/stroke_limited_sph_30.csv $W/d30_seeds_1015/stroke_limited_sph_30.csv --write $W/stroke_limited_sph_30_seeds_1000-1029.csv
