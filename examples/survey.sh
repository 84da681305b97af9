#!/usr/bin/env bash
# A survey-like worked example of `tsd compare`: seven runs over a route of two bridges, each
# run at its own speed (19.2 to 20.8 m/s) with its own odometer error (offsets of metres, scale
# errors of up to 0.08 %), six healthy baselines and one run whose second bridge has a 30 %
# crack. Each run is two simulated crossings (bridge "river", then bridge "rail" on another
# stretch of road) joined with time and distance continued, as one long file.
#
#   examples/survey.sh [DIR]        (DIR: where to write, default survey/)
#
# TSD is the tsd command (default: cargo run --release -q -p host-harness --bin tsd --).
set -euo pipefail
dir=${1:-survey}
tsd=${TSD:-"cargo run --release -q -p host-harness --bin tsd --"}
# Each run keeps its own wheel path: its transverse position drawn with a 0.1 m standard
# deviation (the model's default, 0.2 m, puts about one run in ten so far from the others'
# that its short wavelengths no longer place it to a centimetre: `tsd compare` says so).
wander="--track-sigma 0.1"
mkdir -p "$dir"
cd "$dir"

# run NAME SEED SPEED OFFSET SCALE DAMAGE_OF_RAIL: one run over both bridges as NAME.csv
run() {
  local name=$1 seed=$2 speed=$3 offset=$4 scale=$5 damage=$6
  $tsd simulate --in-process --snr 75 --seed "$seed" --speed "$speed" --extra-time 3 $wander \
    --odometer-offset "$offset" --odometer-scale "$scale" --recording river.part 2>/dev/null
  # The second crossing's odometer goes on from the first's last reading (+ one sample).
  local end
  end=$(tail -n 1 river.part | cut -d, -f2)
  $tsd simulate --in-process --snr 75 --seed $((seed + 100)) --road-seed 2 --speed "$speed" $wander \
    --damage "$damage" --extra-time 3 --odometer-scale "$scale" \
    --odometer-offset "$(awk -v e="$end" -v v="$speed" -v k="$scale" 'BEGIN { printf "%.9f", e + k * v / 1000 }')" \
    --recording rail.part 2> rail.note
  # Time goes on too: rail.part's time_s after river.part's last one.
  awk -F, -v OFS=, 'NR == FNR { print; t = $1; next }
                    FNR == 1 { next }
                    FNR == 2 { t0 = t + 0.001 - $1 }
                    { $1 = sprintf("%.6f", $1 + t0); print }' river.part rail.part > "$name.csv"
  rm river.part rail.part
}

run healthy1 1 20.0 0 1 0
# The bridges on the reference's odometer (healthy1's, the first baseline): sensor 1 is over
# river's first support at 100 m, and rail's where the second crossing's note says.
rail=$(sed -n 's/.*--bridge-start \([0-9.e+-]*\) .*/\1/p' rail.note)
printf 'name,start_m,length_m\nriver,100,20\nrail,%s,20\n' "$rail" > bridges.csv
run healthy2 2 19.2 3.1 1.0008 0
run healthy3 3 20.8 -2.4 0.9995 0
run healthy4 4 19.6 1.7 1.0003 0
run healthy5 5 20.4 -4.2 0.9992 0
run healthy6 6 19.9 0.6 1.0006 0
run cracked 7 20.2 2.5 0.9996 0.3

rm rail.note

$tsd compare --baseline healthy1.csv healthy2.csv healthy3.csv healthy4.csv healthy5.csv \
  healthy6.csv --crossing cracked.csv --sensor-spacing 1 --bridges bridges.csv --out verdict
