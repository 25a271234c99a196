# A planning scene with a box at 1e155 m: finite, and far beyond any scene.
name: far_box
world:
  collision_objects:
    - id: far
      primitives:
        - type: box
          dimensions: [0.1, 0.1, 0.1]
      primitive_poses:
        - position: [1e155, 0, 0]
          orientation: [0, 0, 0, 1]
