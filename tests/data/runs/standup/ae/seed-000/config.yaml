task: standup
growth: ae
seed: 0
trials: 30
