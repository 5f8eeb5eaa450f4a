task: standup
growth: a
seed: 2
trials: 30
