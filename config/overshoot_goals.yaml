# Six position-only reaches from the ready pose (panda_link0, position m, quaternion
# x y z w): the ready pose's end effector (0.3069, 0, 0.4869) moved by 0.29-0.36 m
# in six directions, the tool pointing down as at the ready pose.
# Issue 3's stop-cost test (test/test_mpc_closed_loop.py) reaches them in the
# kinematic harness, the evaluation's `translations` goal set in the MuJoCo cell.
goals:
  - {position: [0.3069, 0.3500, 0.3869], orientation: [1.0, 0.0, 0.0, 0.0]}
  - {position: [0.5069, -0.2500, 0.4869], orientation: [1.0, 0.0, 0.0, 0.0]}
  - {position: [0.1569, 0.2000, 0.6369], orientation: [1.0, 0.0, 0.0, 0.0]}
  - {position: [0.4569, 0.3000, 0.4869], orientation: [1.0, 0.0, 0.0, 0.0]}
  - {position: [0.1069, -0.2000, 0.5869], orientation: [1.0, 0.0, 0.0, 0.0]}
  - {position: [0.4069, 0.0000, 0.1869], orientation: [1.0, 0.0, 0.0, 0.0]}
