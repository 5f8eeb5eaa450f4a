run: {growth: none, trials: 10}
agent: {grid_lower: [-1e-3, 2.5E+2], grid_counts: [3, 4], max_units: -1}
task: {count: 12, flag: yes, word: "a b: c"}
