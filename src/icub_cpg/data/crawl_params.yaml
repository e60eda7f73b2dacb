# Defaults of icub_cpg.behaviors.crawl_params.CrawlParams (SI units, radians; phases in cycles).
# What each value means and its allowed range: the CrawlParams docstrings.  The measurements
# behind each value: docs/results/crawl-log.md.  The searched values (icub-cpg search, see
# their provenance) are tuned on the touch pads facing the floor (the only build since
# commit 6a1613f) and the all-fours posture of postures.yaml; older entries predate them.
values:
  stance_s: 0.751
  swing_s: 0.347
  step_amplitude: 0.329
  turn: 0.0
  feedback: true
  lift_elbow: 0.794
  lift_shoulder_roll: 0.0
  lift_hip_roll: -0.007
  coupling: 1.086
  arm_lead: 0.3
  arm_lead_slope: 0.0
  turn_side_gain: 1.1
  turn_roll_gain: 0.0
  roll_reversal_deg: 3.8
  ramp_s: 0.0
  heading_gain: 0.671
  heading_integral_s: 15.0
  heading_limit: 0.3
  heading_limit_fault: 0.15
  heading_restart: false
  swing_end_stop: true
  fast_force: 200.0
  touchdown_from: 0.287
  hopf_rate: 33.554
  max_stop_s: 0.037
  level_max_stop_s: 0.188
  level_swing_end_stop: false
  contact_on_n: 10.0
  contact_off_n: 5.0

provenance:
  - values: [heading_integral_s]
    command: >-
      experiments/heading_hold.py with variants of these fields (exact variant list not
      recorded); --touch-fault runs for the fault limit (exact command not recorded).
      heading_limit_fault keeps the searched heading_limit of commit 862650c.
    seeds: 0-11 (60 s straight); touch faults on each limb, seeds 0-1, 30 s
    date: "2026-12-14"
    objective: >-
      Heading change after 60 s within 10 deg on 11 of 12 seeds (was 2 of 8 with the
      proportional hold alone); diagonals within 0.1 cycle on 10 of 12; --touch-fault 8 of 8
      without a fall.
    commit: "2a5bb21 'Heading hold: proportional + integral (15 s, limit 0.25) on the unaveraged heading; proportional only, limit 0.131, while a pad is distrusted'"
  - values: [level_swing_end_stop]
    command: >-
      experiments/feedback_rules.py --seeds 20 (its default 3 N s push; --first-seed 20 for the
      hold-out); experiments/heading_hold.py --seeds 0 1 2 3 4 5 6 7 8 9 10 11 for the trot; make report for the
      speed sweep.  The variants tried (level caps 0.08, 0.12, 0.2 s) are in the log.
    seeds: tuned on 0-19 (20 s) and 0-11 (60 s); held out 20-39 (20 s)
    date: "2026-12-16"
    objective: >-
      Feedback minus open loop under a 3 N s push +0.066 +- 0.015 m (ahead on 17 of 20,
      seeds 0-19), +0.060 +- 0.023 m on held-out seeds 20-39 (16 of 20); trot in 12 of 12 60 s
      runs; speed-sweep Pearson r -0.96.  The 2 deg band either way (commit 3d3f069): down 8
      deg the level stops fell in 2 of 6 runs (seeds 0-5), the slope stops in none.
    commit: "c1b983f 'feedback pays under the push: on level ground (incline estimate <= 2 deg) no swing-end wait and stance-end waits up to 0.2 s'"
  - values: [roll_reversal_deg]
    command: >-
      experiments/slope_steering.py '{"roll_reversal_deg": 0}' --inclines 2 4 6 8 (the
      heading changes without the schedule; the zero crossing of a line through their means);
      checked with experiments/feedback_rules.py on the 8 deg slope.
    seeds: 0-3 (slope_steering.py, 20 s); 0-19 to check, 20-39 held out (feedback_rules.py)
    date: "2026-12-16"
    objective: >-
      Zero crossing of the mean heading change per incline at 3.8 deg.  With it, on the 8 deg
      slope: 1.31 m climbed, 8 deg heading change, no falls (seeds 0-19); 1.30 m, 8 deg, no
      falls on held-out seeds 20-39 (without it: 0.51 m, 86 deg).
    commit: "929518a 'crawl: estimate the incline from kinematics, base orientation and touch; reverse the torso-roll steering uphill'"
  - values: [arm_lead_slope]
    command: >-
      experiments/arm_lead_scan.py (the lead that holds the trot at stances 0.904-1.2 s, scanned
      at 0.08-0.22 cycle); the option is off by default.
    seeds: 0-3 (scan), 4-11 (check), 20 s
    date: "2026-12-16"
    objective: >-
      Not a tuned value: 0 keeps the hands swinging first at every speed.  The measured slope
      (0.233 cycle per s) holds the trot at long stances; see the log.
    commit: "d40dd03 'speed changes while crawling: crawl_once(changes=...) and icub-cpg crawl --change T:NAME=VALUE'"
  - values: [turn_side_gain]
    command: >-
      experiments/steering_scan.py --seeds 0 1 --base '{"turn_side_gain": 1.1}' (with the
      defaults searched with probes, 2026-12-17); compared with 1.5 (make report: the rate
      falls from 26.7 to 21.7 deg/s between turn 0.75 and 1, inner side stepping backwards
      too far) and 1.0 (--seeds 0: a plateau, +25.54 then +25.47 deg/s at 0.875 and 1)
    seeds: "0-1 (tuning seeds), 20 s per turn level"
    date: "2026-12-17"
    objective: >-
      The mean heading rate over both seeds is monotone in the turn input over 17 levels -1 to
      1 (26.1 to 26.5 deg/s at full input, radius 0.36-0.38 m), 0 falls of 34 runs.
    commit: "eeb3b79 'Crawl defaults from icub-cpg search with probes ...'"
  - values: [turn_roll_gain, heading_limit, heading_limit_fault]
    command: >-
      Set by hand with the side-scaled steering (experiments/steering_scan.py), not searched:
      a side scale of -0.5 turned fastest in a scan of scales -1 to 1 (seed 0, 20 s).
    seeds: "0"
    date: "2026-12-17"
    objective: not tuned
    commit: "6a1613f (side-scaled steering; values set by hand)"
  - values: [fast_force]
    command: not tuned; the 2010 crawling code's F (the network default, cpg.primitives.DEFAULTS)
    seeds: none
    date: "2026-12-14"
    objective: >-
      Not tuned.  The variant F = 70 was measured with experiments/feedback_rules.py and
      experiments/heading_hold.py (see the log) and not taken.
    commit: "8ed3f1e 'CrawlParams.fast_force: Eq 16's F as a crawl input, with the measured trade-off'"
  - values: [swing_end_stop]
    command: not tuned; the seed's Eq 16 (measured without it with experiments/feedback_rules.py)
    seeds: none
    date: "2026-12-14"
    objective: not tuned
    commit: "d9662cb 'CrawlParams.swing_end_stop (Eq 16's end-of-swing wait) and experiments/feedback_rules.py'"
  - values: [turn, feedback, ramp_s, contact_on_n, contact_off_n]
    command: >-
      not tuned; chosen when the crawler was written (how the contact thresholds were chosen
      is not recorded).  ramp_s 3 s was measured as a default and not taken (see the log).
    seeds: none
    date: "2026-12-13"
    objective: not tuned
    commit: "6261c93 'behaviors/crawl: the seed's closed-loop trot on 22 DoFs (work in progress)'"
  - values: [heading_restart]
    command: not tuned; chosen when the heading hold was written
    seeds: none
    date: "2026-12-14"
    objective: not tuned
    commit: "db4f1c4 'icub-cpg crawl: measured closed-loop crawling, gait analysis from touch, report script'"
  - values: [stance_s, swing_s, step_amplitude, lift_elbow, lift_shoulder_roll, lift_hip_roll,
             coupling, arm_lead, heading_gain, touchdown_from, hopf_rate, max_stop_s,
             level_max_stop_s]
    command: >-
      icub-cpg search --candidates 16 --rounds 6 --scale 0.1 --seed 0 --physics-seeds 4 --seeds 1
      --duration 30 --drift-seeds 2 --slope-seeds 1 --stance-probe --out
      docs/results/search/2026-12-17-probes.jsonl --workers 2 --write
    seeds: >-
      start seeds 0 (runs.seeds.TUNING_SEEDS) on randomized physics draws 0-3
      (runs.seeds.TUNING_PHYSICS_SEEDS): 4 run(s) of 30 s per candidate on the flat floor; probes on
      nominal physics: heading hold off, start seeds 0, 1, 30 s; 8 deg uphill, start seeds 0, 20 s;
      stance 0.8 and 1.2 s, start seed 0, 20 s
    date: "2026-12-17"
    objective: >-
      runs.search.objective (higher is better) +0.754: mean run score 0.899, 0 of 9 runs fell (cost
      0.000), slowest surviving speed 0.179 m/s (cost 0.000), hands late (cost 0.000), drift with
      the hold off 8.4 deg/min (cost 0.000), slope cost 0.146, stance probe speed ratio 0.63 (cost
      0.000).  Best of 96 candidates in 6 round(s) (round=4, index=14 in the output file); the
      starting point (the previous values) scored -0.323 on the same runs.
    commit: >-
      8cf24a1 'search: probes on nominal physics (heading hold off, 8 deg slope, stance 0.8/1.2 s)
      and a hands-lead cost in the objective; Eq 16 stop caps in the space' (the checkout searched)
