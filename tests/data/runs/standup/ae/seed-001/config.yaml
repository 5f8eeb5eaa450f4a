task: standup
growth: ae
seed: 1
trials: 30
