"""Robot model: URDF kinematic tree, batched torch kinematics, collision spheres."""
