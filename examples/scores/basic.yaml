# A four-beat pattern (docs/drumming.md): bass drum on 1 and 3, hi-hat pedal on 2 and 4, the
# right stick on the snare (right), the left stick on the tom (left) between the beats.
tempo: 1.5                        # beats per second
phase: {left_arm: 0.5}            # cycles, relative to the bass-drum leg (right_leg)
right_arm: [snare, rest, snare, snare]
left_arm:  [rest, tom, rest, tom]
right_leg: [bass, rest, bass, rest]
left_leg:  [rest, hihat, rest, hihat]
head:      [rest, rest, rest, rest]
