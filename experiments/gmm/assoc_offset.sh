#!/bin/bash
# Usage: experiments/gmm/assoc_offset.sh MCVO WORK OFFSET_S > results/gmm/assoc_offset.csv
# (WORK = the study's --work folder). Scores every run against its dataset's mocap.tum with
# nearest and with interpolating association after moving the estimate's stamps by OFFSET_S.
# ATE / RPE against mocap.tum with the estimate's stamps moved off the mocap grid.
M=$1; W=$2; OFF=$3
echo "run_id,offset_s,ate_nearest_m,ate_interp_m,ate_diff_m,rpe_nearest_m,rpe_interp_m,rpe_diff_m"
for R in $W/runs/*_full $W/runs/*_stereo; do
  id=$(basename $R); ds=${id%_full}; ds=${ds%_stereo}
  vals=""
  for a in nearest interp; do
    out=$($M eval --gt $W/datasets/$ds/dataset/mocap.tum --est $R/vo/trajectory.tum --align se3 --assoc $a --offset $OFF --max-diff 0.01 2>&1)
    ate=$(echo "$out" | awk '/^ATE trans/{print $5}'); rpe=$(echo "$out" | awk '/^RPE/{for(i=1;i<=NF;i++) if($i=="rmse"){print $(i+1); exit}}')
    vals="$vals $ate $rpe"
  done
  set -- $vals
  echo "$id,$OFF,$1,$3,$(awk "BEGIN{print $1-$3}"),$2,$4,$(awk "BEGIN{print $2-$4}")"
done
