# Grasp-specific facts of the right Allegro hand, next to its URDF. Everything the code knows about
# a particular hand is in this file and the URDF; nothing in the code is Allegro-specific.
name: allegro_right
urdf: allegro_right.urdf          # relative to this file

# The palm frame: the pose in the 14-D grasp vector is the pose of this link in the object frame.
# Directions are unit vectors in the link frame.
palm:
  link: palm_link
  normal: [1, 0, 0]               # out of the palm surface, towards the grasped object
  fingers: [0, 0, 1]              # from the palm towards the finger tips
  thumb: [0, 1, 0]                # towards the thumb side (= fingers x normal, right-handed)
  center: [0.0111, 0.0, -0.0475]  # centre of the palm surface (front face of the palm box), metres

# Grasp vector version 2 (DESIGN.md): the palm rotation of θ is C_type · Rz(yaw)·Ry(pitch)·Rx(roll),
# where the canonical rotation C_type turns the palm's normal and thumb (above) to these object-frame
# directions. The angles' axes are then C_type's images of the palm axes: yaw turns about C·z (the
# fingers), pitch about C·y (the thumb), roll about C·x (the palm normal). Grasps of both types keep
# pitch near 0, away from the Euler singularity at pitch ±π/2 where version 1 (C = identity) put
# every overhead grasp:
# - side: the fingers point up at zero angles, so yaw is the turn about the object's vertical (which
#   face the palm approaches); the thumb-down side grasps sit at roll −π/2. (Thumb down at zero angles
#   would put the vertical on the pitch axis: a palm on the ±y faces would be at pitch ±π/2.)
# - overhead: the palm faces down, so the turn about the vertical (which way the fingers point) is roll.
grasp_vector:
  version: 2
  side:     {normal: [-1, 0, 0], thumb: [0, -1, 0]}  # palm towards object −x, fingers up (+z)
  overhead: {normal: [0, 0, -1], thumb: [0, 1, 0]}   # palm facing down, thumb +y, fingers +x

# The 8 preshape joints, in the order of entries 6..13 of the 14-D grasp vector, with the ranges
# the paper's planner uses (DESIGN.md), except the fingers' j1: up to the URDF's 1.61 rad instead of
# 0.71, so that the pinch of low objects (heuristic_planner.pinch below) can point the fingers down
# at the table (docs/architecture.md, "Where the code differs from DESIGN.md"). Several ranges go
# beyond the URDF joint limits (e.g. finger j0 -0.59..0.57 vs the joint's -0.47..0.47); the hand
# model clamps joint angles to the URDF limits when it places the hand.
preshape:
  - {name: index0,  joint: joint_0.0,  lower: -0.59,  upper: 0.57}
  - {name: index1,  joint: joint_1.0,  lower: -0.296, upper: 1.61}
  - {name: middle0, joint: joint_4.0,  lower: -0.59,  upper: 0.57}
  - {name: middle1, joint: joint_5.0,  lower: -0.296, upper: 1.61}
  - {name: ring0,   joint: joint_8.0,  lower: -0.59,  upper: 0.57}
  - {name: ring1,   joint: joint_9.0,  lower: -0.296, upper: 1.61}
  - {name: thumb0,  joint: joint_12.0, lower: 0.363,  upper: 1.55}
  - {name: thumb1,  joint: joint_13.0, lower: -0.205, upper: 1.263}

# Fingers: joints from the palm outwards. When closing, the closing joints of a finger move
# together at their speeds (rad per unit closing time); a link that touches the object stops
# itself and every closing joint before it on that finger.
fingers:
  - name: index
    joints: [joint_0.0, joint_1.0, joint_2.0, joint_3.0]
    closing: {joint_1.0: 1.0, joint_2.0: 1.0, joint_3.0: 1.0}
  - name: middle
    joints: [joint_4.0, joint_5.0, joint_6.0, joint_7.0]
    closing: {joint_5.0: 1.0, joint_6.0: 1.0, joint_7.0: 1.0}
  - name: ring
    joints: [joint_8.0, joint_9.0, joint_10.0, joint_11.0]
    closing: {joint_9.0: 1.0, joint_10.0: 1.0, joint_11.0: 1.0}
  - name: thumb
    joints: [joint_12.0, joint_13.0, joint_14.0, joint_15.0]
    closing: {joint_13.0: 0.5, joint_14.0: 1.0, joint_15.0: 1.0}

# Heuristic planner tuning for this hand (data/hand/heuristic_planner.h; read by
# load_heuristic_planner_options). Ranges are intersected with the preshape ranges above.
heuristic_planner:
  overhead_probability: 0.5
  standoff: [0.0, 0.04]             # m, palm surface to the approached face (side)
  overhead_standoff: [-0.015, 0.015]  # m, palm surface above the top face (overhead)
  grasp_point_offset: 0.06          # m along the fingers from palm.center to the face centre (side)
  overhead_grasp_point_offset: 0.045  # the same above the top face centre (overhead)
  table_clearance: 0.005            # m, the preshaped hand is lifted to clear the table by this
  # Side grasps with the thumb up put the thumb on the top face of most hand-sized objects once
  # the hand clears the table: 2.9% of 1,000 such attempts held, against 17.5% with the thumb
  # down (docs/hand_and_simulator.md, "Heuristic planner").
  thumb_down_probability: 1.0
  prefer_narrow_probability: 0.9    # close across the box's narrower horizontal extent
  position_noise: 0.01              # m, uniform per axis
  orientation_noise: 0.2            # rad, uniform per rotation-vector component
  joints:                           # sampling ranges, radians, by preshape name
    index0:  [-0.2, 0.2]
    index1:  [-0.296, 0.71]
    middle0: [-0.2, 0.2]
    middle1: [-0.296, 0.71]
    ring0:   [-0.2, 0.2]
    ring1:   [-0.296, 0.71]
    thumb0:  [1.2, 1.55]
    thumb1:  [-0.205, 0.2]
  # Overhead grasps of low boxes as pinches at the table: the fingers pointing down (j1 near its
  # URDF limit), the thumb turned opposite them, the lowest shape 1.5 mm above the table
  # (data/hand/heuristic_planner.h; measured in docs/hand_and_simulator.md, "The pinch of low
  # objects").
  pinch:
    height: 0.08                    # m, perceived boxes at most this tall
    probability: 1.0
    table_clearance: 0.0015         # m
    opening_margin: 0.005           # m each side: preshapes are drawn (up to `draws`) until the
    draws: 8                        # thumb-to-finger opening clears the box along the fingers
    joints:
      index0:  [-0.2, 0.2]
      index1:  [1.1, 1.35]
      middle0: [-0.2, 0.2]
      middle1: [1.1, 1.35]
      ring0:   [-0.2, 0.2]
      ring1:   [1.1, 1.35]
      thumb0:  [1.25, 1.396]
      thumb1:  [0.0, 0.6]
