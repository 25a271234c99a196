fixed_frame_transforms:
  - transform:
      rotation: [0, 0, 0, 1]
      translation: [0, 0, 0]
    child_frame_id: world
world:
  collision_objects:
    - id: box
      header:
        frame_id: shelf
      primitives:
        - {type: box, dimensions: [0.1, 0.1, 0.1]}
      primitive_poses:
        - position: [0, 0, 0]
          orientation: [0, 0, 0, 1]
