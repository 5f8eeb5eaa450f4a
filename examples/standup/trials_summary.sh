#!/bin/sh
# trials_summary.sh RUN_DIR [BLOCK]: one line per BLOCK (default 100) trials
# of an aegsbfn-standup run, from its trials.csv and monitor.csv:
#   trials      the block
#   fb ff       falls backward / forward
#   seat up     time-outs seated / off the seat (not a success)
#   stood       successes
#   len         mean trial length, steps
#   chest       mean and largest max_chest_height, m
#   off         mean off_seat_s, s
#   feet        largest longest_standing_s, s
#   pitch       mean max_trunk_pitch, rad
#   |u|         mean mean_abs_action (fraction of u_max)
#   wmax        actor_weight_max at the block's last trial
#   units       actor / critic units at the block's last trial (monitor.csv)
# Columns are found by name, so older trials.csv files without the last two
# columns print "-" there.
set -eu
dir=${1:?usage: trials_summary.sh RUN_DIR [BLOCK]}
block=${2:-100}
awk -F, -v block="$block" '
  FNR == 1 { file++ }
  file == 1 && FNR <= 2 { if (FNR == 2) for (i = 1; i <= NF; i++) mcol[$i] = i; next }
  file == 1 { units[$(mcol["trial"])] = $(mcol["actor_units"]) "/" $(mcol["critic_units"]); next }
  FNR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
  {
    n++
    o = $(col["outcome"])
    fb += (o == "fell_backward"); ff += (o == "fell_forward"); seat += (o == "seated")
    up += (o == "up"); stood += (o == "stood")
    len += $(col["steps"])
    c = $(col["max_chest_height"]) + 0; chest += c; if (c > chestmax) chestmax = c
    off += $(col["off_seat_s"])
    f = $(col["longest_standing_s"]) + 0; if (f > feet) feet = f
    pitch += $(col["max_trunk_pitch"])
    if ("mean_abs_action" in col) { u += $(col["mean_abs_action"]); wmax = $(col["actor_weight_max"]) }
    else { u = "-"; wmax = "-" }
    last = $(col["trial"])
    if (n == block) flush()
  }
  function flush() {
    printf "%5d-%-5d %4d %4d %4d %3d %5d %5.0f  %.3f/%.3f %5.2f %5.2f %5.2f %5s %6s  %s\n",
      last - n + 1, last, fb, ff, seat, up, stood, len / n, chest / n, chestmax, off / n, feet,
      pitch / n, (u == "-" ? "-" : sprintf("%.3f", u / n)), wmax, units[last]
    n = fb = ff = seat = up = stood = len = chest = chestmax = off = feet = pitch = u = 0
  }
  BEGIN {
    print "trials        fb   ff seat  up stood   len  chest mean/max  off  feet pitch   |u|   wmax  units"
  }
  END { if (n > 0) flush() }
' "$dir/monitor.csv" "$dir/trials.csv"
