# Defaults of icub_cpg.behaviors.crawl_params.CrawlParams (SI units, radians; phases in cycles).
# What each value means and its allowed range: the CrawlParams docstrings.  The measurements
# behind each value: docs/results/crawl-log.md.  All of them are tuned on the legacy touch
# pads (the default model, iCubGazeboV2_5) and the all-fours posture of postures.yaml.
values:
  stance_s: 0.904
  swing_s: 0.385
  step_amplitude: 0.376
  turn: 0.0
  feedback: true
  lift_elbow: 0.888
  lift_shoulder_roll: 0.222
  lift_hip_roll: -0.035
  coupling: 1.044
  arm_lead: 0.189
  arm_lead_slope: 0.0
  turn_side_gain: 1.5
  turn_roll_gain: 0.0
  roll_reversal_deg: 3.8
  ramp_s: 0.0
  heading_gain: 1.0
  heading_integral_s: 15.0
  heading_limit: 0.3
  heading_limit_fault: 0.15
  heading_restart: false
  swing_end_stop: true
  fast_force: 200.0
  touchdown_from: 0.25
  hopf_rate: 33.0
  max_stop_s: 0.08
  level_max_stop_s: 0.2
  level_swing_end_stop: false
  contact_on_n: 10.0
  contact_off_n: 5.0

provenance:
  - values: [stance_s, swing_s, step_amplitude, lift_elbow, lift_shoulder_roll, lift_hip_roll,
             coupling, arm_lead]
    command: >-
      Exact command lines not recorded.  A random search over these parameters together with
      the all-fours posture (postures.yaml), of the kind experiments/gait_search.py performs
      (added 17 minutes later, in commit 8489c25, as "the random search behind the crawl
      defaults"): wide rounds over the posture ranges, then local rounds at --scale 0.03-0.06
      around the best candidate.  The candidates' JSON lines were not kept.
    seeds: >-
      Not recorded exactly.  gait_search.py's quick screen (the one its docstring says the
      defaults came from): seeds 0 and 1 on the flat (60 s), seed 0 with a left-leg touch
      fault (20 s) and turns of +-0.3 rad (30 s).  The posture's comment at the time said
      "4 seeds on the flat, touch faults, slope, push, turns".
    date: "2026-12-14"
    objective: >-
      No single number recorded.  Candidates were ranked by hand on surviving every scenario,
      the 60 s heading change, the diagonal phase difference, turning the commanded way and
      speed.  The chosen defaults at the time (commit 8489c25): seed 0, 60 s, 0.111 m/s,
      heading +0.5 deg.  The steering gains' signs were checked with
      experiments/steering_sign.py (added in commit 4a148c7).
    commit: "862650c 'Crawl: level-arc all-fours posture and a searched gait; steering gains of the measured sign'"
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
  - values: [hopf_rate, max_stop_s]
    command: >-
      experiments/feedback_rules.py (flat and 8 deg slope, 3 N s push) and
      experiments/heading_hold.py (60 s) over hopf_rate and max_stop_s variants, and the
      speed sweep of make report; the exact variant lists were not recorded.
    seeds: 0-19 (feedback_rules.py, 20 s); 0-11 (heading_hold.py, 60 s); 0-1 (speed sweep)
    date: "2026-12-16"
    objective: >-
      12 of 12 60 s runs trot within 0.08 cycle and end within 4.6 deg; feedback no longer
      costs distance (flat 2.07 vs 2.02 m open loop, 3 N s push 2.06 vs 2.03 m, 20 seeds);
      speed-sweep Pearson r -0.91.  Below hopf_rate 28 the crawl falls (27: 2 of 10).
    commit: "17b8f9f 'Crawl defaults: Hopf rate a = 33 (new CrawlParams.hopf_rate, was the network's 50) and Eq 16 stops capped at 0.08 s (was 0.15)'"
  - values: [level_max_stop_s, level_swing_end_stop]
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
  - values: [turn_side_gain, turn_roll_gain, heading_gain, heading_limit, heading_limit_fault]
    command: >-
      Set by hand with the side-scaled steering (experiments/steering_scan.py), not searched:
      a side scale of -0.5 turned fastest in a scan of scales -1 to 1 (seed 0, 20 s).
    seeds: "0"
    date: "2026-12-17"
    objective: not tuned
    commit: "the commit that brought the side-scaled steering"
  - values: [fast_force]
    command: not tuned; the 2010 crawling code's F (the network default, cpg.primitives.DEFAULTS)
    seeds: none
    date: "2026-12-14"
    objective: >-
      Not tuned.  The variant F = 70 was measured with experiments/feedback_rules.py and
      experiments/heading_hold.py (see the log) and not taken.
    commit: "8ed3f1e 'CrawlParams.fast_force: Eq 16's F as a crawl input, with the measured trade-off'"
  - values: [touchdown_from]
    command: >-
      not tuned; the early-touchdown zone the feedback had before it became a parameter
      (mid-swing).  Later values were measured with experiments/heading_hold.py and
      experiments/feedback_rules.py (see the log) and not taken.
    seeds: none
    date: "2026-12-14"
    objective: not tuned
    commit: "c97d03a 'Eq 16: where the early-touchdown zone starts is a parameter (... CrawlParams.touchdown_from; default 0.25 as before)'"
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
