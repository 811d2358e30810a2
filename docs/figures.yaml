# SPDX-License-Identifier: Apache-2.0
# The figures the docs quote, each from a deterministic driftlab command (run
# with --json --out TMP by tools/docs_figures.py): the test
# DocsFiguresAreCurrent fails when one no longer matches, and
# `bash tools/dev.sh docs` rewrites them. value: a path into the --json summary.
square_tile_final_nees:
  command: [sweep, scenarios/square_tile.yaml, --seeds, "1..50", -j, "2"]
  value: sweep.combinations.0.estimators.gaussian.nees.final_mean
  format: "%.2f"
square_tile_band_low:
  command: [sweep, scenarios/square_tile.yaml, --seeds, "1..50", -j, "2"]
  value: sweep.combinations.0.estimators.gaussian.nees.band95.0
  format: "%.2f"
square_tile_band_high:
  command: [sweep, scenarios/square_tile.yaml, --seeds, "1..50", -j, "2"]
  value: sweep.combinations.0.estimators.gaussian.nees.band95.1
  format: "%.2f"
square_tile_verdict:
  command: [sweep, scenarios/square_tile.yaml, --seeds, "1..50", -j, "2"]
  value: sweep.combinations.0.estimators.gaussian.nees.final_verdict
corridor_slip_rpe:
  command: [run, scenarios/corridor_slip.yaml]
  value: metrics.estimators.dead_reckoning.rpe_trans_m_per_m
  format: "%.3f"
corridor_slip_gaussian_nees:
  command: [run, scenarios/corridor_slip.yaml]
  value: metrics.estimators.gaussian.nees_mean
  format: "%.0f"
corridor_tracking_mcl_ate_min:
  command: [sweep, scenarios/corridor_tracking.yaml, --seeds, "1..10", -j, "2"]
  value: sweep.combinations.0.estimators.mcl.metrics.ate_rmse_m.min
  format: "%.3f"
corridor_tracking_mcl_ate_max:
  command: [sweep, scenarios/corridor_tracking.yaml, --seeds, "1..10", -j, "2"]
  value: sweep.combinations.0.estimators.mcl.metrics.ate_rmse_m.max
  format: "%.3f"
corridor_tracking_robust_ate_max:
  command: [sweep, scenarios/corridor_tracking.yaml, --seeds, "1..10", -j, "2"]
  value: sweep.combinations.0.estimators.mcl_robust.metrics.ate_rmse_m.max
  format: "%.3f"
corridor_tracking_dead_reckoning_ate_median:
  command: [sweep, scenarios/corridor_tracking.yaml, --seeds, "1..10", -j, "2"]
  value: sweep.combinations.0.estimators.dead_reckoning.metrics.ate_rmse_m.median
  format: "%.2f"
