baxter:
  joints: {left_s0: s0, left_s1: s0}
