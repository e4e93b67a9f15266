#!/bin/sh
# WaveAbsorb-v2's table (session 31) ran in the same two queues as StrokeLimitedAbsorb-v1's:
# its commands (the `w` lines and the WaveAbsorb `summary` lines) are in
# benchmarks/results/stroke_limited_distill_session31/run.sh.
exec sh "$(dirname "$0")/../stroke_limited_distill_session31/run.sh" "$@"
