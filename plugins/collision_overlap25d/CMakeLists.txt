# OSMesa through pkg-config, GLOBAL so that tests and benchmarks linking the _core library
# see the imported target. Never link libGL / libOpenGL (TOOLCHAIN.md, gotcha 1): every GL
# function is resolved through OSMesaGetProcAddress or eglGetProcAddress. libEGL.so.1 is
# loaded at run time (dlopen, egl_context.cpp): no link to libEGL and no EGL headers needed.
if(NOT TARGET PkgConfig::PROTOPLAN_O25D_OSMESA)
  pkg_check_modules(PROTOPLAN_O25D_OSMESA REQUIRED IMPORTED_TARGET GLOBAL osmesa)
endif()

protoplan_add_plugin(collision_overlap25d
  SOURCES overlap25d_provider.h overlap25d_provider.cpp overlap25d_world.h overlap25d_world.cpp
          gpu_overlap.h gpu_overlap.cpp gl_context.h egl_context.cpp
          tri_tri.h tri_tri_sap.inl tri_tri.cpp
  PROVIDERS collision:overlap25d
  PROVIDER_CLASSES protoplan::plugins::collision_overlap25d::Overlap25dCollisionProvider
  PROVIDER_HEADERS overlap25d_provider.h
  LIBRARIES PkgConfig::PROTOPLAN_O25D_OSMESA ${CMAKE_DL_LIBS})
