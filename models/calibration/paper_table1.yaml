# The ConcHRC paper's Table I (Section V, "Execution times"): the real cell, the whole scenario
# run five times (four tagged cylinders, Fig. 5), the mean and standard deviation of each row.
# A target of `conchrc calibrate` (app/calibrate_target.h says what each row counts):
#   build/app/conchrc calibrate models/calibration/paper_table1.yaml --seeds 3 --jobs 2
source: "ConcHRC paper, Table I (five runs of the real cell)"
runs: 5
rows:
  baxter_actions: {mean: 203.00, sd: 5.00}    # Table I(a), Baxter actions
  youbot_actions: {mean: 268.00, sd: 14.00}   # Table I(b), youBot actions
  human_actions: {mean: 39.00, sd: 6.00}      # both sub-tables, Human actions
  # Table I(b) Total, "a total collaboration time equal to 310.19 s" (Section V-C); its sd is
  # the sum of the row sds, as the paper gives it
  collaboration: {mean: 310.19, sd: 20.424}
