# Perception, one part at a time (issue 14): the shipped roly-poly on the arm with one field of
# the tracker changed per cell, all on the same starts, so each cell is compared with the
# shipped one on paired trials (McNemar, in study.json; the study's own p-values compare each
# cell with the one above it). docs/results.md, "Version 0.5.0", gives the figures.
title: "Perception, one part at a time: the tracker's noise, latency, occlusion and rate"
scenario: roly_poly
trials: 100
cells:
  shipped: {}
  no_noise:
    overrides: {tracker: {position_noise: 0.0, orientation_noise_deg: 0.0}}
  no_latency:
    overrides: {tracker: {latency: 0.0}}
  no_occlusion:
    overrides: {tracker: {occlusion: false}}
  every_tick:  # the same noise, drawn at every 1 kHz tick instead of at 30 Hz
    overrides: {tracker: {rate_hz: 1000.0}}
  perfect:
    overrides: {tracker: {perfect: true}}
