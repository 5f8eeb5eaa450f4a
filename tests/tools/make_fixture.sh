#!/bin/sh
# Regenerates the run-folder fixture under tests/data/runs/ (committed; this
# script documents how it was made). Design, from which test_tools.cpp's
# expected values are derived by hand:
#   30 trials per run; trial k succeeds iff k >= first, except where noted;
#   units at trial k = 1 + floor((final - 1) * k / 30).
#   ae seeds 0,1,2: first success 11, 16, 21; actor final 10, 12, 14;
#                   critic final 9, 12, 15.
#   a  seeds 0,1,2: first success 25, none, 28 (trial 29 of seed 2 fails);
#                   actor final 20, 22, 27; critic final 18, 20, 22.
#   a/seed-001 has no summary.json (a run cut short on a cluster) and its
#   monitor.csv has an extra text column "note".
# Trajectories: ae/seed-000 trial 25 (success, 21 rows, 0..2 s),
#   a/seed-000 trial 26 (success, 31 rows, 0..3 s), a/seed-001 trial 5
#   (a fall, 11 rows; not a successful trial).
set -eu
root=$(dirname "$0")/../data/runs/standup
rm -rf "$root"

run() {  # method seed first actorFinal criticFinal failTrial extraColumn summary
  dir=$root/$1/seed-00$2
  mkdir -p "$dir"
  awk -v first="$3" -v af="$4" -v cf="$5" -v fail="$6" -v extra="$7" -v seed="$2" 'BEGIN {
    printf "#{\"t_start\": 1700000000.5, \"env_id\": \"standup\"}\n";
    printf "r,l,t,trial,success,actor_units,critic_units,allocations,eliminations%s\n", extra ? ",note" : "";
    t = 0;
    for (k = 1; k <= 30; ++k) {
      s = (first > 0 && k >= first && k != fail) ? 1 : 0;
      l = s ? 1000 : 100 + k;
      t += l * 0.002;
      a = 1 + int((af - 1) * k / 30); c = 1 + int((cf - 1) * k / 30);
      printf "%.3f,%d,%.3f,%d,%d,%d,%d,%d,0%s\n", -20 + 0.5 * k + seed, l, t, k, s, a, c, a - 1, extra ? ",\"seed, " seed "\"" : "";
    }
  }' > "$dir/monitor.csv"
  printf 'task: standup\ngrowth: %s\nseed: %s\ntrials: 30\n' "$1" "$2" > "$dir/config.yaml"
  if [ "$8" = yes ]; then
    fs=$3; [ "$3" -gt 0 ] || fs=null
    cat > "$dir/summary.json" <<JSON
{"task": "standup", "growth": "$1", "seed": $2, "trials": 30, "steps": 12345,
 "first_success_trial": $fs, "successes": 0, "success_rate_last_100": 0.0,
 "eval_mean_return": -$2.5, "eval_std_return": 0.25, "actor_units": $4, "critic_units": $5,
 "wall_seconds": 1.5, "notes": ["extra keys are ignored", {"nested": true}]}
JSON
  fi
}

run ae 0 11 10 9 0 0 yes
run ae 1 16 12 12 0 0 yes
run ae 2 21 14 15 0 0 yes
run a 0 25 20 18 0 0 yes
run a 1 0 22 20 0 1 no
run a 2 28 27 22 29 0 yes

traj() {  # file rows duration fall
  awk -v n="$2" -v T="$3" -v fall="$4" 'BEGIN {
    pi = atan2(0, -1); d = pi / 180;
    print "time,base_x,base_z,base_pitch,hip_pitch,knee,ankle_pitch,chest_height,contact_feet,contact_seat";
    for (i = 0; i < n; ++i) {
      tt = T * i / (n - 1); s = tt / T; if (fall) s = 0;
      h = -90 * d * (1 - s); kn = 110 * d * (1 - s); an = -20 * d * (1 - s);
      p = -(h + kn + an);
      if (fall) p = -0.15 * i;
      sh = p + h + kn;  th = p + h;
      kx = 0.100 * sin(sh); kz = 0.040 + 0.100 * cos(sh);
      hx = kx + 0.097 * sin(th); hz = kz + 0.097 * cos(th);
      printf "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,1,%d\n", tt, hx, hz, p, h, kn, an, hz + 0.113 * cos(p), tt < 0.5;
    }
  }' > "$1"
}
traj "$root/ae/seed-000/trajectory-trial-00025.csv" 21 2.0 0
traj "$root/a/seed-000/trajectory-trial-00026.csv" 31 3.0 0
traj "$root/a/seed-001/trajectory-trial-00005.csv" 11 1.0 1
