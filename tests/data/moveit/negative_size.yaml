world:
  collision_objects:
    - id: can
      primitives:
        - type: cylinder
          dimensions: [0.2, -0.05]
      primitive_poses:
        - position: [0, 0, 0]
          orientation: [0, 0, 0, 1]
