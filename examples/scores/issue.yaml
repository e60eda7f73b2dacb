# The example score of issue 5, as given there: the two sticks share the tom (left stick on
# beat 2, half a beat late; right stick on beat 3), bass on 1 and 3, hi-hat on 2 and 4.
tempo: 1.5                        # beats per second
phase: {left_arm: 0.5}            # optional, per part, in cycles, relative to the bass-drum leg
right_arm: [snare, rest, tom, snare]
left_arm:  [rest, tom, rest, rest]
right_leg: [bass, rest, bass, rest]
left_leg:  [rest, hihat, rest, hihat]
head:      [rest, rest, rest, rest]  # parts left out rest
