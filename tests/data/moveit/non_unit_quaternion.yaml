world:
  collision_objects:
    - id: box
      primitives:
        - {type: box, dimensions: [0.1, 0.1, 0.1]}
      primitive_poses:
        - position: [0, 0, 0]
          orientation: {x: 0, y: 0, z: 0.5, w: 0.5}
