#pragma once

/// @file
/// The ABI tag: a short string naming everything that must be equal between the host and
/// a plugin for C++ objects to cross the plugin boundary safely (compiler family and major
/// version, standard library and its dual ABI, assertion build mode, Eigen's static
/// alignment). It is computed by the preprocessor, so a plugin's compiled-in tag is what its
/// own compiler flags produced; protoplan_add_plugin() writes the same value (from a probe
/// compiled with the plugin's flags) into the plugin metadata, which the host compares with
/// its own tag before running any plugin code.
///
/// Only PROTOPLAN_ABI_TAG is public; the macros ending in '_' are its parts. protoplan/plugin.h
/// includes this header; the tag is expanded by PROTOPLAN_THIS_BUILD (a plugin's buildInfo()),
/// by the host's registry and by the configure-time probe (sdk/cmake/abi_probe.cpp). Comparing tags is all the ABI
/// promise there is: docs/stability.md, "The ABI rule".

#include <cstddef>  // defines _GLIBCXX_USE_CXX11_ABI / _LIBCPP_VERSION

#include <Eigen/Core>

// Stringifies a macro's value (two levels, so that the argument is expanded first).
#define PROTOPLAN_ABI_STR2_(x) #x
#define PROTOPLAN_ABI_STR_(x) PROTOPLAN_ABI_STR2_(x)

// Compiler family and major version: "clang16", "gcc12". (Clang defines __GNUC__ too, so
// it is tested first.)
#if defined(__clang__)
#define PROTOPLAN_ABI_COMPILER_ "clang" PROTOPLAN_ABI_STR_(__clang_major__)
#elif defined(__GNUC__)
#define PROTOPLAN_ABI_COMPILER_ "gcc" PROTOPLAN_ABI_STR_(__GNUC__)
#else
#define PROTOPLAN_ABI_COMPILER_ "unknown-compiler"
#endif

// Standard library and, for libstdc++, its dual ABI (std::string and std::list layouts).
#if defined(_LIBCPP_VERSION)
#define PROTOPLAN_ABI_STDLIB_ "libc++"
#elif defined(_GLIBCXX_USE_CXX11_ABI) && _GLIBCXX_USE_CXX11_ABI
#define PROTOPLAN_ABI_STDLIB_ "libstdc++11"
#else
#define PROTOPLAN_ABI_STDLIB_ "libstdc++98"
#endif

// Assertion build mode, from NDEBUG: "release" or "debug" (so a Debug plugin is rejected by a
// Release host, with that reason).
#if defined(NDEBUG)
#define PROTOPLAN_ABI_BUILD_ "release"
#else
#define PROTOPLAN_ABI_BUILD_ "debug"
#endif

/// The ABI tag of the translation unit that expands it, e.g. "gcc12-libstdc++11-release-eigen16"
/// (a string literal): compiler, standard library, build mode and Eigen's largest static
/// alignment in bytes (EIGEN_MAX_STATIC_ALIGN_BYTES, which -march flags such as AVX change).
#define PROTOPLAN_ABI_TAG                                                       \
    PROTOPLAN_ABI_COMPILER_ "-" PROTOPLAN_ABI_STDLIB_ "-" PROTOPLAN_ABI_BUILD_ \
                            "-eigen" PROTOPLAN_ABI_STR_(EIGEN_MAX_STATIC_ALIGN_BYTES)
