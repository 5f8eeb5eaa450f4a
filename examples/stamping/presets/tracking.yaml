# aegsbfn-stamping --config examples/stamping/presets/tracking.yaml
#
# A variant of the paper's set-up (not the paper's): the running reward is
# -20 |p(t) - p_ideal(t)|, the waist's distance from the template's ideal
# lateral position at that instant, instead of its distance from p(0); the
# fall still costs -20 and everything else is the paper's (gamma 0.9).
# Under it the template's stamping costs nothing and the hold baseline's
# fall -138 (docs/stamping.md, "What the reward asks for"); what AE-GSBFN
# learns with it: docs/stamping.md, "With the template-tracking reward".
task:
  reward_reference: template
