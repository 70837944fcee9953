# Grasp simulator settings (data/sim/grasp_simulator.h, SimulatorOptions); `voxgrasp simulate
# --sim-config` and the grasp data job read them. Units: metres, radians, kilograms, newtons.
friction: 0.6                 # Coulomb μ (calibrated with squeeze_slip against the physics judge: docs/physics_judge.md)
cone_edges: 8                 # linearised friction cone edges
mass: 0.0                     # kg; 0 = density × mesh volume
density: 150.0                # kg/m^3 (household objects are mostly hollow or light)
gravity: 9.81
force_limit: 10.0             # N, bound of every cone-edge force coefficient α ∈ [0, force_limit]
disturbance:
  lateral: 0.25               # lateral force ±x, ±y (world), fraction of the weight
  torsional: 0.25             # torque ±z (world), fraction of weight × object radius
residual_tolerance: 0.02      # held when each case's residual wrench ≤ this × weight
contact_distance: 0.002       # m, a link this close to the object touches it
penetration_tolerance: 0.005  # m, deeper placement overlaps are collisions (calibrated: docs/physics_judge.md)
closing_step: 0.04            # rad per step for a joint of speed 1
max_closing_steps: 400
bisection_steps: 8
push_distance: 0.03           # m a closing may shove the object before "pushed"; 0 = no pushing (docs/hand_and_simulator.md;
                              # calibrated against the physics judge: docs/physics_judge.md)
squeeze_slip: true            # finger contacts that slide up and off under the squeeze carry no load (docs/hand_and_simulator.md)
lift_solver: active_set       # active_set (exact BVLS) | ceres (bounded trust region, comparison)
solver_iterations: 200        # ceres only
quality_directions: 1000      # Ferrari–Canny ε direction samples
