# Named postures of icub_cpg.robot.icub.POSTURES: joint angles (rad) by official iCub joint
# name; joints not named stay at 0 (clipped into their limits).  The history of the all-fours
# posture: docs/results/crawl-log.md ("all-fours posture").
values:
  all_fours:
    torso_pitch: 0.195
    l_shoulder_pitch: -0.987
    r_shoulder_pitch: -0.987
    l_shoulder_roll: 0.428
    r_shoulder_roll: 0.428
    l_shoulder_yaw: 0.26
    r_shoulder_yaw: 0.26
    l_elbow: 0.437
    r_elbow: 0.437
    l_hip_pitch: 1.028
    r_hip_pitch: 1.028
    l_hip_roll: 0.409
    r_hip_roll: 0.409
    l_hip_yaw: 0.0
    r_hip_yaw: 0.0
    l_knee: -2.089
    r_knee: -2.089
    neck_pitch: 0.35
    l_ankle_pitch: -0.021
    r_ankle_pitch: -0.021
  # seated on the floor, legs forward and apart, trunk leaning forward onto the hips
  sitting:
    torso_pitch: 0.3
    l_hip_pitch: 1.45
    r_hip_pitch: 1.45
    l_hip_roll: 0.35
    r_hip_roll: 0.35
    l_knee: -0.3
    r_knee: -0.3
    l_shoulder_pitch: -0.3
    r_shoulder_pitch: -0.3
    l_shoulder_roll: 0.4
    r_shoulder_roll: 0.4
    l_elbow: 0.5
    r_elbow: 0.5

provenance:
  - values: [sitting]
    command: not searched; set by hand (how the values were chosen is not recorded)
    seeds: none
    date: "2026-12-13"
    objective: >-
      Not recorded as a number; checked by `icub-cpg pose sitting` (stays seated: root link
      in 0.12-0.30 m, it settles at 0.178 m on the flat).
    commit: "c8f2799 'robot: the Robot protocol, iCub joint map ...' (torso_pitch 0.3 added in e65a989 'sim Robot backend, control loop, posture behaviour, icub-cpg pose and view')"
  - values: [all_fours]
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
      starting point (the previous values) scored -0.323 on the same runs.  Searched: torso_pitch,
      shoulder_pitch, shoulder_roll, elbow, hip_pitch, hip_roll, knee, ankle_pitch (both sides
      alike); l_hip_yaw, l_shoulder_yaw, neck_pitch, r_hip_yaw, r_shoulder_yaw kept their values,
      whose provenance is in the entry this one replaced (commit 56b13e7 'search: knee and ankle
      pitch in the posture space (the pads facing down leave the feet on the floor), arm lead
      -0.3..0.3, a run's heading cost capped at 2' (the checkout searched, with uncommitted
      changes)).
    commit: >-
      8cf24a1 'search: probes on nominal physics (heading hold off, 8 deg slope, stance 0.8/1.2 s)
      and a hands-lead cost in the objective; Eq 16 stop caps in the space' (the checkout searched)
