world:
  collision_objects:
    - id: pair
      primitives:
        - {type: box, dimensions: [0.1, 0.1, 0.1]}
        - {type: sphere, dimensions: [0.1]}
      primitive_poses:
        - position: [0, 0, 0]
          orientation: [0, 0, 0, 1]
