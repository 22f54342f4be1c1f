"""A physics lift benchmark for Prehensile's two-finger plans (PyBullet, DIRECT mode).

Objects are settled in the simulator, written as problems in the grasp language, planned with
`prehensile plan --batch`, and every two-finger plan is executed by a free parallel-jaw gripper:
approach, close, lift 10 cm, hold 1 s. A naive top-down heuristic runs on the same objects in the
same run for comparison. See the repository README, section Benchmarks.
"""
