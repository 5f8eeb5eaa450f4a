task: standup
growth: a
seed: 1
trials: 30
