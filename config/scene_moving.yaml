# config/scene.yaml plus a box that slides across the arm's path (issue 19's moving
# obstacle). Format of config/scene.yaml; a moving obstacle slides in a straight line
# from position to motion_end (panda_link0, m) at speed (m/s), starting motion_start s
# after each reset of the simulation (start-up included), and rests before and after.
# The box crosses the workspace at hand height (z 0.45-0.55 m, above the crate and the
# post), from y = +0.6 to y = -0.6 m: through the tool points of the goals of
# config/evaluation.yaml's moving_obstacle section. config/moving_obstacle.yaml holds
# the other nodes' settings for this scene (the point-cloud filter must stream).
base: config/scene.yaml
moving_obstacles:
  - name: slider
    shape: box
    position: [0.45, 0.6, 0.5]
    size: [0.1, 0.1, 0.1]
    motion_end: [0.45, -0.6, 0.5]
    speed: 0.3
    motion_start: 2.0
