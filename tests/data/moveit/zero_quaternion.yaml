world:
  collision_objects:
    - id: box
      primitives:
        - {type: box, dimensions: [0.1, 0.1, 0.1]}
      primitive_poses:
        - position: [0, 0, 0]
          orientation: [0, 0, 0, 0]
