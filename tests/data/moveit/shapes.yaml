# Hand-written planning scene exercising every shape kind, both quaternion spellings, the
# numeric and string primitive types, an object pose, a fixed frame and the operations.
name: shapes
fixed_frame_transforms:
  - header: {frame_id: world}
    child_frame_id: table
    transform:
      translation: {x: 1, y: 0, z: 0.5}
      rotation: {x: 0, y: 0, z: 0.7071067811865476, w: 0.7071067811865476}
world:
  collision_objects:
    - id: long_box
      primitives:
        - type: 1
          dimensions: [0.4, 0.2, 0.1]
      primitive_poses:
        - position: [1, 2, 3]
          orientation: {x: 0, y: 0, z: 0.7071067811865476, w: 0.7071067811865476}
    - id: can
      primitives:
        - {type: cylinder, dimensions: [0.3, 0.05]}
      primitive_poses:
        - {position: [0, 0, 0], orientation: [0, 0, 0, 1]}
    - id: ball
      pose: {position: [0, 0, 1], orientation: [0, 0, 0, 1.0005]}
      primitives:
        - {type: SPHERE, dimensions: [0.1]}
      primitive_poses:
        - {position: {x: 0, y: 0, z: 0}, orientation: {x: 0, y: 0, z: 0, w: 1}}
    - id: funnel
      primitives:
        - {type: 4, dimensions: [0.2, 0.1]}
      primitive_poses:
        - {}
    - id: tetra
      header: {frame_id: table}
      pose: {position: [0.1, 0, 0], orientation: [0, 0, 0, 1]}
      meshes:
        - vertices: [[0, 0, 0], [1, 0, 0], {x: 0, y: 1, z: 0}, [0, 0, 1]]
          triangles:
            - vertex_indices: [0, 2, 1]
            - vertex_indices: [0, 1, 3]
            - [0, 3, 2]
            - [1, 2, 3]
      mesh_poses:
        - position: [0, 0, 0]
          orientation: [0, 0, 0, 1]
      planes:
        - coef: [0, 0, 1, 0]
      plane_poses:
        - position: [0, 0, 0]
          orientation: [0, 0, 0, 1]
    - id: gone
      operation: 1
      primitives:
        - {type: box, dimensions: [1, 1, 1]}
      primitive_poses:
        - {position: [0, 0, 0], orientation: [0, 0, 0, 1]}
