world:
  collision_objects:
    - id: a
      primitives:
        - type: box
          dimensions: [0.1, 0.2, 0.3
      primitive_poses:
        - position: [0, 0, 0]
