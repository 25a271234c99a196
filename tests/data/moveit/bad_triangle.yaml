world:
  collision_objects:
    - id: tetra
      meshes:
        - vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
          triangles:
            - vertex_indices: [0, 2, 1]
            - vertex_indices: [0, 1, 4]
      mesh_poses:
        - position: [0, 0, 0]
          orientation: [0, 0, 0, 1]
