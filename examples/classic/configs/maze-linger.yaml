# aegsbfn-maze, AE-GSBFN variant (not the paper's values): a slower activation
# trace, so that a unit is eliminated where the agent stays, not where it
# passes. With eta 0.98 per 0.1 s step the trace sums about the last 5 s:
# passing a unit's centre at full speed (0.1 m/step) lifts xi to about 17, at
# half speed to 27, sitting still there to 50, so xi_max 35 eliminates only
# where the agent has lingered (the dead end of the cup). With the paper's
# eta 0.9, passing at full speed already gives 8 > xi_max 5.
# docs/classic.md, "Maze".
agent:
  eta: 0.98
  xi_max: 35
