# Named postures of icub_cpg.robot.icub.POSTURES: joint angles (rad) by official iCub joint
# name; joints not named stay at 0 (clipped into their limits).  The history of the all-fours
# posture: docs/results/crawl-log.md ("all-fours posture").
values:
  all_fours:
    torso_pitch: 0.245
    l_shoulder_pitch: -0.922
    r_shoulder_pitch: -0.922
    l_shoulder_roll: 0.505
    r_shoulder_roll: 0.505
    l_shoulder_yaw: 0.26
    r_shoulder_yaw: 0.26
    l_elbow: 0.46
    r_elbow: 0.46
    l_hip_pitch: 1.124
    r_hip_pitch: 1.124
    l_hip_roll: 0.417
    r_hip_roll: 0.417
    l_hip_yaw: 0.0
    r_hip_yaw: 0.0
    l_knee: -2.0
    r_knee: -2.0
    neck_pitch: 0.35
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
  - values: [all_fours]
    command: >-
      Exact command lines not recorded.  torso_pitch, shoulder pitch and roll, elbow, hip pitch
      and roll (both sides alike) were searched together with the crawl defaults
      (crawl_params.yaml, first entry) by a random search of the kind
      experiments/gait_search.py performs (POSTURE_RANGES there; added in commit 8489c25);
      experiments/limb_arcs.py checks the result's hand and knee arcs.  Shoulder yaw 0.26, hip
      yaw 0 and knee -2.0 are the 2010 crawling code's values (commit c8f2799); neck pitch 0.35
      is that code's 0.4 brought within this model's 0.384 rad limit.
    seeds: >-
      Not recorded exactly; see crawl_params.yaml (gait_search.py's quick screen: seeds 0-1 on
      the flat, seed 0 for the touch fault and the turns).
    date: "2026-12-14"
    objective: >-
      No single number recorded: ranked with the crawl parameters (surviving every scenario,
      60 s heading, diagonal phase difference, turning the commanded way, speed).  Knee arc
      level along the swing: lowest point +16/+2/+4 mm at -0.25/0/+0.25 rad of hip pitch, the
      hand rising 33 mm (experiments/limb_arcs.py).
    commit: "862650c 'Crawl: level-arc all-fours posture and a searched gait; steering gains of the measured sign'"
  - values: [sitting]
    command: not searched; set by hand (how the values were chosen is not recorded)
    seeds: none
    date: "2026-12-13"
    objective: >-
      Not recorded as a number; checked by `icub-cpg pose sitting` (stays seated: root link
      in 0.12-0.30 m, it settles at 0.178 m on the flat).
    commit: "c8f2799 'robot: the Robot protocol, iCub joint map ...' (torso_pitch 0.3 added in e65a989 'sim Robot backend, control loop, posture behaviour, icub-cpg pose and view')"
