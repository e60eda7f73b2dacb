# Posture transitions of icub_cpg.behaviors.transition: keyframes (whole-body goals of the
# discrete motor primitives) and the measured conditions that end each one.
# Per transition: start/end (postures.yaml names), contact_n (N: a pad above it is loaded) and
# keyframes; per keyframe: name, base (a posture the goal starts from; without it, the
# previous keyframe's goal), joints (rad; a limb joint without l_/r_ sets both sides), rate
# (the primitives' go-command rate d, 1/s: a step reaches 98 % in ~1.2 s at 0.5, ~0.75 s
# at 1), wait (converged_rad, steady_radps, loaded, unloaded, tilt_deg [low, high], hold_s) and timeout_s.
# The path goes through a frog squat (hands and feet on the floor, thighs spread) and a
# straddle sit (legs straight out sideways): see docs/transitions.md for why and what fails.
values:
  all_fours_to_sitting:
    start: all_fours
    end: sitting
    contact_n: 5.0
    keyframes:
      - name: frog_squat
        joints: {hip_roll: 1.5, hip_pitch: 1.0}
        rate: 0.8
        wait: {converged_rad: 0.15}
        timeout_s: 3.0
      - name: sit_back
        joints: {hip_pitch: 0.3, shoulder_pitch: -0.5, torso_pitch: 0.0}
        rate: 0.8
        wait: {converged_rad: 0.2, tilt_deg: [0, 25]}
        timeout_s: 3.0
      - name: straddle
        joints: {knee: -0.3, hip_roll: 1.8, ankle_pitch: 0.5}
        rate: 0.8
        wait: {converged_rad: 0.15, steady_radps: 0.3, tilt_deg: [0, 25]}
        timeout_s: 3.0
      - name: legs_up
        joints: {hip_pitch: 1.9}
        rate: 0.8
        wait: {converged_rad: 0.15, steady_radps: 0.3}
        timeout_s: 3.0
      - name: legs_in
        joints: {hip_roll: 0.35}
        rate: 0.8
        wait: {converged_rad: 0.25, steady_radps: 0.3}
        timeout_s: 3.0
      - name: sit
        base: sitting
        rate: 0.8
        wait: {converged_rad: 0.25, steady_radps: 0.5, tilt_deg: [0, 35]}
        timeout_s: 3.0
  sitting_to_all_fours:
    start: sitting
    end: all_fours
    contact_n: 5.0
    keyframes:
      - name: arms_aside
        joints: {shoulder_pitch: -0.6, shoulder_roll: 1.2, elbow: 0.5}
        rate: 1.0
        wait: {converged_rad: 0.2}
        timeout_s: 3.0
      - name: straddle
        joints: {hip_roll: 1.5, ankle_pitch: 0.5}
        rate: 0.8
        wait: {converged_rad: 0.25}
        timeout_s: 3.0
      - name: hands_down
        joints: {shoulder_pitch: -0.5, shoulder_roll: 0.4, torso_pitch: 0.3}
        rate: 0.8
        wait: {converged_rad: 0.25}
        timeout_s: 3.0
      - name: legs_twist
        joints: {hip_pitch: 0.3, torso_pitch: 0.0}
        rate: 0.8
        wait: {converged_rad: 0.25}
        timeout_s: 3.0
      - name: frog_sit
        joints: {knee: -2.0, hip_roll: 1.5, ankle_pitch: 0.0}
        rate: 0.8
        wait: {converged_rad: 0.25}
        timeout_s: 3.0
      - name: frog_squat
        joints: {hip_pitch: 1.0, torso_pitch: 0.18, shoulder_pitch: -1.0}
        rate: 0.8
        wait: {converged_rad: 0.25, loaded: [left_arm, right_arm]}
        timeout_s: 3.0
      - name: all_fours
        base: all_fours
        rate: 0.8
        wait: {converged_rad: 0.25, steady_radps: 0.5, loaded: [left_arm, right_arm]}
        timeout_s: 3.0

provenance:
  - values: [all_fours_to_sitting, sitting_to_all_fours]
    command: >-
      not searched: keyframes found by hand in scratch simulations (render and look, measure
      root height, tilt, pads and self-contacts after each keyframe), on start seed 0
      (runs.seeds.TUNING_SEEDS), iCubGazeboV2_5, nominal physics
    seeds: start seed 0 (tuning seeds); no held-out seed or randomized draw looked at
    date: "2026-12-17"
    objective: >-
      Not a number: the transition ends in its posture band with only the allowed bodies on
      the floor and no fall; checked with icub-cpg transition FROM TO --seed 0.
      all_fours_to_sitting does that (8.1 s; its legs brush the forearms while they swing in,
      ~165 N); sitting_to_all_fours does NOT yet: it falls backwards at hands_down (seed 0,
      1.9 s); the attempts are in docs/transitions.md, among them four side-sit paths
      (2026-12-17, seed 0, none kept: they fall or time out)
    commit: "2922caf 'Posture transitions: keyframe manager ...' (legs_up/sit waits and the dropped elbows keyframe: ab557f8)"
