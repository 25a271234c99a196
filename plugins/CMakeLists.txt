# First-party plugins: each a shared library built with protoplan_add_plugin(), using only
# the SDK (protoplan::sdk) and its own third-party libraries.
add_subdirectory(importer_assimp)
add_subdirectory(importer_procedural)
add_subdirectory(importer_urdf)
add_subdirectory(importer_moveit_scene)
add_subdirectory(importer_sdf_world)
add_subdirectory(collision_fcl)
add_subdirectory(collision_overlap25d)
add_subdirectory(dynamics_rigid)
add_subdirectory(dynamics_articulated)
add_subdirectory(dynamics_mass_spring)
add_subdirectory(constraints_standard)
add_subdirectory(solver_gauss_seidel)
add_subdirectory(sampler_waypoints)
add_subdirectory(sampler_prm)
add_subdirectory(sampler_raster)
add_subdirectory(sampler_medial_axis)
add_subdirectory(sampler_prm_contact)
add_subdirectory(sampler_ompl)
add_subdirectory(robot_mesh)
add_subdirectory(robot_urdf)
add_subdirectory(robot_chain)

# Everything the host loads, for tests that run the CLI.
add_custom_target(protoplan_plugins_all DEPENDS importer_assimp importer_procedural importer_urdf importer_moveit_scene importer_sdf_world
                  collision_fcl collision_overlap25d dynamics_rigid dynamics_articulated dynamics_mass_spring constraints_standard solver_gauss_seidel sampler_waypoints sampler_prm
                  sampler_raster sampler_medial_axis sampler_prm_contact sampler_ompl robot_mesh robot_urdf robot_chain)
