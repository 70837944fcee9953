# Physics judge settings (data/sim/physics_judge.h, PhysicsOptions; docs/physics_judge.md says
# where each value comes from and what DexGraspBench, DexGraspNet and Get a Grip do). Read by
# `voxgrasp simulate --judge mujoco|both`, `benchmark` (judge: mujoco|both) and the grasp data
# job (simulator.judge: mujoco). Units: metres, radians, seconds, kilograms, newtons.
world:
  timestep: 0.004             # s (MuJoCo's default is 0.002; 0.004 gives the same verdicts here, twice as fast)
  gravity: 9.81
contact:
  friction: 0.5               # Coulomb μ hand–object (the quasi-static simulator's value)
  table_friction: 0.5         # Coulomb μ object–table and hand–table
  torsional_friction: 0.005   # m, MuJoCo's torsional coefficient (condim 4)
  time_constant: 0.008        # s, contact stiffness (MuJoCo solref; >= 2 timesteps)
  impratio: 10                # friction-to-normal impedance ratio: less creep under elliptic cones
  cone: elliptic              # elliptic | pyramidal
  solver: Newton              # Newton | CG | PGS
  solver_iterations: 50
object:
  mass: 0.0                   # kg; 0 = density × mesh volume
  density: 150.0              # kg/m^3 (the quasi-static simulator's setting)
  decomposition:              # collision geometry (data/sim/convex_decomposition.h)
    convex_ratio: 0.9         # mesh volume / hull volume at or above which the hull alone is used
    max_parts: 16             # HACD parts at most
    concavity: 0.005          # m, the deepest concavity a part may hide
    max_vertices_per_part: 64
    max_triangles: 3000       # bigger meshes are simplified (vertex clustering) before HACD
hand:
  joint_stiffness: 8.0        # N·m/rad, position actuator gain kp
  joint_damping: 0.05         # N·m·s/rad
  joint_armature: 0.001       # kg·m²
  torque_limit: 0.7           # N·m, for joints without a URDF effort (Allegro: 0.7 N·m in the URDF)
  link_density: 1000.0        # kg/m^3 of the finger links' collision boxes
  palm_mass: 0.4              # kg
  weld_time_constant: 0.01    # s, palm-to-target weld stiffness (MuJoCo solref)
protocol:
  settle_time: 0.3            # s, the object alone on the table
  penetration_limit: 0.01     # m, deeper placement overlaps are `collision`
  closing_speed: 2.0          # rad/s for a closing joint of speed 1 (the hand YAML's speeds)
  squeeze: 0.1                # rad: once every finger holds at contact, the holding joints squeeze
                              # this far past their angle at contact (kp 8 N·m/rad x 0.1 = 0.8 N·m,
                              # capped at 0.7); < 0 = no holding, every target runs to its limit
  max_closing_time: 2.0       # s
  stall_velocity: 0.05        # rad/s: every finger joint slower than this ...
  stall_time: 0.1             # s ... for this long ends the closing
  push_distance: 0.02         # m, object displacement while closing that is `pushed`
  lift_height: 0.2            # m
  lift_time: 2.0              # s
  shake_amplitude: 0.03       # m, along world x, then y, then z
  shake_period: 0.5           # s, one sine period per axis
  hold_time: 0.2              # s, still after the shake
  success_distance: 0.05      # m, drift of the object relative to the palm
  success_angle: 0.2618       # rad (15°)
