# Perception, part by part (issue 14): the shipped roly-poly on the arm with the tracker's
# fields changed per cell, one and two at a time, all on the same starts, so every cell is
# compared with the shipped one on paired trials (McNemar; the study's own p-values compare
# each cell with the one above it). The last cell keeps the tracker and low-passes the closing
# ratio the fingers follow instead (closing_time_constant, not shipped: it costs the tabletop
# and the swinging bottle). docs/results.md, "The closing ratio the fingers follow", gives the
# figures.
title: "Perception, part by part: the tracker's noise, latency, occlusion and rate"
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
  no_noise_no_latency:
    overrides: {tracker: {position_noise: 0.0, orientation_noise_deg: 0.0, latency: 0.0}}
  no_noise_no_occlusion:
    overrides: {tracker: {position_noise: 0.0, orientation_noise_deg: 0.0, occlusion: false}}
  no_noise_every_tick:  # noise-free samples at 1 kHz, each 33 ms old
    overrides: {tracker: {position_noise: 0.0, orientation_noise_deg: 0.0, rate_hz: 1000.0}}
  no_noise_every_tick_twice_the_latency:
    overrides: {tracker: {position_noise: 0.0, orientation_noise_deg: 0.0, rate_hz: 1000.0, latency: 0.066}}
  perfect:
    overrides: {tracker: {perfect: true}}
  closing_filter:  # the shipped tracker, ε through a 0.1 s low-pass (1 / (2 a_1))
    overrides: {controller: {finger_flow: {closing_time_constant: 0.1}}}
