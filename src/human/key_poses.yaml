# Key poses of the synthetic participant (read by src/human/key_poses.rs, method.md 4.6),
# compiled into the binary and read once.
#
# Units: m and deg. Vectors are for the right hand; the left hand is the mirror image
# (y -> -y). A length written `{scaled: x}` is x for a 1.75 m stature and scales with it.
#
# A plan has
# - levels: named heights (m); the task adds its own (screwing: `screw`, the screw's
#   height; carrying: `table` and `shelf`);
# - trunks: named trunk poses, each `{pitch, squat, hip_x}` (forward lean about the hips,
#   lowering of the hips, hip position along x), `{between: [a, b]}` (the mean of two), or
#   `{if_lower: [level or number, level or number], then: trunk, else: trunk}`;
# - carry (optional): the carrying height `{carry: f}` of a hand point, from `below_shoulder`
#   (times the stature) under the right shoulder of `trunk` (f = 0) to the level `to` (f = 1);
# - hands: named hand keys (used by name in keys);
# - start: the initial pose; actions: in order, each with its nominal duration (s), `free`
#   (reaching, releasing: intermediate keys vary more) and its keys at fractions `at` of the
#   duration (the last at 1; the pose at 0 is the previous action's last).
#
# A key pose: `trunk` (a name) and `right`, `left` hands (a name or a hand key). A hand key:
# - a target: `posture: {direction, flexion}` (shoulder-wrist direction, elbow flexion) or
#   `point: {...}`, the grasp centre at x = shoulder + (forward + dx / stature) * stature,
#   y = shoulder + (lateral + dy / stature) * stature (or the absolute `y`), z = height,
#   relative to the right shoulder of the key's trunk; height `{level, add: [...]}` (a
#   level plus offsets) or `{carry: f}`;
# - fingers (finger direction), palm (palm normal, made orthogonal to the fingers), roll
#   (palm turned about the fingers, deg, default 0), swivel (elbow about the shoulder-wrist
#   line, deg).

screwing:
  # Pick a screw from a waist-high table, carry it to the board in front (screw at the
  # task's height), place it, align it, screw, release.
  levels:
    table: 0.95
  trunks:
    upright: {pitch: 0.0, squat: 0.0, hip_x: 0.0}
    lean: {pitch: 5.0, squat: 0.0, hip_x: 0.0}
    pick: {pitch: 10.0, squat: 0.0, hip_x: 0.0}
    # At the screw: stoop for the low screw, upright otherwise.
    screw_low: {pitch: 40.0, squat: {scaled: 0.22}, hip_x: -0.08}
    screw_high: {pitch: 3.0, squat: 0.0, hip_x: 0.0}
    screw: {if_lower: [screw, 0.9], then: screw_low, else: screw_high}
    mid: {between: [pick, screw]}
  carry: {trunk: mid, below_shoulder: 0.12, to: screw}
  hands:
    rest:
      posture: {direction: [0.06, -0.05, -1.0], flexion: 10.0}
      fingers: [0.1, 0.0, -1.0]
      palm: [0.0, 1.0, 0.0]
      swivel: 0.0
    lean:
      posture: {direction: [0.5, -0.1, -1.0], flexion: 30.0}
      fingers: [0.6, 0.0, -1.0]
      palm: [-0.3, 1.0, -0.2]
      swivel: 5.0
    pick:
      point: {forward: 0.23, lateral: -0.06, height: {level: table, add: [0.05]}}
      fingers: [1.0, 0.0, -1.0]
      palm: [-1.0, 0.0, -1.0]
      swivel: 5.0
    pick_pressed:
      point: {forward: 0.23, lateral: -0.06, height: {level: table, add: [0.05, -0.015]}}
      fingers: [1.0, 0.0, -1.0]
      palm: [-1.0, 0.0, -1.0]
      swivel: 5.0
    at_screw:
      point: {forward: 0.26, height: {level: screw}}
      fingers: [1.0, 0.0, 0.0]
      palm: [0.0, 1.0, 0.0]
      swivel: 0.0
  start: {trunk: upright, right: rest, left: rest}
  actions:
    - action: Re
      duration: 1.0
      free: true
      keys:
        - {at: 0.5, trunk: lean, right: lean, left: rest}
        - {at: 1.0, trunk: pick, right: pick, left: rest}
    - action: Pi
      duration: 1.0
      keys:
        - {at: 0.35, trunk: pick, right: pick_pressed, left: rest}
        - {at: 0.6, trunk: pick, right: pick, left: rest}
        - at: 1.0
          trunk: mid
          right:
            point: {forward: 0.19, lateral: -0.03, height: {carry: 0.0}}
            fingers: [1.0, 0.0, -0.4]
            palm: [-0.3, 0.3, -1.0]
            swivel: 5.0
          left: rest
    - action: Ca
      duration: 1.5
      keys:
        - at: 0.5
          trunk: mid
          right:
            point: {forward: 0.18, lateral: -0.01, height: {carry: 0.35}}
            fingers: [1.0, 0.0, -0.2]
            palm: [0.0, 0.7, -1.0]
            swivel: 0.0
          left: rest
        - at: 1.0
          trunk: screw
          right:
            point: {forward: 0.2, height: {carry: 0.8}}
            fingers: [1.0, 0.0, 0.0]
            palm: [0.0, 1.0, -0.3]
            swivel: 0.0
          left: rest
    - action: Pl
      duration: 1.0
      keys:
        - at: 0.6
          trunk: screw
          right:
            point: {forward: 0.26, dx: -0.03, height: {level: screw}}
            fingers: [1.0, 0.0, 0.0]
            palm: [0.0, 1.0, 0.0]
            swivel: 0.0
          left: rest
        - {at: 1.0, trunk: screw, right: at_screw, left: rest}
    # Fine manipulation: small offsets of the screw point, the palm rolled about the fingers.
    - action: Fm
      duration: 1.5
      keys:
        - at: 0.25
          trunk: screw
          right:
            point: {forward: 0.26, dy: 0.01, height: {level: screw}}
            fingers: [1.0, 0.0, 0.0]
            palm: [0.0, 1.0, 0.0]
            roll: 10.0
            swivel: 0.0
          left: rest
        - at: 0.5
          trunk: screw
          right:
            point: {forward: 0.26, dx: 0.005, dy: -0.01, height: {level: screw}}
            fingers: [1.0, 0.0, 0.0]
            palm: [0.0, 1.0, 0.0]
            roll: -10.0
            swivel: 0.0
          left: rest
        - at: 0.75
          trunk: screw
          right:
            point: {forward: 0.26, dy: 0.005, height: {level: screw}}
            fingers: [1.0, 0.0, 0.0]
            palm: [0.0, 1.0, 0.0]
            roll: 5.0
            swivel: 0.0
          left: rest
        - {at: 1.0, trunk: screw, right: at_screw, left: rest}
    # Screwing: the hand turns by +-40 deg, advancing 2 mm a turn.
    - action: Sc
      duration: 3.0
      keys:
        - at: 0.16666666666666666
          trunk: screw
          right:
            point: {forward: 0.26, dx: 0.002, height: {level: screw}}
            fingers: [1.0, 0.0, 0.0]
            palm: [0.0, 1.0, 0.0]
            roll: 40.0
            swivel: 0.0
          left: rest
        - at: 0.3333333333333333
          trunk: screw
          right:
            point: {forward: 0.26, dx: 0.004, height: {level: screw}}
            fingers: [1.0, 0.0, 0.0]
            palm: [0.0, 1.0, 0.0]
            roll: -40.0
            swivel: 0.0
          left: rest
        - at: 0.5
          trunk: screw
          right:
            point: {forward: 0.26, dx: 0.006, height: {level: screw}}
            fingers: [1.0, 0.0, 0.0]
            palm: [0.0, 1.0, 0.0]
            roll: 40.0
            swivel: 0.0
          left: rest
        - at: 0.6666666666666666
          trunk: screw
          right:
            point: {forward: 0.26, dx: 0.008, height: {level: screw}}
            fingers: [1.0, 0.0, 0.0]
            palm: [0.0, 1.0, 0.0]
            roll: -40.0
            swivel: 0.0
          left: rest
        - at: 0.8333333333333334
          trunk: screw
          right:
            point: {forward: 0.26, dx: 0.01, height: {level: screw}}
            fingers: [1.0, 0.0, 0.0]
            palm: [0.0, 1.0, 0.0]
            roll: 40.0
            swivel: 0.0
          left: rest
        - at: 1.0
          trunk: screw
          right:
            point: {forward: 0.26, dx: 0.012, height: {level: screw}}
            fingers: [1.0, 0.0, 0.0]
            palm: [0.0, 1.0, 0.0]
            swivel: 0.0
          left: rest
    - action: Rl
      duration: 1.0
      free: true
      keys:
        - at: 0.35
          trunk: screw
          right:
            point: {forward: 0.26, dx: -0.05, dy: -0.02, height: {level: screw}}
            fingers: [1.0, 0.0, 0.0]
            palm: [0.0, 1.0, 0.0]
            swivel: 0.0
          left: rest
        - {at: 0.7, trunk: lean, right: lean, left: rest}
        - {at: 1.0, trunk: upright, right: rest, left: rest}

carrying:
  # Grasp the box on the table (stooping, elbows bent), lift it to the carrying posture
  # (arms hanging, box in front of the thighs), carry, and place it on the shelf. Both hands
  # hold the box's sides (0.15 m from its middle plane).
  levels: {}
  trunks:
    upright: {pitch: 0.0, squat: 0.0, hip_x: 0.0}
    grasp: {pitch: 60.0, squat: {scaled: 0.25}, hip_x: {scaled: -0.10}}
    # Place: on a low shelf stoop and bend the knees; on a high one stay upright.
    place_low: {pitch: 72.0, squat: {scaled: 0.50}, hip_x: {scaled: -0.15}}
    place: {if_lower: [shelf, table], then: place_low, else: upright}
  hands:
    grasp:
      point: {forward: 0.10, y: -0.15, height: {level: table, add: [0.10]}}
      fingers: [0.3, 0.0, -1.0]
      palm: [0.0, 1.0, 0.0]
      swivel: 20.0
    lift:
      point: {forward: 0.10, y: -0.15, height: {level: table, add: [0.10, 0.01]}}
      fingers: [0.3, 0.0, -1.0]
      palm: [0.0, 1.0, 0.0]
      swivel: 20.0
    carry:
      posture: {direction: [0.35, 0.13, -1.0], flexion: 20.0}
      fingers: [0.15, 0.0, -1.0]
      palm: [0.0, 1.0, 0.0]
      swivel: 0.0
    carry_back:
      posture: {direction: [0.32, 0.13, -1.0], flexion: 24.0}
      fingers: [0.15, 0.0, -1.0]
      palm: [0.0, 1.0, 0.0]
      swivel: 0.0
    carry_forward:
      posture: {direction: [0.38, 0.13, -1.0], flexion: 17.0}
      fingers: [0.15, 0.0, -1.0]
      palm: [0.0, 1.0, 0.0]
      swivel: 0.0
    carry_middle:
      posture: {direction: [0.33, 0.13, -1.0], flexion: 23.0}
      fingers: [0.15, 0.0, -1.0]
      palm: [0.0, 1.0, 0.0]
      swivel: 0.0
    place_above:
      point: {forward: 0.10, y: -0.15, height: {level: shelf, add: [0.10, 0.02]}}
      fingers: [0.3, 0.0, -1.0]
      palm: [0.0, 1.0, 0.0]
      swivel: 20.0
    place:
      point: {forward: 0.10, y: -0.15, height: {level: shelf, add: [0.10]}}
      fingers: [0.3, 0.0, -1.0]
      palm: [0.0, 1.0, 0.0]
      swivel: 20.0
  start: {trunk: grasp, right: grasp, left: grasp}
  actions:
    - action: Pi
      duration: 1.4
      keys:
        - {at: 0.3, trunk: grasp, right: lift, left: lift}
        - {at: 1.0, trunk: upright, right: carry, left: carry}
    # Carrying: the arms sway (shoulder-wrist direction, elbow flexion).
    - action: Ca
      duration: 2.0
      keys:
        - {at: 0.25, trunk: upright, right: carry_back, left: carry_back}
        - {at: 0.5, trunk: upright, right: carry_forward, left: carry_forward}
        - {at: 0.75, trunk: upright, right: carry_middle, left: carry_middle}
        - {at: 1.0, trunk: upright, right: carry, left: carry}
    - action: Pl
      duration: 1.4
      keys:
        - {at: 0.3, trunk: place, right: place_above, left: place_above}
        - {at: 0.7, trunk: place, right: place, left: place}
        - {at: 1.0, trunk: place, right: place, left: place}
