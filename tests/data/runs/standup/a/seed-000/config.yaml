task: standup
growth: a
seed: 0
trials: 30
