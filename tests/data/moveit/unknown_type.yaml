world:
  collision_objects:
    - id: ring
      primitives:
        - type: torus
          dimensions: [0.1, 0.2]
      primitive_poses:
        - position: [0, 0, 0]
          orientation: [0, 0, 0, 1]
