# Perception, part by part (issue 14): the shipped roly-poly on the arm with the tracker's
# fields changed per cell, all on the same starts, so every cell is compared with the shipped
# one on paired trials (McNemar; the study's own p-values compare each cell with the one above
# it). `paper_closing` is the shipped scenario with the paper's unfiltered ε (Eq. (33),
# closing_time_constant 0): the cells after it remove the tracker's parts under that law, one
# and two at a time, which is how the cost of perception was traced to the 30 Hz steps
# reaching the fingers (docs/results.md, "Version 0.6.0").
title: "Perception, part by part: the tracker's noise, latency, occlusion and rate, with and without the closing filter"
scenario: roly_poly
trials: 100
cells:
  shipped: {}
  every_tick:  # the same noise, drawn at every 1 kHz tick instead of at 30 Hz
    overrides: {tracker: {rate_hz: 1000.0}}
  perfect:
    overrides: {tracker: {perfect: true}}
  paper_closing:
    overrides: {controller: {finger_flow: {closing_time_constant: 0.0}}}
  paper_closing_no_noise:
    overrides: {controller: {finger_flow: {closing_time_constant: 0.0}}, tracker: {position_noise: 0.0, orientation_noise_deg: 0.0}}
  paper_closing_no_noise_no_latency:
    overrides: {controller: {finger_flow: {closing_time_constant: 0.0}}, tracker: {position_noise: 0.0, orientation_noise_deg: 0.0, latency: 0.0}}
  paper_closing_no_noise_every_tick:  # noise-free samples at 1 kHz, 33 ms old
    overrides: {controller: {finger_flow: {closing_time_constant: 0.0}}, tracker: {position_noise: 0.0, orientation_noise_deg: 0.0, rate_hz: 1000.0}}
  paper_closing_perfect:
    overrides: {controller: {finger_flow: {closing_time_constant: 0.0}}, tracker: {perfect: true}}
