#!/bin/sh
# Session 32: the wave-energy versions (StrokeLimitedAbsorb-v2, WaveAbsorb-v3: reward
# "wave_energy"), their bounds on the linear model, the model-predictive controller and a
# network distilled from it, at d/10, d/20 and d/30 on seeds 1000-1029; one thread per job,
# the two queues side by side (sh run.sh A & sh run.sh B). From the repository root. The
# networks are kept in benchmarks/results/models/distill_{StrokeLimitedAbsorb-v2,WaveAbsorb-v3}_session32/.
export NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1
R=benchmarks/results/wave_energy_session32
SL=sph_gym/StrokeLimitedAbsorb-v2
WA=sph_gym/WaveAbsorb-v3
SM=runs/distill_sl_s32/model.zip
WM=runs/distill_wa_s32/model.zip
t() { python benchmarks/stroke_limited.py table --env $SL --backend sph --model $SM --policies mpc --bounds-from $R/sl_linear/stroke_limited_linear.csv "$@"; }
w() { python benchmarks/stroke_limited.py table --env $WA --backend sph --model $WM --policies mpc --bounds-from $R/wa_linear/stroke_limited_linear.csv "$@"; }
wait_for() { while [ ! -e "$1" ]; do sleep 10; done; }

if [ "$1" = A ]; then
python benchmarks/stroke_limited.py table --env $SL --backend linear --episodes 30 --seed 1000 --policies mpc --out $R/sl_linear > $R/sl_linear.log 2>&1
wait_for $SM
t --d-over-dx 10 --episodes 30 --seed 1000 --out $R/sl_d10 > $R/sl_d10.log 2>&1
t --d-over-dx 20 --episodes 15 --seed 1000 --out $R/sl_d20_seeds_1000 > $R/sl_d20_seeds_1000.log 2>&1
t --d-over-dx 20 --episodes 15 --seed 1015 --out $R/sl_d20_seeds_1015 > $R/sl_d20_seeds_1015.log 2>&1
t --d-over-dx 30 --episodes 10 --seed 1000 --out $R/sl_d30_seeds_1000 > $R/sl_d30_seeds_1000.log 2>&1
t --d-over-dx 30 --episodes 10 --seed 1010 --out $R/sl_d30_seeds_1010 > $R/sl_d30_seeds_1010.log 2>&1
t --d-over-dx 30 --episodes 10 --seed 1020 --out $R/sl_d30_seeds_1020 > $R/sl_d30_seeds_1020.log 2>&1
fi

if [ "$1" = B ]; then
python -m agents.distill --env $SL --teacher mpc --out runs/distill_sl_s32 --threads 1 > runs/distill_sl_s32.log 2>&1
python benchmarks/stroke_limited.py table --env $WA --backend linear --episodes 30 --seed 1000 --policies mpc --out $R/wa_linear > $R/wa_linear.log 2>&1
python -m agents.distill --env $WA --teacher mpc --out runs/distill_wa_s32 --threads 1 > runs/distill_wa_s32.log 2>&1
w --d-over-dx 10 --episodes 30 --seed 1000 --out $R/wa_d10 > $R/wa_d10.log 2>&1
w --d-over-dx 20 --episodes 15 --seed 1000 --out $R/wa_d20_seeds_1000 > $R/wa_d20_seeds_1000.log 2>&1
w --d-over-dx 20 --episodes 15 --seed 1015 --out $R/wa_d20_seeds_1015 > $R/wa_d20_seeds_1015.log 2>&1
w --d-over-dx 30 --episodes 15 --seed 1000 --out $R/wa_d30_seeds_1000 > $R/wa_d30_seeds_1000.log 2>&1
w --d-over-dx 30 --episodes 15 --seed 1015 --out $R/wa_d30_seeds_1015 > $R/wa_d30_seeds_1015.log 2>&1
fi

if [ "$1" = summary ]; then
for p in sl wa; do
python benchmarks/stroke_limited.py summary $R/${p}_linear/stroke_limited_linear.csv $R/${p}_d10/stroke_limited_sph_10.csv
python benchmarks/stroke_limited.py summary --join $R/${p}_d20_seeds_1000/stroke_limited_sph_20.csv $R/${p}_d20_seeds_1015/stroke_limited_sph_20.csv --write $R/${p}_sph_20_seeds_1000-1029.csv
done
python benchmarks/stroke_limited.py summary --join $R/sl_d30_seeds_1000/stroke_limited_sph_30.csv $R/sl_d30_seeds_1010/stroke_limited_sph_30.csv $R/sl_d30_seeds_1020/stroke_limited_sph_30.csv --write $R/sl_sph_30_seeds_1000-1029.csv
python benchmarks/stroke_limited.py summary --join $R/wa_d30_seeds_1000/stroke_limited_sph_30.csv $R/wa_d30_seeds_1015/stroke_limited_sph_30.csv --write $R/wa_sph_30_seeds_1000-1029.csv
fi
