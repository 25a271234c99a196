# A MoveIt motion plan request: YAML, but not a planning scene.
group_name: manipulator
num_planning_attempts: 1
allowed_planning_time: 60
start_state:
  joint_state:
    name: [shoulder_pan_joint]
    position: [0]
