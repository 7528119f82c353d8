# Ten reachable end-effector goals (panda_link0, position m, quaternion x y z w) that
# need large orientation changes (53-102 deg) from the ready pose. Each is the FK of
# a configuration drawn around the ready pose inside the inner 60 % of every joint
# range, free of self-collision by more than 3 cm, with the hand above 0.2 m.
goals:
  - {position: [0.2442, -0.2241, 0.7562], orientation: [-0.72416, 0.51125, -0.22756, 0.40302]}
  - {position: [0.3886, -0.0253, 0.5382], orientation: [-0.89554, 0.37142, -0.05304, 0.23925]}
  - {position: [0.2824, -0.4626, 0.4878], orientation: [0.77848, -0.30005, -0.35468, 0.42207]}
  - {position: [0.2619, -0.3085, 0.4164], orientation: [-0.73398, 0.64787, -0.03847, 0.20012]}
  - {position: [0.3903, -0.0479, 0.3603], orientation: [-0.78703, -0.24031, 0.56807, 0.01144]}
  - {position: [0.3177, -0.5380, 0.2025], orientation: [0.86992, -0.36176, -0.19346, 0.27376]}
  - {position: [0.3759, 0.0354, 0.6059], orientation: [-0.87904, -0.41164, 0.20563, 0.12475]}
  - {position: [0.3340, 0.1502, 0.6611], orientation: [-0.87087, -0.10898, -0.43742, 0.19590]}
  - {position: [0.2034, -0.3835, 0.8260], orientation: [0.83980, -0.23064, 0.34755, 0.34749]}
  - {position: [0.4292, 0.0534, 0.7692], orientation: [0.63204, 0.10415, 0.17753, 0.74710]}
