# stand: every leg bent 0.4 rad at the hip and -0.8 rad at the knee, which puts each wheel
# right below its hip (0.553 m lower), and 0.4 rad at the ankle, which levels the wheel
# axle; the upper arm pitched 0.6 rad down, the forearm 1.0 rad back up. No base entry: the
# world puts the wheels on the ground.
stand:
  hip_pitch_1: 0.4
  knee_pitch_1: -0.8
  ankle_pitch_1: 0.4
  hip_pitch_2: 0.4
  knee_pitch_2: -0.8
  ankle_pitch_2: 0.4
  hip_pitch_3: 0.4
  knee_pitch_3: -0.8
  ankle_pitch_3: 0.4
  hip_pitch_4: 0.4
  knee_pitch_4: -0.8
  ankle_pitch_4: 0.4
  shoulder_pitch: 0.6
  elbow_pitch: -1.0
