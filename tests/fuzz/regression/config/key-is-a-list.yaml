run: {gr: ,[-1e-3, 2.5E+2], grid_countsd: "a b: c"}
