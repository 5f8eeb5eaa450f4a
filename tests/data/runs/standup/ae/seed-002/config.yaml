task: standup
growth: ae
seed: 2
trials: 30
